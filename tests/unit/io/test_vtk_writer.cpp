// VTK XML writers, read back with VTK's own XML readers.
#include "sphworks/core/error.hpp"
#include "sphworks/io/vtk_writer.hpp"
#include "test_support.hpp"

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCellType.h>
#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkIdList.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkStringArray.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLPolyDataReader.h>
#include <vtkXMLUnstructuredGridReader.h>

namespace sphworks::io {
namespace {

namespace fs = std::filesystem;

ParticleSet make_set(std::size_t n) {
  ParticleSet p;
  p.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    p.id[i] = (std::uint64_t{1} << 40) + i;
    p.kind[i] = static_cast<Kind>(i % 3);
    p.flags[i] = static_cast<std::uint8_t>(i % 4);
    p.body[i] = static_cast<std::int32_t>(i % 2) - 1;
    p.parent[i] = i % 3 == 2 ? static_cast<std::int64_t>(i) : -1;
    p.position[i] = Vec3(0.1 * i, 0.2 * i + 1.0 / 3.0, -0.3 * i);
    p.velocity[i] = Vec3(1, 2, 3) * static_cast<double>(i);
    p.normal[i] = Vec3(0, 0, 1);
    p.density[i] = 1000 + i;
    p.pressure[i] = 9.81 * i;
    p.mass[i] = 0.125 + i;
    p.volume[i] = 1e-3 / (1 + i);
  }
  return p;
}

vtkSmartPointer<vtkUnstructuredGrid> read_vtu(const fs::path& f) {
  auto r = vtkSmartPointer<vtkXMLUnstructuredGridReader>::New();
  r->SetFileName(f.c_str());
  r->Update();
  return r->GetOutput();
}

TEST(VtkWriter, ParticlesReadBackWithEveryField) {
  const auto dir = test::scratch_dir();
  const auto f = dir / "p.vtu";
  const ParticleSet p = make_set(50);
  ParticleMetadata m;
  m.dr = 0.02;
  m.time = 0.75;
  m.step = 42;
  m.case_name = "dam";
  m.local_origin = Vec3(500000, 5000000, 100);
  write_particles_vtu(f, p, m);
  // Only the target remains: the temporary was renamed.
  std::size_t entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++entries;
  EXPECT_EQ(entries, 1u);

  auto g = read_vtu(f);
  ASSERT_EQ(g->GetNumberOfPoints(), 50);
  ASSERT_EQ(g->GetNumberOfCells(), 50);
  for (vtkIdType c = 0; c < 50; c += 7) {
    EXPECT_EQ(g->GetCellType(c), VTK_VERTEX);
    auto ids = vtkSmartPointer<vtkIdList>::New();
    g->GetCellPoints(c, ids);
    ASSERT_EQ(ids->GetNumberOfIds(), 1);
    EXPECT_EQ(ids->GetId(0), c);
  }
  for (vtkIdType i = 0; i < 50; ++i) {
    double x[3];
    g->GetPoint(i, x);
    EXPECT_EQ(Vec3(x[0], x[1], x[2]), p.position[static_cast<std::size_t>(i)]);
  }
  vtkPointData* pd = g->GetPointData();
  for (const FieldInfo& info : ParticleSet::fields())
    ASSERT_NE(pd->GetArray(std::string(info.name).c_str()), nullptr) << info.name;
  EXPECT_EQ(pd->GetArray("kind")->GetDataType(), VTK_UNSIGNED_CHAR);
  EXPECT_EQ(pd->GetArray("flags")->GetDataType(), VTK_UNSIGNED_CHAR);
  EXPECT_EQ(pd->GetArray("id")->GetDataTypeSize(), 8);
  EXPECT_EQ(pd->GetArray("velocity")->GetNumberOfComponents(), 3);
  EXPECT_EQ(pd->GetArray("pressure")->GetNumberOfComponents(), 1);
  // Values: the 64-bit id beyond 2^40 survives exactly (no float detour), vectors per component.
  EXPECT_EQ(static_cast<std::uint64_t>(pd->GetArray("id")->GetVariantValue(49).ToTypeUInt64()),
            p.id[49]);
  EXPECT_EQ(pd->GetArray("kind")->GetComponent(5, 0), 2.0);
  EXPECT_EQ(pd->GetArray("body")->GetComponent(4, 0), -1.0);
  EXPECT_EQ(pd->GetArray("parent")->GetComponent(5, 0), 5.0);
  EXPECT_EQ(pd->GetArray("velocity")->GetComponent(10, 2), 30.0);
  EXPECT_EQ(pd->GetArray("mass")->GetComponent(3, 0), p.mass[3]);
  EXPECT_EQ(pd->GetArray("volume")->GetComponent(9, 0), p.volume[9]);

  vtkFieldData* fd = g->GetFieldData();
  ASSERT_NE(fd->GetArray("local_origin"), nullptr);
  EXPECT_EQ(fd->GetArray("local_origin")->GetNumberOfComponents(), 3);
  EXPECT_EQ(fd->GetArray("local_origin")->GetComponent(0, 1), 5000000.0);
  EXPECT_EQ(fd->GetArray("dr")->GetComponent(0, 0), 0.02);
  EXPECT_EQ(fd->GetArray("TimeValue")->GetComponent(0, 0), 0.75);
  EXPECT_EQ(fd->GetArray("step")->GetComponent(0, 0), 42.0);
  auto* cn = vtkStringArray::SafeDownCast(fd->GetAbstractArray("case_name"));
  ASSERT_NE(cn, nullptr);
  EXPECT_EQ(cn->GetValue(0), "dam");
}

TEST(VtkWriter, EmptyParticleSet) {
  const auto f = test::scratch_dir() / "p.vtu";
  write_particles_vtu(f, ParticleSet{}, ParticleMetadata{});
  auto g = read_vtu(f);
  EXPECT_EQ(g->GetNumberOfPoints(), 0);
  EXPECT_EQ(g->GetNumberOfCells(), 0);
}

TEST(VtkWriter, InconsistentSetThrowsAndKeepsTarget) {
  const auto dir = test::scratch_dir();
  const auto f = dir / "p.vtu";
  write_particles_vtu(f, make_set(3), {});
  const std::string before = test::read_text(f);
  ParticleSet bad = make_set(4);
  bad.density.pop_back();
  EXPECT_THROW(write_particles_vtu(f, bad, {}), Error);
  EXPECT_EQ(test::read_text(f), before);
  std::size_t entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++entries;
  EXPECT_EQ(entries, 1u);
}

TEST(VtkWriter, SurfacesReadBackWithBodiesAndNormals) {
  const auto f = test::scratch_dir() / "s.vtp";
  SurfaceSet s;
  s.dr = 0.2;
  s.local_origin = Vec3(1, 2, 3);
  SurfaceBody floor{"floor", FluidSide::Up, false, {}, {}};
  floor.mesh.vertices = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0)};
  floor.mesh.triangles = {{0, 1, 2}, {0, 2, 3}};
  SurfaceBody wall{"wall", FluidSide::Outside, false, {}, {}};
  wall.mesh.vertices = {Vec3(0, 0, 0), Vec3(0, 0, 1), Vec3(0, 1, 0)};
  wall.mesh.triangles = {{0, 2, 1}};  // (0,1,0) x (0,0,1): normal +x
  s.bodies = {floor, wall};
  write_surfaces_vtp(f, s);

  auto r = vtkSmartPointer<vtkXMLPolyDataReader>::New();
  r->SetFileName(f.c_str());
  r->Update();
  vtkPolyData* pd = r->GetOutput();
  ASSERT_EQ(pd->GetNumberOfPoints(), 7);
  ASSERT_EQ(pd->GetNumberOfPolys(), 3);
  // The wall's triangle indexes the wall's own vertices (offset by the floor's 4).
  auto ids = vtkSmartPointer<vtkIdList>::New();
  pd->GetCellPoints(2, ids);
  ASSERT_EQ(ids->GetNumberOfIds(), 3);
  EXPECT_EQ(ids->GetId(0), 4);
  EXPECT_EQ(ids->GetId(1), 6);
  EXPECT_EQ(ids->GetId(2), 5);
  vtkDataArray* body = pd->GetCellData()->GetArray("body");
  ASSERT_NE(body, nullptr);
  EXPECT_EQ(body->GetComponent(0, 0), 0.0);
  EXPECT_EQ(body->GetComponent(1, 0), 0.0);
  EXPECT_EQ(body->GetComponent(2, 0), 1.0);
  vtkDataArray* n = pd->GetCellData()->GetArray("normal");
  ASSERT_NE(n, nullptr);
  EXPECT_DOUBLE_EQ(n->GetComponent(0, 2), 1.0);
  EXPECT_DOUBLE_EQ(n->GetComponent(2, 0), 1.0);
  auto* names = vtkStringArray::SafeDownCast(pd->GetFieldData()->GetAbstractArray("body_names"));
  ASSERT_NE(names, nullptr);
  ASSERT_EQ(names->GetNumberOfValues(), 2);
  EXPECT_EQ(names->GetValue(1), "wall");
  auto* sides = vtkStringArray::SafeDownCast(pd->GetFieldData()->GetAbstractArray("fluid_side"));
  ASSERT_NE(sides, nullptr);
  EXPECT_EQ(sides->GetValue(0), "up");
  EXPECT_EQ(pd->GetFieldData()->GetArray("local_origin")->GetComponent(0, 2), 3.0);
}

}  // namespace
}  // namespace sphworks::io
