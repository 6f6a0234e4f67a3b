// The free surface's VTK side (free_surface.hpp): contouring the sampled tiles, merging them,
// normals, and the .vtp writer. The only translation unit of this feature that includes VTK.
//
// Seams. Each tile is contoured (vtkFlyingEdges3D) on an image with origin 0 and spacing 1, so
// its points come out in the tile's own node units: a point on a grid edge has two whole
// coordinates and one fraction, and a point on the face two tiles share gets the same
// fraction in both (equal node values, equal local edge). Shifted by the tile's first node
// index (in double: exact), the two copies are equal bit for bit, and vtkStaticCleanPolyData
// with a zero tolerance merges exactly them (no near point is ever snapped). Only then are the
// points scaled to metres: origin + index * spacing.
#include "sphworks/post/free_surface.hpp"

#include "sphworks/core/error.hpp"

#include "sphworks/io/vtk_writer.hpp"

#include <vtkCallbackCommand.h>
#include <vtkCellArray.h>
#include <vtkCommand.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkFlyingEdges3D.h>
#include <vtkFloatArray.h>
#include <vtkIdList.h>
#include <vtkImageData.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataNormals.h>
#include <vtkSmartPointer.h>
#include <vtkStaticCleanPolyData.h>
#include <vtkStringArray.h>
#include <vtkTypeInt32Array.h>
#include <vtkTypeInt64Array.h>

#include <algorithm>
#include <chrono>
#include <string>

