// The wall-crossing check on the SPHERIC test 2 geometry built here: the box (closed obstacle)
// and the tank open at +z (container, normals into the water), and a DEM-like terrain.
#include "sphworks/geometry/primitives.hpp"
#include "sphworks/post/wall_crossing.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <new>
#include <random>

using namespace sphworks;
using post::FeatureKind;

// Every allocation of this test program starts dirty (bytes 0xc1: doubles of about -2.3e6), so
// that a value read before it is written shows (the edge pseudo-normals of the terrain test).
// GCC's -Wmismatched-new-delete cannot see that this operator new is malloc-based.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t n) {
  void* p = std::malloc(n ? n : 1);
  if (!p) throw std::bad_alloc();
  std::memset(p, 0xc1, n);
  return p;
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#pragma GCC diagnostic pop

namespace {

const Vec3 kBoxLo(0.6635, 0.295, 0.0), kBoxHi(0.8245, 0.698, 0.161);

io::SurfaceSet spheric_surfaces() {
  io::SurfaceSet s;
  io::SurfaceBody tank;
  tank.name = "tank";
  tank.fluid_side = io::FluidSide::Inside;
  tank.closed = false;
  tank.open_faces = {"+z"};
  tank.mesh = geometry::box_mesh(Vec3(0, 0, 0), Vec3(3.22, 1, 1), {"+z"});
  geometry::flip_winding(tank.mesh);  // normals into the water
  io::SurfaceBody box;
  box.name = "box";
  box.fluid_side = io::FluidSide::Outside;
  box.closed = true;
  box.mesh = geometry::box_mesh(kBoxLo, kBoxHi);  // outward = into the fluid
  s.bodies = {tank, box};
  return s;
}

/// A lattice of spacing dr inside the tank (half a spacing clear of its walls) less the nodes
/// within dr/2 of the box: clean by construction.
ParticleSet clean_fluid(double dr) {
  ParticleSet p;
  std::uint64_t id = 0;
  for (double x = dr / 2; x < 3.22; x += dr)
    for (double y = dr / 2; y < 1; y += dr)
      for (double z = dr / 2; z < 0.6; z += dr) {
        const Vec3 r(x, y, z);
        if ((r.array() > kBoxLo.array() - dr / 2).all() && (r.array() < kBoxHi.array() + dr / 2).all())
          continue;
        p.resize(p.size() + 1);
        p.id.back() = id++;
        p.position.back() = r;
      }
  return p;
}

std::uint64_t add(ParticleSet& p, const Vec3& x, std::uint64_t id) {
  p.resize(p.size() + 1);
  p.id.back() = id;
  p.position.back() = x;
  return id;
}

const post::Crossing* find(const post::CrossingReport& r, std::uint64_t id) {
  for (const auto& c : r.crossings)
    if (c.id == id) return &c;
  return nullptr;
}

void expect_near(const Vec3& a, const Vec3& b, double tol) {
  EXPECT_LE((a - b).norm(), tol) << a.transpose() << " vs " << b.transpose();
}

/// A DEM-like terrain z = h(x, y) on an n x n grid of spacing s, triangles wound with normals up.
template <class H>
io::SurfaceSet heightfield(int n, double s, H h) {
  io::SurfaceBody terrain;
  terrain.name = "terrain";
  terrain.fluid_side = io::FluidSide::Up;
  terrain.closed = false;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) terrain.mesh.vertices.emplace_back(i * s, j * s, h(i * s, j * s));
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const auto v = static_cast<std::uint32_t>(j * (n + 1) + i), w = v + n + 1;
      terrain.mesh.triangles.push_back({v, v + 1, w + 1});
      terrain.mesh.triangles.push_back({v, w + 1, w});
    }
  io::SurfaceSet set;
  set.bodies = {terrain};
  return set;
}

}  // namespace

TEST(WallCrossing, CleanLatticePasses) {
  const auto fluid = clean_fluid(0.04);
  ASSERT_GT(fluid.size(), 10000u);
  const auto r = post::check_wall_crossings(spheric_surfaces(), fluid);
  EXPECT_EQ(r.checked, fluid.size());
  EXPECT_TRUE(r.clean()) << post::crossing_line(r.crossings.front(), 0);
}

