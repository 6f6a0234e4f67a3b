// Pressure maps: mesh refinement, the Shepard map, extremes, and the acceptance test of a
// hydrostatic tank wall written to a run folder and read back with VTK's own reader.
#include "sphworks/core/error.hpp"
#include "sphworks/geometry/primitives.hpp"
#include "sphworks/geometry/wall_sampling.hpp"
#include "sphworks/io/particle_file.hpp"
#include "sphworks/io/surface_file.hpp"
#include "sphworks/post/pressure_map.hpp"
#include "test_support.hpp"

#include <vtkDoubleArray.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkXMLPolyDataReader.h>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <sstream>

namespace fs = std::filesystem;
using namespace sphworks;
namespace g = sphworks::geometry;

namespace {

double area(const TriangleMesh& m, Vec3* vector_area = nullptr) {
  double a = 0;
  Vec3 va = Vec3::Zero();
  for (const auto& t : m.triangles) {
    const Vec3 c = (m.vertices[t[1]] - m.vertices[t[0]]).cross(m.vertices[t[2]] - m.vertices[t[0]]);
    a += 0.5 * c.norm();
    va += 0.5 * c;
  }
  if (vector_area) *vector_area = va;
  return a;
}

double max_edge(const TriangleMesh& m) {
  double e = 0;
  for (const auto& t : m.triangles)
    for (int k = 0; k < 3; ++k) e = std::max(e, (m.vertices[t[k]] - m.vertices[t[(k + 1) % 3]]).norm());
  return e;
}

// Edge -> number of triangles using it (a closed conforming mesh has 2 everywhere).
std::map<std::pair<std::uint32_t, std::uint32_t>, int> edge_use(const TriangleMesh& m) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> use;
  for (const auto& t : m.triangles)
    for (int k = 0; k < 3; ++k) {
      auto a = t[k], b = t[(k + 1) % 3];
      ++use[{std::min(a, b), std::max(a, b)}];
    }
  return use;
}

struct ReadMap {
  std::vector<Vec3> points;
  std::map<std::string, std::vector<double>> arrays;
  double time = std::nan("");
};

ReadMap read_vtp(const fs::path& path) {
  auto r = vtkSmartPointer<vtkXMLPolyDataReader>::New();
  r->SetFileName(path.c_str());
  r->Update();
  vtkPolyData* poly = r->GetOutput();
  ReadMap m;
  for (vtkIdType i = 0; i < poly->GetNumberOfPoints(); ++i) {
    double x[3];
    poly->GetPoint(i, x);
    m.points.emplace_back(x[0], x[1], x[2]);
  }
  vtkPointData* pd = poly->GetPointData();
  for (int k = 0; k < pd->GetNumberOfArrays(); ++k) {
    vtkDataArray* a = pd->GetArray(k);
    auto& v = m.arrays[a->GetName()];
    for (vtkIdType i = 0; i < a->GetNumberOfTuples(); ++i) v.push_back(a->GetTuple1(i));
  }
  if (auto* t = poly->GetFieldData()->GetArray("TimeValue")) m.time = t->GetTuple1(0);
  return m;
}

}  // namespace

