// Primitives and transforms: closed-form volumes and areas, outward winding, open faces.
#include "sphworks/core/error.hpp"
#include "sphworks/geometry/primitives.hpp"
#include "sphworks/geometry/transform.hpp"
#include "test_files.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <map>
#include <numbers>

using namespace sphworks;
using namespace sphworks::geometry;
using sphworks::test::mesh_area;
using sphworks::test::mesh_volume;
constexpr double kPi = std::numbers::pi;

namespace {
// Closed and consistently oriented: every directed edge appears once, its reverse once.
bool closed_and_consistent(const TriangleMesh& m) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> edges;
  for (const auto& t : m.triangles)
    for (int k = 0; k < 3; ++k) ++edges[{t[k], t[(k + 1) % 3]}];
  for (const auto& [e, n] : edges) {
    if (n != 1) return false;
    const auto r = edges.find({e.second, e.first});
    if (r == edges.end() || r->second != 1) return false;
  }
  return true;
}
}  // namespace

TEST(Primitives, BoxVolumeAreaAndWinding) {
  const Vec3 lo(-1, 0.5, 2), hi(2, 1.5, 4.5);
  const auto m = box_mesh(lo, hi);
  EXPECT_EQ(m.num_triangles(), 12u);
  EXPECT_EQ(m.num_vertices(), 8u);
  EXPECT_TRUE(closed_and_consistent(m));
  EXPECT_NEAR(mesh_volume(m), 3.0 * 1.0 * 2.5, 1e-12);
  EXPECT_NEAR(mesh_area(m), 2 * (3.0 * 1.0 + 3.0 * 2.5 + 1.0 * 2.5), 1e-12);
  // Outward: each face normal points away from the centre.
  const Vec3 c = 0.5 * (lo + hi);
  for (std::size_t t = 0; t < m.num_triangles(); ++t)
    EXPECT_GT(m.face_normal(t).dot(m.vertices[m.triangles[t][0]] - c), 0);
}

TEST(Primitives, BoxOpenFaces) {
  const auto m = box_mesh(Vec3(0, 0, 0), Vec3(1, 2, 3), {"+z"});
  EXPECT_EQ(m.num_triangles(), 10u);
  for (std::size_t t = 0; t < m.num_triangles(); ++t) EXPECT_LT(m.face_normal(t).z(), 0.5);
  const auto two = box_mesh(Vec3(0, 0, 0), Vec3(1, 1, 1), {"-x", "+x", "-y", "+y", "-z"});
  EXPECT_EQ(two.num_triangles(), 2u);
  EXPECT_EQ(two.num_vertices(), 4u);  // unused corners dropped
  EXPECT_NEAR(two.face_normal(0).z(), 1.0, 1e-15);
  try {
    box_mesh(Vec3(0, 0, 0), Vec3(1, 1, 1), {"top"});
    FAIL() << "unknown face accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'top'"), std::string::npos);
  }
  EXPECT_THROW(box_mesh(Vec3(0, 0, 0), Vec3(1, 0, 1)), InputError);
}

TEST(Primitives, CylinderMatchesPolygonVolume) {
  const int n = 48;
  const double r = 0.7, h = 2.5;
  const auto m = cylinder_mesh(Vec3(1, -2, 3), Vec3(1, 1, 0.5), r, h, n);
  EXPECT_TRUE(closed_and_consistent(m));
  EXPECT_EQ(m.num_triangles(), 4u * n);
  // Inscribed regular n-gon prism.
  const double polygon = 0.5 * n * r * r * std::sin(2 * kPi / n);
  EXPECT_NEAR(mesh_volume(m), polygon * h, 1e-12 * polygon * h);
  EXPECT_NEAR(mesh_volume(m), kPi * r * r * h, 0.01 * kPi * r * r * h);
  EXPECT_THROW(cylinder_mesh(Vec3::Zero(), Vec3::Zero(), 1, 1, 8), InputError);
}