TEST(WallCrossing, BoxFaceEdgeCornerCaught) {
  auto fluid = clean_fluid(0.04);
  const double d = 0.01;
  // Through the +x face (centre), through the edge x = hi, y = lo (on its bisector, mid-height),
  // through the top corner (lo, lo, hi) along its diagonal.
  const Vec3 face_pt(kBoxHi.x(), 0.5 * (kBoxLo.y() + kBoxHi.y()), 0.08);
  const Vec3 edge_pt(kBoxHi.x(), kBoxLo.y(), 0.08);
  const Vec3 corner_pt(kBoxLo.x(), kBoxLo.y(), kBoxHi.z());
  const auto f = add(fluid, face_pt + Vec3(-d, 0, 0), 900001);
  const auto e = add(fluid, edge_pt + d * Vec3(-1, 1, 0).normalized(), 900002);
  const auto c = add(fluid, corner_pt + d * Vec3(1, 1, -1).normalized(), 900003);
  const auto r = post::check_wall_crossings(spheric_surfaces(), fluid);
  ASSERT_EQ(r.crossings.size(), 3u);
  struct Want { std::uint64_t id; FeatureKind kind; Vec3 at; double depth; };
  for (const Want& w : {Want{f, FeatureKind::Face, face_pt, d},
                        Want{e, FeatureKind::Edge, edge_pt, d / std::sqrt(2.0)},
                        Want{c, FeatureKind::Corner, corner_pt, d / std::sqrt(3.0)}}) {
    const auto* x = find(r, w.id);
    ASSERT_NE(x, nullptr) << w.id;
    EXPECT_EQ(x->body_name, "box");
    EXPECT_EQ(x->body, 1u);
    EXPECT_EQ(x->feature, w.kind) << w.id << " " << post::feature_name(x->feature);
    expect_near(x->feature_point, w.at, 1e-9);
    EXPECT_NEAR(x->depth, w.depth, 1e-12);  // distance to the nearest face inside the box
  }
  const auto line = post::crossing_line(*find(r, e), 0.25);
  EXPECT_NE(line.find("id=900002 t=0.25 s body=box"), std::string::npos) << line;
  EXPECT_NE(line.find("nearest edge at (0.8245, 0.295, 0.08) m"), std::string::npos) << line;
  // A tolerance above the depths hides them all.
  post::CrossingOptions lax;
  lax.tolerance = 0.011;
  EXPECT_TRUE(post::check_wall_crossings(spheric_surfaces(), fluid, lax).clean());
}

TEST(WallCrossing, OpenTankFloorAndWallButNotOverTheRim) {
  ParticleSet fluid;
  const auto below = add(fluid, Vec3(1.0, 0.5, -0.05), 1);
  const auto beside = add(fluid, Vec3(1.0, -0.03, 0.5), 2);
  add(fluid, Vec3(1.6, 0.5, 1.2), 3);      // above the open top, inside the footprint
  add(fluid, Vec3(1.6, 0.02, 1.05), 4);    // just above the rim
  add(fluid, Vec3(1.6, 0.5, 0.98), 5);     // in the tank near the top
  // Outside the wall but above the rim: its nearest point is on the open border (splashed
  // over, not through): the pseudo-normal of that one-sided edge would wrongly say "crossed".
  add(fluid, Vec3(1.6, -0.03, 1.05), 7);
  const auto corner = add(fluid, Vec3(-0.02, -0.02, -0.02), 6);  // outside the bottom corner
  const auto r = post::check_wall_crossings(spheric_surfaces(), fluid);
  ASSERT_EQ(r.crossings.size(), 3u) << post::crossing_line(r.crossings.back(), 0);
  const auto* a = find(r, below);
  ASSERT_NE(a, nullptr);
  EXPECT_EQ(a->body_name, "tank");
  EXPECT_EQ(a->feature, FeatureKind::Face);
  expect_near(a->feature_point, Vec3(1.0, 0.5, 0.0), 1e-9);
  EXPECT_NEAR(a->depth, 0.05, 1e-12);
  const auto* b = find(r, beside);
  ASSERT_NE(b, nullptr);
  expect_near(b->feature_point, Vec3(1.0, 0.0, 0.5), 1e-9);
  EXPECT_NEAR(b->depth, 0.03, 1e-12);
  const auto* k = find(r, corner);
  ASSERT_NE(k, nullptr);  // nearest point a vertex: the angle-weighted pseudo-normal decides
  EXPECT_EQ(k->feature, FeatureKind::Corner);
  expect_near(k->feature_point, Vec3(0, 0, 0), 1e-9);
  EXPECT_NEAR(k->depth, 0.02 * std::sqrt(3.0), 1e-12);
}

TEST(WallCrossing, ClosedContainerUsesTheInvertedInsideTest) {
  io::SurfaceSet s;
  io::SurfaceBody tank;
  tank.name = "closed-tank";
  tank.fluid_side = io::FluidSide::Inside;
  tank.mesh = geometry::box_mesh(Vec3(0, 0, 0), Vec3(1, 1, 1));
  geometry::flip_winding(tank.mesh);
  s.bodies = {tank};
  ParticleSet fluid;
  add(fluid, Vec3(0.5, 0.5, 0.5), 1);
  add(fluid, Vec3(0.5, 0.5, 1.1), 2);  // above a closed lid: crossed
  const auto r = post::check_wall_crossings(s, fluid);
  ASSERT_EQ(r.crossings.size(), 1u);
  EXPECT_EQ(r.crossings[0].id, 2u);
  EXPECT_NEAR(r.crossings[0].depth, 0.1, 1e-12);
  expect_near(r.crossings[0].feature_point, Vec3(0.5, 0.5, 1.0), 1e-9);
}

