// The .vtp of a surface map: the only translation unit of the pressure maps that includes VTK
// (its headers are slow to compile).
#include "sphworks/post/pressure_map.hpp"

#include "sphworks/core/error.hpp"

#include "sphworks/io/vtk_writer.hpp"

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkIdTypeArray.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkStringArray.h>

#include <cmath>
#include <string>

namespace sphworks::post {

namespace {

template <class T>
using Ptr = vtkSmartPointer<T>;

Ptr<vtkDoubleArray> doubles(const char* name, int components, std::size_t tuples,
                            const double* data) {
  auto a = Ptr<vtkDoubleArray>::New();
  a->SetName(name);
  a->SetNumberOfComponents(components);
  a->SetNumberOfTuples(static_cast<vtkIdType>(tuples));
  for (std::size_t i = 0; i < tuples * static_cast<std::size_t>(components); ++i)
    a->SetValue(static_cast<vtkIdType>(i), data[i]);
  return a;
}

}  // namespace

void write_surface_map_vtp(const std::filesystem::path& path, const TriangleMesh& mesh,
                           const std::vector<PointArray>& arrays, const std::string& body,
                           const Vec3& local_origin, double dr, double time) {
  const std::size_t nv = mesh.num_vertices(), nt = mesh.num_triangles();
  for (const auto& a : arrays)
    if (!a.values || a.values->size() != nv)
      throw Error(path.string() + ": point array '" + a.name + "' does not match the mesh");
  static_assert(sizeof(Vec3) == 3 * sizeof(double));

  auto poly = Ptr<vtkPolyData>::New();
  auto points = Ptr<vtkPoints>::New();
  points->SetData(doubles("position", 3, nv, nv ? mesh.vertices.front().data() : nullptr));
  poly->SetPoints(points);
  auto offsets = Ptr<vtkIdTypeArray>::New();
  auto conn = Ptr<vtkIdTypeArray>::New();
  offsets->SetNumberOfValues(static_cast<vtkIdType>(nt + 1));
  conn->SetNumberOfValues(static_cast<vtkIdType>(3 * nt));
  std::vector<double> normals(3 * nt);
  for (std::size_t t = 0; t < nt; ++t) {
    offsets->SetValue(static_cast<vtkIdType>(t), static_cast<vtkIdType>(3 * t));
    for (int k = 0; k < 3; ++k)
      conn->SetValue(static_cast<vtkIdType>(3 * t + k), mesh.triangles[t][k]);
    const Vec3 n = mesh.face_normal(t);
    for (int k = 0; k < 3; ++k) normals[3 * t + k] = n[k];
  }
  offsets->SetValue(static_cast<vtkIdType>(nt), static_cast<vtkIdType>(3 * nt));
  auto cells = Ptr<vtkCellArray>::New();
  cells->SetData(offsets, conn);
  poly->SetPolys(cells);
  poly->GetCellData()->AddArray(doubles("normal", 3, nt, normals.data()));
  for (const auto& a : arrays)
    poly->GetPointData()->AddArray(doubles(a.name.c_str(), 1, nv, a.values->data()));

  vtkFieldData* fd = poly->GetFieldData();
  const double origin[3] = {local_origin.x(), local_origin.y(), local_origin.z()};
  fd->AddArray(doubles("local_origin", 3, 1, origin));
  fd->AddArray(doubles("dr", 1, 1, &dr));
  if (std::isfinite(time)) fd->AddArray(doubles("TimeValue", 1, 1, &time));
  auto name = Ptr<vtkStringArray>::New();
  name->SetName("body");
  name->InsertNextValue(body);
  fd->AddArray(name);

  io::write_polydata_vtp(path, poly, true);
}

}  // namespace sphworks::post