TEST(RefineMesh, BoxEdgesBelowDrConformingSameSurface) {
  const TriangleMesh box = g::box_mesh(Vec3(0, 0, 0), Vec3(1.0, 0.4, 0.3));
  ASSERT_EQ(box.num_triangles(), 12u);
  const double dr = 0.037;
  const TriangleMesh m = post::refine_mesh(box, dr);
  EXPECT_LE(max_edge(m), dr);
  EXPECT_GT(m.num_triangles(), 12u * 100);
  // The surface is unchanged: same area, same (zero) vector area of the closed surface, every
  // vertex on the box's boundary, the first 8 vertices untouched.
  Vec3 va0, va1;
  EXPECT_NEAR(area(m, &va1), area(box, &va0), 1e-12);
  EXPECT_LT((va1 - va0).norm(), 1e-12);
  for (std::size_t i = 0; i < box.num_vertices(); ++i) EXPECT_EQ(m.vertices[i], box.vertices[i]);
  for (const Vec3& v : m.vertices) {
    const double d = std::min({v.x(), 1.0 - v.x(), v.y(), 0.4 - v.y(), v.z(), 0.3 - v.z()});
    EXPECT_NEAR(d, 0.0, 1e-15);
  }
  // Conforming: every edge of the closed surface is used by exactly two triangles.
  for (const auto& [e, n] : edge_use(m)) ASSERT_EQ(n, 2) << e.first << "-" << e.second;
  // Winding kept: every small triangle's normal is its box face's outward normal.
  for (std::size_t t = 0; t < m.num_triangles(); ++t) {
    const Vec3 n = m.face_normal(t);
    const auto& tri = m.triangles[t];
    const Vec3 c = (m.vertices[tri[0]] + m.vertices[tri[1]] + m.vertices[tri[2]]) / 3.0;
    const Vec3 outward = c.x() < 1e-12 ? Vec3(-1, 0, 0) : c.x() > 1 - 1e-12 ? Vec3(1, 0, 0)
                       : c.y() < 1e-12 ? Vec3(0, -1, 0) : c.y() > 0.4 - 1e-12 ? Vec3(0, 1, 0)
                       : c.z() < 1e-12 ? Vec3(0, 0, -1) : Vec3(0, 0, 1);
    ASSERT_GT(n.dot(outward), 1 - 1e-9) << t;
  }
}

TEST(RefineMesh, LeavesFineTrianglesAloneAndRefusesBadEdge) {
  const TriangleMesh box = g::box_mesh(Vec3(0, 0, 0), Vec3(0.1, 0.1, 0.1));
  const TriangleMesh same = post::refine_mesh(box, 0.2);  // diagonals 0.141 < 0.2
  EXPECT_EQ(same.triangles, box.triangles);
  EXPECT_EQ(same.vertices, box.vertices);
  EXPECT_THROW(post::refine_mesh(box, 0.0), Error);
  // An open mesh (the tank without its lid) stays conforming inside: border edges once.
  const TriangleMesh tank = post::refine_mesh(g::box_mesh(Vec3::Zero(), Vec3::Ones(), {"+z"}), 0.1);
  int border = 0;
  for (const auto& [e, n] : edge_use(tank)) {
    ASSERT_LE(n, 2);
    border += n == 1;
  }
  EXPECT_GE(border, 4 * 10);  // the rim, split into >= 10 pieces per side
}

TEST(ShepardMap, UniformExactLinearExactInsideNanWhereNoWall) {
  const double dr = 0.02, h = 1.5 * dr;
  post::WallSamples w;
  for (int i = 0; i < 40; ++i)
    for (int j = 0; j < 40; ++j) {
      const Vec3 x((i + 0.5) * dr, (j + 0.5) * dr, 0);
      w.position.push_back(x);
      w.pressure.push_back(1000 + 5e4 * x.x() - 2e4 * x.y());
      w.volume.push_back(dr * dr * dr);
    }
  const std::vector<Vec3> pts{{0.4, 0.4, 0}, {0.31, 0.22, 0.005}, {2.0, 2.0, 0}};
  const auto m = post::shepard_map(pts, w, sph::KernelName::Wendland, h);
  // Symmetric lattice around the points: the linear field is reproduced to round-off.
  EXPECT_NEAR(m.p[0], 1000 + 5e4 * 0.4 - 2e4 * 0.4, 1e-8);
  EXPECT_GT(m.samples[0], 20);
  EXPECT_TRUE(std::isnan(m.p[2]));
  EXPECT_EQ(m.samples[2], 0);
  for (double& p : w.pressure) p = 1234.5;
  const auto u = post::shepard_map(pts, w, sph::KernelName::Quartic, h);
  EXPECT_NEAR(u.p[0], 1234.5, 1e-9);
  EXPECT_NEAR(u.p[1], 1234.5, 1e-9);
}

