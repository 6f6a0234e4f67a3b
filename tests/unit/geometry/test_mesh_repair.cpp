// Mesh repair (CGAL PMP), closedness, volume, and the Solid / SurfaceDistance basics.
#include "sphworks/core/error.hpp"
#include "sphworks/geometry/mesh_repair.hpp"
#include "sphworks/geometry/solid.hpp"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace sphworks::geometry {
namespace {

// Unit cube [0,1]^3, 8 shared vertices, 12 triangles wound counter-clockwise seen from outside.
TriangleMesh unit_cube() {
  TriangleMesh m;
  for (int v = 0; v < 8; ++v) m.vertices.emplace_back(v & 1, (v >> 1) & 1, (v >> 2) & 1);
  // Faces as quads (a, b, c, d), counter-clockwise from outside.
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    m.triangles.push_back({std::uint32_t(q[0]), std::uint32_t(q[1]), std::uint32_t(q[2])});
    m.triangles.push_back({std::uint32_t(q[0]), std::uint32_t(q[2]), std::uint32_t(q[3])});
  }
  return m;
}

void flip(TriangleMesh& m, std::size_t t) { std::swap(m.triangles[t][1], m.triangles[t][2]); }

TEST(MeshRepair, UnitCubeVolumeAndClosed) {
  const TriangleMesh cube = unit_cube();
  EXPECT_NEAR(mesh_volume(cube), 1.0, 1e-14);
  EXPECT_TRUE(is_closed(cube));
  TriangleMesh copy = cube;
  const RepairReport rep = prepare_closed_mesh(copy, {}, "cube.stl");
  EXPECT_EQ(rep.reoriented_faces, 0u);
  EXPECT_FALSE(rep.flipped_whole);
  EXPECT_EQ(rep.border_edges, 0u);
  EXPECT_EQ(rep.summary(), "");
  EXPECT_EQ(copy.num_triangles(), 12u);
  EXPECT_NEAR(mesh_volume(copy), 1.0, 1e-14);
}

TEST(MeshRepair, OneFlippedFaceIsReoriented) {
  TriangleMesh cube = unit_cube();
  flip(cube, 4);  // both triangles of the -y face
  flip(cube, 5);
  const RepairReport rep = prepare_closed_mesh(cube, {}, "cube.stl");
  EXPECT_EQ(rep.reoriented_faces, 2u);
  EXPECT_FALSE(rep.flipped_whole);
  EXPECT_NE(rep.summary().find("reoriented faces 2"), std::string::npos) << rep.summary();
  EXPECT_NEAR(mesh_volume(cube), 1.0, 1e-14);
  // Every face normal now points away from the centre.
  for (std::size_t t = 0; t < cube.num_triangles(); ++t) {
    const auto& f = cube.triangles[t];
    const Vec3 c = (cube.vertices[f[0]] + cube.vertices[f[1]] + cube.vertices[f[2]]) / 3.0;
    const Vec3 n = (cube.vertices[f[1]] - cube.vertices[f[0]]).cross(cube.vertices[f[2]] - cube.vertices[f[0]]);
    EXPECT_GT(n.dot(c - Vec3(0.5, 0.5, 0.5)), 0.0) << "triangle " << t;
  }
}

TEST(MeshRepair, InsideOutCubeIsFlippedWhole) {
  TriangleMesh cube = unit_cube();
  for (std::size_t t = 0; t < cube.num_triangles(); ++t) flip(cube, t);
  EXPECT_NEAR(mesh_volume(cube), -1.0, 1e-14);
  const RepairReport rep = prepare_closed_mesh(cube, {}, "cube.stl");
  EXPECT_TRUE(rep.flipped_whole);
  EXPECT_EQ(rep.reoriented_faces, 0u);
  EXPECT_NEAR(mesh_volume(cube), 1.0, 1e-14);
}

TEST(MeshRepair, MissingTriangleThrowsWithHoleBox) {
  TriangleMesh cube = unit_cube();
  // Triangle (4, 5, 7) of the top face: vertices (0,0,1), (1,0,1), (1,1,1).
  cube.triangles.erase(cube.triangles.begin() + 2);
  EXPECT_FALSE(is_closed(cube));
  try {
    prepare_closed_mesh(cube, {0.0, "geometry.tank"}, "tank.stl");
    FAIL() << "no exception";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("tank.stl"), std::string::npos) << msg;
    EXPECT_NE(msg.find("3 border edges"), std::string::npos) << msg;
    EXPECT_NE(msg.find("[0, 0, 1]"), std::string::npos) << msg;
    EXPECT_NE(msg.find("[1, 1, 1]"), std::string::npos) << msg;
    EXPECT_NE(msg.find("geometry.tank.weld"), std::string::npos) << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << "one line: " << msg;
  }
}

TEST(MeshRepair, DuplicateAndDegenerateTrianglesRemoved) {
  TriangleMesh cube = unit_cube();
  cube.triangles.push_back(cube.triangles[0]);  // exact duplicate
  cube.triangles.push_back({3, 3, 1});          // repeated vertex
  const RepairReport rep = prepare_closed_mesh(cube, {}, "cube.stl");
  EXPECT_EQ(rep.removed_duplicates, 1u);
  EXPECT_EQ(rep.removed_degenerate, 1u);
  EXPECT_EQ(cube.num_triangles(), 12u);
  EXPECT_NEAR(mesh_volume(cube), 1.0, 1e-14);
}