namespace sphworks::post {
namespace {

template <class T>
using Ptr = vtkSmartPointer<T>;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// VTK reports problems through its error event; turn them into an Error with VTK's text.
struct ErrorCatcher {
  std::string message;
  Ptr<vtkCallbackCommand> command = Ptr<vtkCallbackCommand>::New();
  ErrorCatcher() {
    command->SetClientData(&message);
    command->SetCallback([](vtkObject*, unsigned long, void* client, void* call) {
      if (call) *static_cast<std::string*>(client) = static_cast<const char*>(call);
    });
  }
  void watch(vtkObject* o) { o->AddObserver(vtkCommand::ErrorEvent, command); }
  void check(const std::string& what) const {
    if (!message.empty()) throw Error(what + ": " + message);
  }
};

struct Piece {
  std::size_t tile;
  std::array<std::int64_t, 3> first;
  Ptr<vtkPolyData> poly;
};

// One polydata of every piece, points in grid node units (double), velocity carried along.
Ptr<vtkPolyData> assemble(std::vector<Piece>& pieces, bool with_velocity) {
  std::sort(pieces.begin(), pieces.end(),
            [](const Piece& a, const Piece& b) { return a.tile < b.tile; });
  vtkIdType np = 0, nt = 0;
  for (const Piece& p : pieces) {
    np += p.poly->GetNumberOfPoints();
    nt += p.poly->GetNumberOfPolys();
  }
  auto points = Ptr<vtkPoints>::New();
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(np);
  auto offsets = Ptr<vtkTypeInt64Array>::New();
  offsets->SetNumberOfValues(nt + 1);
  auto conn = Ptr<vtkTypeInt64Array>::New();
  conn->SetNumberOfValues(3 * nt);
  Ptr<vtkFloatArray> velocity;
  if (with_velocity) {
    velocity = Ptr<vtkFloatArray>::New();
    velocity->SetName("velocity");
    velocity->SetNumberOfComponents(3);
    velocity->SetNumberOfTuples(np);
  }
  vtkIdType base = 0, cell = 0;
  auto ids = Ptr<vtkIdList>::New();
  for (const Piece& p : pieces) {
    const vtkIdType n = p.poly->GetNumberOfPoints();
    vtkDataArray* u = with_velocity ? p.poly->GetPointData()->GetArray("velocity") : nullptr;
    if (with_velocity && !u) throw Error("free surface: the contour lost the velocity array");
    for (vtkIdType i = 0; i < n; ++i) {
      double x[3];
      p.poly->GetPoint(i, x);
      points->SetPoint(base + i, x[0] + static_cast<double>(p.first[0]),
                       x[1] + static_cast<double>(p.first[1]),
                       x[2] + static_cast<double>(p.first[2]));
      if (u) velocity->SetTuple(base + i, u->GetTuple3(i));
    }
    vtkCellArray* polys = p.poly->GetPolys();
    for (vtkIdType c = 0; c < polys->GetNumberOfCells(); ++c) {
      polys->GetCellAtId(c, ids);
      if (ids->GetNumberOfIds() != 3) throw Error("free surface: the contour made a non-triangle");
      offsets->SetValue(cell, 3 * cell);
      for (int k = 0; k < 3; ++k) conn->SetValue(3 * cell + k, base + ids->GetId(k));
      ++cell;
    }
    base += n;
  }
  offsets->SetValue(nt, 3 * nt);
  auto cells = Ptr<vtkCellArray>::New();
  cells->SetData(offsets, conn);
  auto poly = Ptr<vtkPolyData>::New();
  poly->SetPoints(points);
  poly->SetPolys(cells);
  if (velocity) poly->GetPointData()->AddArray(velocity);
  return poly;
}

}  // namespace

SurfaceMesh extract_free_surface(const FluidFraction& f, const GridOptions& o,
                                 SurfaceStats* stats) {
  SurfaceStats st;
  st.fluid = f.used();
  st.skipped = f.skipped();
  st.layout = grid_layout(f, o);
  const bool with_velocity = f.has_velocity();
  std::vector<Piece> pieces;
  double contour_s = 0;

  st.band = sample_band(f, st.layout, o, [&](GridTile& t) {
    const auto t0 = Clock::now();
    ErrorCatcher errors;
    const auto n = static_cast<vtkIdType>(t.fraction.size());
    auto image = Ptr<vtkImageData>::New();
    image->SetDimensions(t.nodes[0], t.nodes[1], t.nodes[2]);
    image->SetOrigin(0, 0, 0);
    image->SetSpacing(1, 1, 1);
    auto phi = Ptr<vtkFloatArray>::New();
    phi->SetName("fluid_fraction");
    phi->SetArray(t.fraction.data(), n, /*save: the tile owns it*/ 1);
    image->GetPointData()->SetScalars(phi);
    if (with_velocity) {
      auto u = Ptr<vtkFloatArray>::New();
      u->SetName("velocity");
      u->SetNumberOfComponents(3);
      u->SetArray(t.velocity.data(), 3 * n, 1);
      image->GetPointData()->AddArray(u);
    }
    auto fe = Ptr<vtkFlyingEdges3D>::New();
    errors.watch(fe);
    fe->SetInputData(image);
    fe->SetNumberOfContours(1);
    fe->SetValue(0, o.level);
    fe->ComputeNormalsOff();
    fe->ComputeGradientsOff();
    fe->ComputeScalarsOff();
    fe->SetInterpolateAttributes(with_velocity);
    fe->Update();
    errors.check("free surface: contouring failed");
    // The output owns its arrays (interpolated copies): the tile's buffers may go.
    Ptr<vtkPolyData> out = fe->GetOutput();
    if (out->GetNumberOfPolys() > 0) pieces.push_back({t.index, t.first, out});
    contour_s += seconds_since(t0);
  });
  st.contour_s = contour_s;

  SurfaceMesh mesh;
  const auto t0 = Clock::now();
  if (!pieces.empty()) {
    ErrorCatcher errors;
    Ptr<vtkPolyData> all = assemble(pieces, with_velocity);
    pieces.clear();
    auto clean = Ptr<vtkStaticCleanPolyData>::New();
    errors.watch(clean);
    clean->SetInputData(all);
    clean->ToleranceIsAbsoluteOn();
    clean->SetAbsoluteTolerance(0.0);  // exact duplicates only: the tile seams
    clean->ConvertPolysToLinesOff();   // a triangle made degenerate is dropped, not kept as a line
    clean->ConvertLinesToPointsOff();
    auto normals = Ptr<vtkPolyDataNormals>::New();
    errors.watch(normals);
    normals->SetInputConnection(clean->GetOutputPort());
    normals->SplittingOff();        // one normal per point: a smooth surface
    normals->ConsistencyOff();      // the contour's winding is already consistent
    normals->AutoOrientNormalsOff();
    normals->ComputePointNormalsOn();
    normals->ComputeCellNormalsOff();
    normals->Update();
    errors.check("free surface: merging the tiles failed");
    vtkPolyData* out = normals->GetOutput();
    const vtkIdType np = out->GetNumberOfPoints();
    const GridLayout& L = st.layout;
    mesh.points.resize(static_cast<std::size_t>(np));
    mesh.normals.resize(static_cast<std::size_t>(np));
    vtkDataArray* nrm = out->GetPointData()->GetNormals();
    vtkDataArray* vel = with_velocity ? out->GetPointData()->GetArray("velocity") : nullptr;
    if (!nrm || (with_velocity && !vel)) throw Error("free surface: merging lost point data");
    if (vel) mesh.velocity.resize(static_cast<std::size_t>(np));
    // vtkFlyingEdges3D winds its triangles so that their normals point down the gradient,
    // from high phi_f (water) to low (air): out of the water, as SurfaceMesh promises.
    for (vtkIdType i = 0; i < np; ++i) {
      double x[3];
      out->GetPoint(i, x);
      const auto k = static_cast<std::size_t>(i);
      mesh.points[k] = L.origin + L.spacing * Vec3(x[0], x[1], x[2]);
      const double* n = nrm->GetTuple3(i);
      mesh.normals[k] = Vec3(n[0], n[1], n[2]);
      if (vel) {
        const double* u = vel->GetTuple3(i);
        mesh.velocity[k] = Vec3(u[0], u[1], u[2]);
      }
    }
    vtkCellArray* polys = out->GetPolys();
    mesh.triangles.resize(static_cast<std::size_t>(polys->GetNumberOfCells()));
    auto ids = Ptr<vtkIdList>::New();
    for (vtkIdType c = 0; c < polys->GetNumberOfCells(); ++c) {
      polys->GetCellAtId(c, ids);
      if (ids->GetNumberOfIds() != 3) throw Error("free surface: merging made a non-triangle");
      mesh.triangles[static_cast<std::size_t>(c)] = {ids->GetId(0), ids->GetId(1), ids->GetId(2)};
    }
  }
  st.merge_s = seconds_since(t0);
  if (stats) *stats = st;
  return mesh;
}

void write_surface_vtp(const std::filesystem::path& path, const SurfaceMesh& mesh,
                       const SurfaceInfo& info) {
  const auto np = static_cast<vtkIdType>(mesh.points.size());
  const auto nt = static_cast<vtkIdType>(mesh.triangles.size());
  if (mesh.normals.size() != mesh.points.size() ||
      (!mesh.velocity.empty() && mesh.velocity.size() != mesh.points.size()))
    throw Error("write_surface_vtp: point data and points differ in length");
  auto points = Ptr<vtkPoints>::New();
  points->SetDataTypeToFloat();
  points->SetNumberOfPoints(np);
  auto normals = Ptr<vtkFloatArray>::New();
  normals->SetName("Normals");
  normals->SetNumberOfComponents(3);
  normals->SetNumberOfTuples(np);
  Ptr<vtkFloatArray> velocity;
  if (!mesh.velocity.empty()) {
    velocity = Ptr<vtkFloatArray>::New();
    velocity->SetName("velocity");
    velocity->SetNumberOfComponents(3);
    velocity->SetNumberOfTuples(np);
  }
  for (vtkIdType i = 0; i < np; ++i) {
    const auto k = static_cast<std::size_t>(i);
    points->SetPoint(i, mesh.points[k].data());
    normals->SetTuple(i, mesh.normals[k].data());
    if (velocity) velocity->SetTuple(i, mesh.velocity[k].data());
  }
  // 32-bit connectivity while the indices fit: half the file.
  auto cells = Ptr<vtkCellArray>::New();
  const bool small = np < (vtkIdType{1} << 31) && 3 * nt < (vtkIdType{1} << 31);
  if (small) cells->Use32BitStorage(); else cells->Use64BitStorage();
  cells->AllocateExact(nt, 3 * nt);
  for (const auto& t : mesh.triangles) {
    if (t[0] < 0 || t[1] < 0 || t[2] < 0 || t[0] >= np || t[1] >= np || t[2] >= np)
      throw Error("write_surface_vtp: a triangle names a point out of range");
    const vtkIdType ids[3] = {t[0], t[1], t[2]};
    cells->InsertNextCell(3, ids);
  }
  auto poly = Ptr<vtkPolyData>::New();
  poly->SetPoints(points);
  poly->SetPolys(cells);
  poly->GetPointData()->SetNormals(normals);
  if (velocity) poly->GetPointData()->AddArray(velocity);

  auto fd = poly->GetFieldData();
  auto add_double = [&](const char* name, std::initializer_list<double> v) {
    auto a = Ptr<vtkDoubleArray>::New();
    a->SetName(name);
    a->SetNumberOfComponents(static_cast<int>(v.size()));
    a->SetNumberOfTuples(1);
    int c = 0;
    for (double x : v) a->SetComponent(0, c++, x);
    fd->AddArray(a);
  };
  auto add_string = [&](const char* name, const std::string& s) {
    auto a = Ptr<vtkStringArray>::New();
    a->SetName(name);
    a->InsertNextValue(s);
    fd->AddArray(a);
  };
  add_double("TimeValue", {info.meta.time});
  add_double("step", {static_cast<double>(info.meta.step)});
  const Vec3& lo = info.meta.local_origin;
  add_double("local_origin", {lo.x(), lo.y(), lo.z()});
  add_double("dr", {info.meta.dr});
  add_double("h", {info.h});
  add_double("spacing", {info.spacing});
  add_double("level", {info.level});
  add_string("kernel", std::string(sph::kernel_name(info.kernel)));
  add_string("case_name", info.meta.case_name);
  add_string("crs", info.meta.crs);

  io::write_polydata_vtp(path, poly);
}

}  // namespace sphworks::post