TEST(Primitives, SpheresConvergeToBallVolume) {
  const double r = 1.3, exact = 4.0 / 3.0 * kPi * r * r * r;
  const Vec3 c(0.5, -1, 2);
  double prev = 1;
  for (int n : {8, 16, 32, 64}) {
    const auto m = uv_sphere_mesh(c, r, n, 2 * n);
    EXPECT_TRUE(closed_and_consistent(m));
    const double err = std::abs(mesh_volume(m) - exact) / exact;
    EXPECT_GT(mesh_volume(m), 0);
    EXPECT_LT(err, prev / 3.5) << "n = " << n;  // second order: error / 4 per doubling
    prev = err;
  }
  EXPECT_LT(prev, 2e-3);
  prev = 1;
  for (int s = 1; s <= 5; ++s) {
    const auto m = icosphere_mesh(c, r, s);
    EXPECT_EQ(m.num_triangles(), 20u << (2 * s));
    EXPECT_EQ(m.num_vertices(), 10u * (1u << (2 * s)) + 2);  // Euler: V = F/2 + 2
    for (const auto& v : m.vertices) ASSERT_NEAR((v - c).norm(), r, 1e-12);
    const double err = std::abs(mesh_volume(m) - exact) / exact;
    EXPECT_LT(err, prev / 3.5) << "subdivisions = " << s;
    prev = err;
  }
  EXPECT_LT(prev, 1e-3);
  EXPECT_TRUE(closed_and_consistent(icosphere_mesh(c, r, 2)));
}

TEST(Primitives, IcosphereSevenIsFast) {
  const auto t0 = std::chrono::steady_clock::now();
  const auto m = icosphere_mesh(Vec3::Zero(), 1, 7);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(m.num_triangles(), 327680u);
  EXPECT_LT(s, 2.0);  // a few tens of ms in Release; generous for sanitizer builds
  EXPECT_NEAR(mesh_volume(m), 4.0 / 3.0 * kPi, 5e-5 * 4.0 / 3.0 * kPi);  // error ~ 3.4e-5
}

TEST(Primitives, TorusConvergesToPappus) {
  const double R = 2, r = 0.5, exact = 2 * kPi * kPi * R * r * r;
  double prev = 1;
  for (int n : {12, 24, 48, 96}) {
    const auto m = torus_mesh(Vec3(1, 1, 1), R, r, 2 * n, n);
    EXPECT_TRUE(closed_and_consistent(m));
    EXPECT_GT(mesh_volume(m), 0);
    const double err = std::abs(mesh_volume(m) - exact) / exact;
    EXPECT_LT(err, prev / 3.5) << "n = " << n;
    prev = err;
  }
  EXPECT_LT(prev, 1e-3);
  EXPECT_THROW(torus_mesh(Vec3::Zero(), 1, 1, 8, 8), InputError);
}

TEST(Primitives, FlipWindingNegatesVolume) {
  auto m = torus_mesh(Vec3::Zero(), 3, 1, 24, 12);
  const double v = mesh_volume(m);
  flip_winding(m);
  EXPECT_NEAR(mesh_volume(m), -v, 1e-12 * v);
}

TEST(Transform, ScaleThenRotateXYZThenTranslate) {
  Transform t;
  t.scale = 2;
  t.rotate_deg = Vec3(90, 0, 90);
  t.translate = Vec3(10, 20, 30);
  // (1,0,0) -> scale (2,0,0) -> Rx90 (2,0,0) -> Rz90 (0,2,0) -> + T.
  EXPECT_LT((apply(t, Vec3(1, 0, 0)) - Vec3(10, 22, 30)).norm(), 1e-12);
  // (0,1,0) -> (0,2,0) -> Rx90 (0,0,2) -> Rz90 (0,0,2) -> + T.
  EXPECT_LT((apply(t, Vec3(0, 1, 0)) - Vec3(10, 20, 32)).norm(), 1e-12);
  // Order matters: y then z differs from z then y.
  Transform yz;
  yz.rotate_deg = Vec3(0, 90, 90);
  // (0,0,1) -> Ry90 (1,0,0) -> Rz90 (0,1,0).
  EXPECT_LT((apply(yz, Vec3(0, 0, 1)) - Vec3(0, 1, 0)).norm(), 1e-12);
}

TEST(Transform, MeshKeepsVolumeSignAndScales) {
  auto m = box_mesh(Vec3(0, 0, 0), Vec3(1, 2, 3));
  Transform t;
  t.scale = 0.5;
  t.rotate_deg = Vec3(30, -45, 10);
  t.translate = Vec3(5, 6, 7);
  apply(t, m);
  EXPECT_NEAR(mesh_volume(m), 6 * 0.125, 1e-12);
  Transform mirror;
  mirror.scale = -1;  // point reflection: winding restored, volume stays positive
  apply(mirror, m);
  EXPECT_NEAR(mesh_volume(m), 6 * 0.125, 1e-12);
}