// An STL-like soup: every triangle has its own three vertices, each moved by up to 1e-7.
TriangleMesh jittered_soup() {
  const TriangleMesh cube = unit_cube();
  TriangleMesh soup;
  std::mt19937_64 rng(12345);
  for (const auto& t : cube.triangles) {
    const auto base = static_cast<std::uint32_t>(soup.vertices.size());
    for (auto i : t) {
      Vec3 p = cube.vertices[i];
      for (int a = 0; a < 3; ++a) p[a] += 1e-7 * (2.0 * (rng() >> 11) * 0x1.0p-53 - 1.0);
      soup.vertices.push_back(p);
    }
    soup.triangles.push_back({base, base + 1, base + 2});
  }
  return soup;
}

TEST(MeshRepair, WeldToleranceClosesJitteredSoup) {
  TriangleMesh exact_only = jittered_soup();
  EXPECT_FALSE(is_closed(exact_only));
  try {
    prepare_closed_mesh(exact_only, {}, "soup.stl");
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("36 border edges"), std::string::npos) << e.what();
  }
  TriangleMesh welded = jittered_soup();
  const RepairReport rep = prepare_closed_mesh(welded, {1e-6, ""}, "soup.stl");
  EXPECT_EQ(rep.welded_vertices, 36u - 8u);
  EXPECT_EQ(welded.num_vertices(), 8u);
  EXPECT_TRUE(is_closed(welded));
  EXPECT_NEAR(mesh_volume(welded), 1.0, 1e-6);
}

TEST(MeshRepair, EmptyMeshIsAnInputError) {
  TriangleMesh empty;
  EXPECT_THROW(prepare_closed_mesh(empty, {}, "empty.stl"), InputError);
}

TEST(Solid, InsideDistanceAndSurfaceConvention) {
  const Solid cube(unit_cube());
  EXPECT_EQ(cube.num_triangles(), 12u);
  EXPECT_TRUE(cube.inside({0.5, 0.5, 0.5}));
  EXPECT_FALSE(cube.inside({1.5, 0.5, 0.5}));
  EXPECT_FALSE(cube.inside({1.0, 0.5, 0.5}));  // on the surface: outside
  EXPECT_FALSE(cube.inside({1.0, 1.0, 1.0}));  // on a corner: outside
  EXPECT_NEAR(cube.squared_distance({0.5, 0.5, 0.8}), 0.04, 1e-15);
  EXPECT_NEAR(cube.squared_distance({2.0, 0.5, 0.5}), 1.0, 1e-15);

  // A column through the cube's interior and one along its edge (the degenerate path).
  std::vector<std::uint8_t> in;
  ColumnOutcome o = cube.classify_column(0.3, 0.6, -0.25, 0.25, 7, in);  // z = -0.25 ... 1.25
  EXPECT_FALSE(o.fallback);
  EXPECT_EQ(o.exact_tests, 2u);  // z = 0 and z = 1 lie on the surface
  EXPECT_EQ(in, (std::vector<std::uint8_t>{0, 0, 1, 1, 1, 0, 0}));
  o = cube.classify_column(0.5, 0.5, -0.25, 0.25, 7, in);  // through the faces' diagonals
  EXPECT_TRUE(o.fallback);
  EXPECT_EQ(in, (std::vector<std::uint8_t>{0, 0, 1, 1, 1, 0, 0}));
  o = cube.classify_column(1.0, 0.5, -0.25, 0.25, 7, in);  // in the +x face
  EXPECT_TRUE(o.fallback);
  EXPECT_EQ(in, std::vector<std::uint8_t>(7, 0));
  EXPECT_THROW(Solid(TriangleMesh{}), Error);
}

TEST(SurfaceDistance, BallQueryAgreesWithDistance) {
  TriangleMesh open = unit_cube();
  open.triangles.resize(10);  // drop the +x face: an open surface
  open.triangles.push_back({0, 0, 1});  // degenerate, skipped
  const SurfaceDistance sd(open);
  EXPECT_EQ(sd.num_triangles(), 10u);
  std::mt19937_64 rng(7);
  auto u = [&] { return (rng() >> 11) * 0x1.0p-53; };
  int near = 0;
  for (int n = 0; n < 2000; ++n) {
    const Vec3 p(3 * u() - 1, 3 * u() - 1, 3 * u() - 1);
    const double d = std::sqrt(sd.squared_distance(p));
    const double q = 0.6 * u();
    if (std::abs(d - q) < 1e-9) continue;  // no ties
    EXPECT_EQ(sd.closer_than(p, q), d < q) << p.transpose() << " d=" << d << " q=" << q;
    near += d < q;
  }
  EXPECT_GT(near, 100);
  // Points beyond the missing face are only as close as its neighbours' edges.
  EXPECT_NEAR(sd.squared_distance({1.2, 0.5, 0.5}), 0.5 * 0.5 + 0.2 * 0.2, 1e-15);
  EXPECT_EQ(SurfaceDistance(TriangleMesh{}).squared_distance({0, 0, 0}),
            std::numeric_limits<double>::infinity());
}

}  // namespace
}  // namespace sphworks::geometry