TEST(ShepardMap, AThinPlateFaceReadsOnlyItsOwnSide) {
  // A plate 0.5 dr thick: top face (normal +z) at 1000 Pa, bottom face (normal -z) at 5000 Pa,
  // both within one kernel support of either face's vertices.
  const double dr = 0.02, h = 1.5 * dr, t = 0.5 * dr;
  post::WallSamples w;
  for (int side = 0; side < 2; ++side)
    for (int i = 0; i < 30; ++i)
      for (int j = 0; j < 30; ++j) {
        w.position.emplace_back((i + 0.5) * dr, (j + 0.5) * dr, side ? t : 0.0);
        w.pressure.push_back(side ? 1000.0 : 5000.0);
        w.volume.push_back(dr * dr * dr);
        w.normal.emplace_back(0, 0, side ? 1.0 : -1.0);
      }
  const std::vector<Vec3> pts{{0.3, 0.3, t}, {0.3, 0.3, 0.0}};
  const std::vector<Vec3> nrm{{0, 0, 1}, {0, 0, -1}};
  const auto m = post::shepard_map(pts, w, sph::KernelName::Wendland, h, &nrm);
  EXPECT_NEAR(m.p[0], 1000.0, 1e-9);
  EXPECT_NEAR(m.p[1], 5000.0, 1e-9);
  const auto mixed = post::shepard_map(pts, w, sph::KernelName::Wendland, h);  // no normals
  EXPECT_GT(mixed.p[0], 2000.0);
  // Vertex normals of a box: a corner's is the diagonal, a face vertex's the face normal.
  const auto box = post::refine_mesh(g::box_mesh(Vec3::Zero(), Vec3::Ones()), 0.5);
  const auto vn = post::vertex_normals(box);
  for (std::size_t i = 0; i < box.num_vertices(); ++i) {
    const Vec3& v = box.vertices[i];
    int on = 0;
    Vec3 expect = Vec3::Zero();
    for (int k = 0; k < 3; ++k) {
      if (v[k] == 0) expect[k] = -1, ++on;
      if (v[k] == 1) expect[k] = 1, ++on;
    }
    if (on == 1 || on == 3) {
      EXPECT_LT((vn[i] - expect.normalized()).norm(), 1e-12) << v.transpose();
    }
  }
}

TEST(PressureExtremes, MaxMinAndTheirTimes) {
  post::PressureExtremes e;
  const double nan = std::nan("");
  e.add({1.0, 5.0, nan}, 0.1);
  e.add({3.0, -2.0, nan}, 0.2);
  e.add({3.0, 4.0, 7.0}, 0.3);
  EXPECT_EQ(e.p_max[0], 3.0);
  EXPECT_EQ(e.t_max[0], 0.2);  // the tie at 0.3 keeps the first time
  EXPECT_EQ(e.p_min[0], 1.0);
  EXPECT_EQ(e.t_min[0], 0.1);
  EXPECT_EQ(e.p_max[1], 5.0);
  EXPECT_EQ(e.t_max[1], 0.1);
  EXPECT_EQ(e.p_min[1], -2.0);
  EXPECT_EQ(e.t_min[1], 0.2);
  EXPECT_EQ(e.p_max[2], 7.0);
  EXPECT_EQ(e.t_min[2], 0.3);
}

