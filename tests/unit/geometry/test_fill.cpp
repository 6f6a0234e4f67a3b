// Lattice fill accuracy: particle volume against mesh volume (sphere, torus, an STL file),
// exact closed-form counts in boxes (including nodes on the faces and columns along edges),
// and the SPHERIC test 2 water column count of design §6.
#include "sphworks/core/error.hpp"
#include "sphworks/geometry/fill.hpp"
#include "sphworks/geometry/mesh_import.hpp"
#include "sphworks/geometry/mesh_repair.hpp"
#include "test_files.hpp"
#include "test_support.hpp"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>
#include <random>
#include <set>

namespace sphworks::geometry {
namespace {

using std::numbers::pi;

// --- small mesh builders (independent of the library's primitives) ---------------------------

TriangleMesh icosphere(double R, int subdivisions) {
  const double t = (1 + std::sqrt(5.0)) / 2;
  TriangleMesh m;
  for (Vec3 v : {Vec3(-1, t, 0), Vec3(1, t, 0), Vec3(-1, -t, 0), Vec3(1, -t, 0), Vec3(0, -1, t),
                 Vec3(0, 1, t), Vec3(0, -1, -t), Vec3(0, 1, -t), Vec3(t, 0, -1), Vec3(t, 0, 1),
                 Vec3(-t, 0, -1), Vec3(-t, 0, 1)})
    m.vertices.push_back(v.normalized());
  m.triangles = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                 {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                 {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                 {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (int s = 0; s < subdivisions; ++s) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> mid;
    auto middle = [&](std::uint32_t a, std::uint32_t b) {
      auto key = std::minmax(a, b);
      auto [it, fresh] = mid.emplace(key, static_cast<std::uint32_t>(m.vertices.size()));
      if (fresh) m.vertices.push_back((m.vertices[a] + m.vertices[b]).normalized());
      return it->second;
    };
    std::vector<std::array<std::uint32_t, 3>> next;
    for (auto [a, b, c] : m.triangles) {
      const auto ab = middle(a, b), bc = middle(b, c), ca = middle(c, a);
      next.insert(next.end(), {{a, ab, ca}, {b, bc, ab}, {c, ca, bc}, {ab, bc, ca}});
    }
    m.triangles = std::move(next);
  }
  for (auto& v : m.vertices) v *= R;
  return m;
}

// Torus about z: quads (u_i, v_j) ... counter-clockwise from outside (d/du x d/dv is outward).
TriangleMesh torus(double R, double r, int nu, int nv) {
  TriangleMesh m;
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const double u = 2 * pi * i / nu, v = 2 * pi * j / nv;
      m.vertices.emplace_back((R + r * std::cos(v)) * std::cos(u), (R + r * std::cos(v)) * std::sin(u),
                              r * std::sin(v));
    }
  auto id = [&](int i, int j) { return static_cast<std::uint32_t>((i % nu) * nv + (j % nv)); };
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const auto a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
      m.triangles.push_back({a, b, c});
      m.triangles.push_back({a, c, d});
    }
  return m;
}

TriangleMesh box(const Vec3& lo, const Vec3& hi, bool open_top = false) {
  TriangleMesh m;
  for (int v = 0; v < 8; ++v)
    m.vertices.emplace_back(v & 1 ? hi.x() : lo.x(), v & 2 ? hi.y() : lo.y(), v & 4 ? hi.z() : lo.z());
  const int quads[6][4] = {{0, 2, 3, 1}, {0, 1, 5, 4}, {2, 6, 7, 3},
                           {0, 4, 6, 2}, {1, 3, 7, 5}, {4, 5, 7, 6}};  // +z last
  for (int f = 0; f < (open_top ? 5 : 6); ++f) {
    const auto* q = quads[f];
    m.triangles.push_back({std::uint32_t(q[0]), std::uint32_t(q[1]), std::uint32_t(q[2])});
    m.triangles.push_back({std::uint32_t(q[0]), std::uint32_t(q[2]), std::uint32_t(q[3])});
  }
  return m;
}

// Deterministic offsets in [0, 1)^3 (raw mt19937_64 output is fixed by the standard).
std::vector<Vec3> offsets(int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  auto u = [&] { return static_cast<double>(rng() >> 11) * 0x1.0p-53; };
  std::vector<Vec3> o;
  for (int i = 0; i < n; ++i) o.emplace_back(u(), u(), u());
  return o;
}

FillResult fill(const Solid& solid, const Lattice& lattice, const SurfaceDistance* clear, double c,
                int threads = 0) {
  FillRequest rq;
  rq.lattice = lattice;
  rq.fluid_volumes = {&solid};
  rq.clearance_surfaces = clear;
  rq.clearance = c;
  rq.box_min = solid.bbox_min();
  rq.box_max = solid.bbox_max();
  rq.threads = threads;
  return fill_lattice(rq);
}

// Particle volume count * dr^3 against V for 10 lattice offsets: each within 1 %, the mean of
// the signed relative errors within 0.2 % (the sampling error averages out over offsets, a bias
// of the classification would not).
void expect_volume(const Solid& solid, double dr, double V, const SurfaceDistance* clear, double c,
                   std::uint64_t seed) {
  double mean = 0;
  for (const Vec3& o : offsets(10, seed)) {
    const FillResult r = fill(solid, Lattice{dr * o, dr}, clear, c);
    const double rel = (static_cast<double>(r.positions.size()) * dr * dr * dr - V) / V;
    EXPECT_LT(std::abs(rel), 0.01) << "offset " << o.transpose();
    mean += rel / 10;
  }
  EXPECT_LT(std::abs(mean), 0.002);
}

TEST(Fill, SphereVolume) {
  const double R = 1.0, dr = 0.1;  // 20 particles across the diameter
  const TriangleMesh mesh = icosphere(R, 6);  // 81,920 triangles
  const double V = mesh_volume(mesh), exact = 4.0 / 3.0 * pi * R * R * R;
  // The inscribed mesh is 0.01 % smaller than the sphere, far below the tolerances below.
  EXPECT_LT(std::abs(V - exact) / exact, 5e-4);
  const Solid solid(mesh);
  expect_volume(solid, dr, V, nullptr, 0, 1);
  // Clearance c from the sphere's own surface keeps the mesh offset inwards by c, which for an
  // inscribed polyhedron this fine is the mesh scaled by (R - c)/R (difference ~3c/R * 1e-4).
  const SurfaceDistance surface(mesh);
  const double c = 0.25 * dr;
  expect_volume(solid, dr, V * std::pow((R - c) / R, 3), &surface, c, 2);
}

TEST(Fill, TorusVolume) {
  const double r = 1.0, R = 2 * r, dr = 0.1;  // tube diameter 2r = 20 dr
  const TriangleMesh mesh = torus(R, r, 256, 96);
  const double V = mesh_volume(mesh), exact = 2 * pi * pi * R * r * r;
  EXPECT_LT(std::abs(V - exact) / exact, 1e-3);  // polygonal tube and ring: 0.08 % smaller
  const Solid solid(mesh);
  expect_volume(solid, dr, V, nullptr, 0, 3);
  // Inward offset of a regular-polygon tube by c is the polygon with apothem reduced by c:
  // volume ratio ((r - c)/r)^2 up to ~2c/r * (1 - cos(pi/96)) = 3e-5.
  const SurfaceDistance surface(mesh);
  const double c = 0.25 * dr;
  expect_volume(solid, dr, V * std::pow((r - c) / r, 2), &surface, c, 4);
}

// A "house" (2 x 2 x 2 cube with a pyramid roof of height 1), turned to a generic orientation,
// through an ASCII STL file, assimp import and repair: the full path of a user's mesh.
TEST(Fill, StlHouseVolume) {
  TriangleMesh house = box(Vec3(-1, -1, -1), Vec3(1, 1, 1));
  house.triangles.erase(house.triangles.end() - 2, house.triangles.end());  // open the top
  house.vertices.emplace_back(0, 0, 2);                                        // apex, index 8
  for (auto [a, b] : {std::pair{4u, 5u}, {5u, 7u}, {7u, 6u}, {6u, 4u}}) house.triangles.push_back({a, b, 8u});
  const Eigen::Matrix3d rot = (Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()) *
                               Eigen::AngleAxisd(0.3, Vec3(-2, 1, 0.5).normalized())).toRotationMatrix();
  for (auto& v : house.vertices) v = rot * v + Vec3(0.3, -0.2, 0.1);
  const auto file = test::scratch_dir() / "house.stl";
  test::write_stl_ascii(file, house);
  TriangleMesh read = read_mesh(file);
  prepare_closed_mesh(read, {}, file.string());
  const double V = mesh_volume(read);
  EXPECT_NEAR(V, 8.0 + 4.0 / 3.0, 1e-5);  // assimp keeps float coordinates
  const Solid solid(read);
  expect_volume(solid, 0.1, V, nullptr, 0, 5);
}

// --- exact counts in boxes -----------------------------------------------------------------
// Coordinates are integers times q = 2^-10 m, so every node and face is exact in double and the
// expected count follows from the lattice formula x_i = o + (i + 1/2) dr in integer arithmetic.
constexpr double q = 0x1.0p-10;
constexpr std::int64_t D = 128;  // dr = 0.125 m

std::int64_t strict_count(std::int64_t o, std::int64_t lo, std::int64_t hi) {
  std::int64_t n = 0;
  for (std::int64_t i = -1000; i <= 1000; ++i) {
    const std::int64_t x2 = 2 * o + D * (2 * i + 1);  // twice the node coordinate
    n += (2 * lo < x2 && x2 < 2 * hi);
  }
  return n;
}

struct IBox {
  std::array<std::int64_t, 3> lo, hi;
  Vec3 vlo() const { return Vec3(lo[0], lo[1], lo[2]) * q; }
  Vec3 vhi() const { return Vec3(hi[0], hi[1], hi[2]) * q; }
};

std::int64_t strict_count(const std::array<std::int64_t, 3>& o, const IBox& b) {
  std::int64_t n = 1;
  for (int a = 0; a < 3; ++a) n *= strict_count(o[a], b.lo[a], b.hi[a]);
  return n;
}

void expect_canonical_order(const std::vector<Vec3>& p) {
  for (std::size_t n = 1; n < p.size(); ++n)
    ASSERT_TRUE(std::lexicographical_compare(p[n - 1].data(), p[n - 1].data() + 3, p[n].data(),
                                             p[n].data() + 3))
        << "not sorted by (i, j, k) at " << n;
}

TEST(Fill, BoxGenericExactCount) {
  const std::array<std::int64_t, 3> o{37, -211, 1000};
  const IBox b{{100, -300, 1003}, {2345, 1777, 2999}};
  const Solid solid(box(b.vlo(), b.vhi()));
  const Lattice L{Vec3(o[0], o[1], o[2]) * q, D * q};
  const FillResult r1 = fill(solid, L, nullptr, 0, 1);
  EXPECT_EQ(static_cast<std::int64_t>(r1.positions.size()), strict_count(o, b));
  EXPECT_EQ(r1.fallback_columns, 0u);
  expect_canonical_order(r1.positions);
  // Two threads: the same positions in the same order.
  const FillResult r2 = fill(solid, L, nullptr, 0, 2);
  EXPECT_EQ(r1.positions, r2.positions);
}

TEST(Fill, BoxOnNodesUsesExactFallback) {
  // Faces through node planes in every axis, and a square xy section so columns also run along
  // the triangulation diagonals of the top and bottom faces: nodes on the surface are outside.
  const std::array<std::int64_t, 3> o{64, -64, 16};
  auto node = [&](int a, std::int64_t i) { return o[a] + D * i + D / 2; };
  const IBox b{{node(0, 2), node(1, -3), node(2, 1)}, {node(0, 12), node(1, 7), node(2, 9)}};
  const Solid solid(box(b.vlo(), b.vhi()));
  const FillResult r = fill(solid, Lattice{Vec3(o[0], o[1], o[2]) * q, D * q}, nullptr, 0);
  EXPECT_EQ(static_cast<std::int64_t>(r.positions.size()), strict_count(o, b));
  EXPECT_EQ(strict_count(o, b), 9 * 9 * 7);
  EXPECT_GT(r.fallback_columns, 0u);
  EXPECT_GT(r.exact_node_tests, 0u);
}

TEST(Fill, ExcludedSolidAndFillLevel) {
  const std::array<std::int64_t, 3> o{5, 9, -3};
  const IBox outer{{0, 0, 0}, {3001, 2003, 2507}}, inner{{1000, 700, 400}, {1801, 1300, 1100}};
  const Solid fluid(box(outer.vlo(), outer.vhi())), obstacle(box(inner.vlo(), inner.vhi()));
  FillRequest rq;
  rq.lattice = Lattice{Vec3(o[0], o[1], o[2]) * q, D * q};
  rq.fluid_volumes = {&fluid};
  rq.excluded_solids = {&obstacle};
  rq.box_min = fluid.bbox_min();
  rq.box_max = fluid.bbox_max();
  FillResult r = fill_lattice(rq);
  EXPECT_EQ(static_cast<std::int64_t>(r.removed_by_solids), strict_count(o, inner));
  EXPECT_EQ(static_cast<std::int64_t>(r.positions.size()), strict_count(o, outer) - strict_count(o, inner));
  // Fill level exactly at a node height: that node row is not kept (z < level).
  const std::int64_t level = o[2] + D * 9 + D / 2;
  rq.excluded_solids.clear();
  rq.fill_level = level * q;
  r = fill_lattice(rq);
  const IBox below{outer.lo, {outer.hi[0], outer.hi[1], level}};
  EXPECT_EQ(static_cast<std::int64_t>(r.positions.size()), strict_count(o, below));
  for (const Vec3& p : r.positions) ASSERT_LT(p.z(), level * q);
}

// --- SPHERIC test 2 (design §6): 67 x 54 x 30 = 108,540 particles --------------------------
TEST(Fill, SphericWaterColumn) {
  const double dr = 0.55 / 30;
  const Solid water(box(Vec3(1.992, 0, 0), Vec3(3.22, 1, 0.55)));
  const SurfaceDistance tank(box(Vec3(0, 0, 0), Vec3(3.22, 1, 1), /*open_top=*/true));
  EXPECT_EQ(tank.num_triangles(), 10u);
  FillRequest rq;
  rq.lattice = Lattice{Vec3(3.22, 0, 0), dr};
  rq.fluid_volumes = {&water};
  rq.clearance_surfaces = &tank;
  rq.clearance = 0.25 * dr;
  rq.box_min = water.bbox_min();
  rq.box_max = water.bbox_max();
  const FillResult r = fill_lattice(rq);
  EXPECT_EQ(r.positions.size(), 108540u);
  std::set<double> xs, ys, zs;
  for (const Vec3& p : r.positions) {
    xs.insert(p.x());
    ys.insert(p.y());
    zs.insert(p.z());
  }
  EXPECT_EQ(xs.size(), 67u);
  EXPECT_EQ(ys.size(), 54u);
  EXPECT_EQ(zs.size(), 30u);
  EXPECT_EQ(r.removed_by_clearance, 67u * 30u);  // the row at y = 54.5 dr, 0.045 dr from the wall
  EXPECT_NEAR(*xs.rbegin(), 3.22 - 0.5 * dr, 1e-12);
}

TEST(Fill, RejectsBadRequests) {
  FillRequest rq;
  rq.lattice.dr = 0.1;
  EXPECT_THROW(fill_lattice(rq), Error);  // no fluid volume
  const Solid s(box(Vec3(0, 0, 0), Vec3(1, 1, 1)));
  rq.fluid_volumes = {&s};
  rq.lattice.dr = 0;
  EXPECT_THROW(fill_lattice(rq), Error);
}

}  // namespace
}  // namespace sphworks::geometry