TEST(WallCrossing, TerrainCatchesAParticleBelowIt) {
  // A DEM-like heightfield z = h(x, y) on [0, 2]^2.
  const auto h = [](double x, double y) { return 0.2 * std::sin(2 * x) + 0.1 * std::cos(3 * y); };
  const io::SurfaceSet set = heightfield(40, 2.0 / 40, h);
  ParticleSet fluid;
  std::uint64_t id = 0;
  for (double x = 0.05; x < 2; x += 0.1)
    for (double y = 0.05; y < 2; y += 0.1) add(fluid, Vec3(x, y, h(x, y) + 0.03), id++);
  add(fluid, Vec3(3.0, 1.0, -1.0), id++);  // beyond the DEM's extent: not a crossing
  EXPECT_TRUE(post::check_wall_crossings(set, fluid).clean());
  const auto below = add(fluid, Vec3(1.03, 0.77, h(1.03, 0.77) - 0.02), 777);
  const auto r = post::check_wall_crossings(set, fluid);
  ASSERT_EQ(r.crossings.size(), 1u);
  EXPECT_EQ(r.crossings[0].id, below);
  EXPECT_EQ(r.crossings[0].body_name, "terrain");
  EXPECT_GT(r.crossings[0].depth, 0.01);  // the slope shortens the 0.02 m vertical offset
  EXPECT_LE(r.crossings[0].depth, 0.02);
}

// Points above a ridge: their nearest point lies on an edge, whose pseudo-normal is
// the sum of its two triangles' normals. With the operator new of this
// file (fresh memory filled with -2.3e6 doubles), a sum that started from an uninitialised
// vector (an Eigen vector's default constructor leaves it so) flagged such points as crossed.
TEST(WallCrossing, TerrainEdgesOnADirtyHeap) {
  // A ridge z = -0.3 |x - 7.5| whose crest x = 7.5 is a line of mesh edges, and points above
  // it: their nearest points lie on those edges (a convex crease, as the noise of a DEM makes).
  const int n = 30;
  const double s = 0.5;
  const io::SurfaceSet set =
      heightfield(n, s, [](double x, double) { return -0.3 * std::abs(x - 7.5); });
  ParticleSet fluid;
  std::uint64_t id = 0;
  for (int j = 1; j + 1 < n; ++j) add(fluid, Vec3(7.5, (j + 0.5) * s, 0.4), id++);
  const auto r = post::check_wall_crossings(set, fluid);
  EXPECT_TRUE(r.clean()) << r.crossings.size() << " points above the terrain flagged";
}

TEST(WallCrossing, FluidCount) {
  const auto ok = post::check_fluid_count(1000, 1030, 50, 20);
  EXPECT_TRUE(ok.ok());
  EXPECT_EQ(ok.expected, 1030);
  const auto lost = post::check_fluid_count(1000, 1029, 50, 20);
  EXPECT_FALSE(lost.ok());
  EXPECT_NE(lost.summary().find("1029 != 1000 + inflow 50 - outflow 20"), std::string::npos)
      << lost.summary();
  ParticleSet p;
  add(p, Vec3::Zero(), 1);
  add(p, Vec3::Zero(), 2);
  p.kind.back() = Kind::Wall;  // walls do not count
  EXPECT_EQ(post::fluid_count(p), 1u);
}

// Points inside the tank exactly equidistant from the three faces of a floor corner (where the
// solver's wall constraint puts particles, 0.1 dr in front of each face), and from the two
// faces of an edge: the nearest point is a tie between faces, and each candidate must give the
// fluid side (docs/post.md, once a known issue).
TEST(WallCrossing, TiesAtConcaveCornersAndEdgesAreInside) {
  ParticleSet fluid;
  std::uint64_t id = 0;
  for (const double e : {0.1 * 0.55 / 12, 0.001, 1e-6, 0.3})
    for (const double x : {e, 3.22 - e})
      for (const double y : {e, 1 - e}) {
        add(fluid, Vec3(x, y, e), id++);              // the floor corners
        add(fluid, Vec3(x, y, 0.5), id++);            // the vertical edges
        add(fluid, Vec3(1.61, y, e), id++);           // the floor's long edges
        add(fluid, Vec3(x, 0.5, e), id++);            // the floor's short edges
      }
  // And scattered about the corner ties, from 1e-3 to 1e-15 of the distance off them.
  std::mt19937_64 gen(3);
  std::uniform_real_distribution<double> unit(-0.5, 0.5), decade(3, 15);
  const double e = 0.1 * 0.55 / 12;
  for (int k = 0; k < 50000; ++k) {
    const double f = std::pow(10.0, -decade(gen));
    for (const double x : {e * (1 + f * unit(gen)), 3.22 - e * (1 + f * unit(gen))})
      for (const double y : {e * (1 + f * unit(gen)), 1 - e * (1 + f * unit(gen))})
        add(fluid, Vec3(x, y, e * (1 + f * unit(gen))), id++);
  }
  const auto r = post::check_wall_crossings(spheric_surfaces(), fluid);
  EXPECT_EQ(r.checked, fluid.size());
  for (const auto& c : r.crossings) ADD_FAILURE() << post::crossing_line(c, 0);
}
