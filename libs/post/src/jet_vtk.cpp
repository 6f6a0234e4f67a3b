// The .vtp of a jet: the only translation unit of the jet that includes VTK.
#include "sphworks/post/jet.hpp"

#include "sphworks/core/error.hpp"

#include "sphworks/io/vtk_writer.hpp"

#include <vtkCellArray.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkIntArray.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>

#include <cmath>
#include <limits>
#include <string>

namespace sphworks::post {

namespace {

template <class T>
using Ptr = vtkSmartPointer<T>;

Ptr<vtkDoubleArray> array(const char* name, int components) {
  auto a = Ptr<vtkDoubleArray>::New();
  a->SetName(name);
  a->SetNumberOfComponents(components);
  return a;
}

void field(vtkFieldData* fd, const char* name, double v) {
  auto a = array(name, 1);
  a->InsertNextValue(v);
  fd->AddArray(a);
}

}  // namespace

void write_jet_vtp(const std::filesystem::path& path, const JetResult& r, const Vec3& local_origin,
                   double time) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto points = Ptr<vtkPoints>::New();
  points->SetDataTypeToDouble();
  auto thickness = array("thickness", 1), width = array("width", 1), speed = array("speed", 1),
       s = array("s", 1), velocity = array("velocity", 3);
  auto count = Ptr<vtkIntArray>::New();
  count->SetName("particles");
  // part: 0 centreline, 1 footprint vertex, 2 landing point (Threshold on it in ParaView).
  auto part = Ptr<vtkIntArray>::New();
  part->SetName("part");
  auto add = [&](const Vec3& x, int p, const JetBin* b) {
    points->InsertNextPoint(x.data());
    part->InsertNextValue(p);
    thickness->InsertNextValue(b ? b->thickness : nan);
    width->InsertNextValue(b ? b->width : nan);
    speed->InsertNextValue(b ? b->velocity.norm() : nan);
    s->InsertNextValue(b ? b->s : nan);
    const Vec3 u = b ? b->velocity : Vec3::Constant(nan);
    velocity->InsertNextTuple(u.data());
    count->InsertNextValue(b ? static_cast<int>(b->count) : 0);
  };
  auto lines = Ptr<vtkCellArray>::New(), polys = Ptr<vtkCellArray>::New(),
       verts = Ptr<vtkCellArray>::New();
  const vtkIdType n0 = 0;
  for (const auto& b : r.centreline) add(b.centroid, 0, &b);
  if (r.centreline.size() >= 2) {
    lines->InsertNextCell(static_cast<vtkIdType>(r.centreline.size()));
    for (vtkIdType i = 0; i < static_cast<vtkIdType>(r.centreline.size()); ++i)
      lines->InsertCellPoint(n0 + i);
  }
  const vtkIdType n1 = points->GetNumberOfPoints();
  for (const Vec3& x : r.landing.footprint) add(x, 1, nullptr);
  if (r.landing.footprint.size() >= 3) {
    polys->InsertNextCell(static_cast<vtkIdType>(r.landing.footprint.size()));
    for (vtkIdType i = 0; i < static_cast<vtkIdType>(r.landing.footprint.size()); ++i)
      polys->InsertCellPoint(n1 + i);
  }
  if (r.landing.count > 0) {
    add(r.landing.point, 2, nullptr);
    verts->InsertNextCell(1);
    verts->InsertCellPoint(points->GetNumberOfPoints() - 1);
  }

  auto poly = Ptr<vtkPolyData>::New();
  poly->SetPoints(points);
  poly->SetLines(lines);
  poly->SetPolys(polys);
  poly->SetVerts(verts);
  for (vtkDataArray* a : std::initializer_list<vtkDataArray*>{part, thickness, width, speed, s,
                                                               velocity, count})
    poly->GetPointData()->AddArray(a);
  vtkFieldData* fd = poly->GetFieldData();
  auto origin = array("local_origin", 3);
  origin->InsertNextTuple(local_origin.data());
  fd->AddArray(origin);
  if (std::isfinite(time)) field(fd, "TimeValue", time);
  field(fd, "throw_distance", r.landing.throw_distance);
  field(fd, "footprint_area", r.landing.area);
  field(fd, "peak_wall_pressure", r.landing.peak_wall_pressure);
  field(fd, "peak_fluid_pressure", r.landing.peak_fluid_pressure);

  io::write_polydata_vtp(path, poly);
}

}  // namespace sphworks::post
