// VTK XML writers: the only translation unit of sphworks::io that includes VTK.
#include "sphworks/io/vtk_writer.hpp"

#include "sphworks/core/error.hpp"
#include "sphworks/io/atomic_file.hpp"

#include <vtkCallbackCommand.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCellType.h>
#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkIdTypeArray.h>
#include <vtkIntArray.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkStringArray.h>
#include <vtkTypeInt64Array.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLPolyDataWriter.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include <cstring>
#include <string>

namespace sphworks::io {

namespace {

template <class T>
using Ptr = vtkSmartPointer<T>;

int vtk_type(FieldType t) {
  switch (t) {
    case FieldType::Float64: return VTK_DOUBLE;
    case FieldType::Int64: return VTK_TYPE_INT64;
    case FieldType::UInt64: return VTK_TYPE_UINT64;
    case FieldType::Int32: return VTK_TYPE_INT32;
    case FieldType::UInt8: return VTK_TYPE_UINT8;  // unsigned char: kind, flags
  }
  throw Error("vtk_writer: unknown FieldType");
}

/// A VTK array holding a copy of `n` tuples of `components` values at `data`.
Ptr<vtkDataArray> make_array(const char* name, int type, int components, std::size_t n,
                             const void* data) {
  Ptr<vtkDataArray> a;
  a.TakeReference(vtkDataArray::CreateDataArray(type));
  a->SetName(name);
  a->SetNumberOfComponents(components);
  a->SetNumberOfTuples(static_cast<vtkIdType>(n));
  if (n > 0)
    std::memcpy(a->GetVoidPointer(0), data,
                n * static_cast<std::size_t>(components) * static_cast<std::size_t>(a->GetDataTypeSize()));
  return a;
}

Ptr<vtkDataArray> make_double(const char* name, std::initializer_list<double> v) {
  const std::vector<double> values(v);
  return make_array(name, VTK_DOUBLE, static_cast<int>(values.size()), 1, values.data());
}

Ptr<vtkStringArray> make_strings(const char* name, const std::vector<std::string>& v) {
  auto a = Ptr<vtkStringArray>::New();
  a->SetName(name);
  a->SetNumberOfValues(static_cast<vtkIdType>(v.size()));
  for (std::size_t i = 0; i < v.size(); ++i) a->SetValue(static_cast<vtkIdType>(i), v[i]);
  return a;
}

/// Connectivity of `cells` cells of `per_cell` points each, as offsets + connectivity.
Ptr<vtkCellArray> make_cells(std::size_t cells, int per_cell, const vtkIdType* connectivity) {
  auto offsets = Ptr<vtkIdTypeArray>::New();
  offsets->SetNumberOfValues(static_cast<vtkIdType>(cells + 1));
  for (std::size_t i = 0; i <= cells; ++i)
    offsets->SetValue(static_cast<vtkIdType>(i), static_cast<vtkIdType>(i) * per_cell);
  auto conn = Ptr<vtkIdTypeArray>::New();
  const std::size_t m = cells * static_cast<std::size_t>(per_cell);
  conn->SetNumberOfValues(static_cast<vtkIdType>(m));
  for (std::size_t i = 0; i < m; ++i)
    conn->SetValue(static_cast<vtkIdType>(i), connectivity ? connectivity[i] : static_cast<vtkIdType>(i));
  auto c = Ptr<vtkCellArray>::New();
  c->SetData(offsets, conn);
  return c;
}

void on_vtk_error(vtkObject*, unsigned long, void* client, void* call) {
  if (call) *static_cast<std::string*>(client) = static_cast<const char*>(call);
}

/// Runs an XML writer into the atomic temporary file, turning VTK's error event into an
/// Error (instead of VTK printing it and returning 0).
template <class Writer>
void write_atomic(const std::filesystem::path& path, vtkDataObject* data, bool compress = false) {
  AtomicFile out(path);
  auto w = Ptr<Writer>::New();
  std::string vtk_error;
  auto cb = Ptr<vtkCallbackCommand>::New();
  cb->SetCallback(on_vtk_error);
  cb->SetClientData(&vtk_error);
  w->AddObserver(vtkCommand::ErrorEvent, cb);
  w->SetFileName(out.temp_path().c_str());
  w->SetInputData(data);
  // Raw binary appended data: the fastest to write and read; 64-bit headers so arrays over
  // 4 GiB stay valid.
  w->SetDataModeToAppended();
  w->EncodeAppendedDataOff();
  w->SetHeaderTypeToUInt64();
  if (compress)
    w->SetCompressorTypeToZLib();
  else
    w->SetCompressorTypeToNone();
  if (w->Write() != 1 || !vtk_error.empty())
    throw Error(path.string() + ": cannot write the VTK file" +
                (vtk_error.empty() ? std::string() : ": " + vtk_error));
  out.commit();
}

}  // namespace

void write_particles_vtu(const std::filesystem::path& path, const ParticleSet& p,
                         const ParticleMetadata& meta) {
  p.check_consistent();
  const std::size_t n = p.owned();
  static_assert(sizeof(Vec3) == 3 * sizeof(double));

  auto grid = Ptr<vtkUnstructuredGrid>::New();
  auto points = Ptr<vtkPoints>::New();
  points->SetData(make_array("position", VTK_DOUBLE, 3, n, p.position.data()));
  grid->SetPoints(points);
  grid->SetCells(VTK_VERTEX, make_cells(n, 1, nullptr));

  p.for_each_field([&](const FieldInfo& info, const auto& v) {
    const std::string name(info.name);
    auto a = make_array(name.c_str(), vtk_type(info.type), info.components, n, v.data());
    using T = typename std::decay_t<decltype(v)>::value_type;
    // The registry's declared type must match the storage that was memcpy'd.
    if (static_cast<std::size_t>(a->GetDataTypeSize() * info.components) != sizeof(T))
      throw Error("vtk_writer: field '" + name + "' type does not match its storage");
    grid->GetPointData()->AddArray(a);
  });

  vtkFieldData* fd = grid->GetFieldData();
  fd->AddArray(make_double("local_origin", {meta.local_origin.x(), meta.local_origin.y(),
                                            meta.local_origin.z()}));
  fd->AddArray(make_double("dr", {meta.dr}));
  fd->AddArray(make_double("TimeValue", {meta.time}));
  const std::int64_t step = meta.step;
  fd->AddArray(make_array("step", VTK_TYPE_INT64, 1, 1, &step));
  fd->AddArray(make_strings("case_name", {meta.case_name}));
  fd->AddArray(make_strings("crs", {meta.crs}));
  fd->AddArray(make_strings("creator", {meta.creator}));

  write_atomic<vtkXMLUnstructuredGridWriter>(path, grid);
}

void write_surfaces_vtp(const std::filesystem::path& path, const SurfaceSet& s) {
  std::size_t nv = 0, nt = 0;
  for (const auto& b : s.bodies) {
    nv += b.mesh.vertices.size();
    nt += b.mesh.triangles.size();
  }
  auto coords = Ptr<vtkDoubleArray>::New();
  coords->SetNumberOfComponents(3);
  coords->SetNumberOfTuples(static_cast<vtkIdType>(nv));
  std::vector<vtkIdType> conn;
  conn.reserve(3 * nt);
  auto body = Ptr<vtkIntArray>::New();
  body->SetName("body");
  body->SetNumberOfValues(static_cast<vtkIdType>(nt));
  auto normal = Ptr<vtkDoubleArray>::New();
  normal->SetName("normal");
  normal->SetNumberOfComponents(3);
  normal->SetNumberOfTuples(static_cast<vtkIdType>(nt));
  std::vector<std::string> names, sides;

  vtkIdType v0 = 0, t0 = 0;
  for (std::size_t bi = 0; bi < s.bodies.size(); ++bi) {
    const auto& m = s.bodies[bi].mesh;
    names.push_back(s.bodies[bi].name);
    sides.emplace_back(fluid_side_name(s.bodies[bi].fluid_side));
    for (std::size_t i = 0; i < m.vertices.size(); ++i)
      coords->SetTuple(v0 + static_cast<vtkIdType>(i), m.vertices[i].data());
    for (std::size_t t = 0; t < m.triangles.size(); ++t) {
      for (std::uint32_t v : m.triangles[t]) {
        if (v >= m.vertices.size())
          throw Error(path.string() + ": body '" + s.bodies[bi].name + "' triangle " +
                      std::to_string(t) + " refers to a missing vertex");
        conn.push_back(v0 + static_cast<vtkIdType>(v));
      }
      const vtkIdType ct = t0 + static_cast<vtkIdType>(t);
      body->SetValue(ct, static_cast<int>(bi));
      const Vec3 nrm = m.face_normal(t);
      normal->SetTuple(ct, nrm.data());
    }
    v0 += static_cast<vtkIdType>(m.vertices.size());
    t0 += static_cast<vtkIdType>(m.triangles.size());
  }

  auto poly = Ptr<vtkPolyData>::New();
  auto points = Ptr<vtkPoints>::New();
  points->SetData(coords);
  poly->SetPoints(points);
  poly->SetPolys(make_cells(nt, 3, conn.data()));
  poly->GetCellData()->AddArray(body);
  poly->GetCellData()->AddArray(normal);
  vtkFieldData* fd = poly->GetFieldData();
  fd->AddArray(make_strings("body_names", names));
  fd->AddArray(make_strings("fluid_side", sides));
  fd->AddArray(make_double("local_origin", {s.local_origin.x(), s.local_origin.y(),
                                            s.local_origin.z()}));
  fd->AddArray(make_double("dr", {s.dr}));
  fd->AddArray(make_strings("case_name", {s.case_name}));
  fd->AddArray(make_strings("crs", {s.crs}));

  write_atomic<vtkXMLPolyDataWriter>(path, poly);
}

void write_polydata_vtp(const std::filesystem::path& path, vtkPolyData* poly, bool compress) {
  write_atomic<vtkXMLPolyDataWriter>(path, poly, compress);
}

}  // namespace sphworks::io