// The acceptance test: a tank (open top) with sph-wall's wall particles, p = rho g d on every
// wall particle (d = depth below the free level, 0 above it), written as a run folder; the
// map read back with vtkXMLPolyDataReader must be within 0.02 rho g H everywhere and within 2 %
// for d >= 2h. The tank mesh has 10 triangles: the map must come from the refined mesh.
TEST(PressureMapAcceptance, HydrostaticTankWall) {
  const auto dir = sphworks::test::scratch_dir();
  const double dr = 0.025, rho = 1000, grav = 9.81, H = 0.8;  // water 0.8 m deep, walls 1.0 m
  const Vec3 lo(0, 0, 0), hi(0.6, 0.5, 1.0);
  // A georeferenced-looking origin in both files, different, to check the frames meet.
  io::SurfaceSet s;
  s.dr = dr;
  s.local_origin = Vec3(1000, 2000, 0);
  io::SurfaceBody tank;
  tank.name = "tank";
  tank.fluid_side = io::FluidSide::Inside;
  tank.closed = false;
  tank.open_faces = {"+z"};
  tank.mesh = g::box_mesh(lo, hi, {"+z"});
  g::flip_winding(tank.mesh);
  s.bodies = {tank};
  io::write_surface_file(dir / "surfaces.h5", s);

  g::WallOptions o;
  o.dr = dr;
  g::WallReport rep;
  ParticleSet ps = g::generate_walls(s, {{"tank", 0, io::FluidSide::Inside, 2, 0.0}}, o, rep);
  std::size_t walls = 0;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    const double d = H - ps.position[i].z();
    ps.pressure[i] = rho * grav * std::max(d, 0.0);
    walls += ps.kind[i] == Kind::Wall;
  }
  ASSERT_GT(walls, 1000u);
  // The snapshot stores positions relative to its own origin, 0.5 m below the surfaces'.
  const Vec3 snap_origin(1000, 2000, -0.5);
  for (auto& x : ps.position) x -= snap_origin - s.local_origin;
  io::ParticleMetadata meta;
  meta.dr = dr;
  meta.time = 0.25;
  meta.local_origin = snap_origin;
  meta.next_id = ps.size();
  fs::create_directories(dir / "out");
  io::write_particle_file(dir / "out/snap_000000.h5", ps, meta, 0,
                          std::vector<std::string>{"id", "kind", "body", "position", "pressure",
                                                   "volume", "normal"});

  post::PressureMapOptions opt;
  opt.interpolation = {sph::KernelName::Wendland, 1.5};
  Log log(std::cerr, LogLevel::Warn);
  const auto r = post::pressure_maps(dir, opt, log);
  ASSERT_EQ(r.bodies.size(), 1u);
  EXPECT_EQ(r.bodies[0].input_triangles, 10u);
  EXPECT_EQ(r.bodies[0].dry_vertices, 0u);

  const auto m = read_vtp(dir / "post/pressure_tank_000000.vtp");
  EXPECT_DOUBLE_EQ(m.time, 0.25);
  ASSERT_GT(m.points.size(), 2000u);
  const auto& p = m.arrays.at("p");
  ASSERT_EQ(p.size(), m.points.size());
  const double h = 1.5 * dr, pH = rho * grav * H;
  double worst_abs = 0, worst_rel = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double d = H - m.points[i].z();
    const double exact = rho * grav * std::max(d, 0.0);
    ASSERT_FALSE(std::isnan(p[i])) << m.points[i].transpose();
    worst_abs = std::max(worst_abs, std::abs(p[i] - exact) / pH);
    if (d >= 2 * h) worst_rel = std::max(worst_rel, std::abs(p[i] - exact) / exact);
  }
  std::cerr << "hydrostatic tank: max |p - rho g d| = " << worst_abs
            << " rho g H, max relative error for d >= 2h = " << worst_rel << "\n";
  EXPECT_LE(worst_abs, 0.02);
  EXPECT_LE(worst_rel, 0.02);
  // The refined mesh alone and the summary (one snapshot: p_max = p_min = p).
  EXPECT_TRUE(fs::exists(dir / "post/pressure_tank_mesh.vtp"));
  const auto sum = read_vtp(dir / "post/pressure_tank_summary.vtp");
  EXPECT_EQ(sum.arrays.at("p_max"), p);
  EXPECT_EQ(sum.arrays.at("p_min"), p);
  EXPECT_TRUE(fs::exists(dir / "post/pressure_tank.pvd"));
}
