// The lattice wall layout (WallLayout::Lattice): the fluid lattice continued behind the
// surface, for the Adami boundary. Checked against a brute-force definition of the node set
// on the hydrostatic tank (an open-top box), parents and fill, the kernel-gradient sums that
// make a hydrostatic field an equilibrium, and a box standing on a floor (faces in contact).
#include "sphworks/core/error.hpp"
#include "sphworks/geometry/fill.hpp"
#include "sphworks/geometry/primitives.hpp"
#include "sphworks/geometry/solid.hpp"
#include "sphworks/geometry/wall_sampling.hpp"
#include "sphworks/sph/kernels.hpp"
#include "surface_bodies.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

using namespace sphworks;
namespace g = sphworks::geometry;

namespace {

const double kDr = 0.025;
const Vec3 kTankHi(0.3, 0.3, 0.55);
const int kLayers = 3;

using Index = std::array<long, 3>;
Index index_of(const Vec3& x, double dr) {
  return {std::lround(x.x() / dr - 0.5), std::lround(x.y() / dr - 0.5), std::lround(x.z() / dr - 0.5)};
}

io::SurfaceSet tank_surfaces() {
  io::SurfaceSet s;
  s.bodies = {test::open_top_tank("tank", Vec3::Zero(), kTankHi)};
  s.dr = kDr;
  return s;
}

g::WallBodySpec lattice_spec(const std::string& name, int body, io::FluidSide side) {
  g::WallBodySpec s{name, body, side, kLayers, 0.0};
  s.layout = g::WallLayout::Lattice;
  return s;
}

g::WallOptions options() {
  g::WallOptions o;
  o.dr = kDr;
  return o;
}

// The nearest point of the tank's five faces to x below the rim (the box clamp), and whether x
// is behind them (outside the box's interior or under its floor).
Vec3 nearest_on_tank(const Vec3& x) {
  const bool inside = x.x() > 0 && x.x() < kTankHi.x() && x.y() > 0 && x.y() < kTankHi.y() && x.z() > 0;
  if (!inside) return x.cwiseMax(Vec3::Zero()).cwiseMin(kTankHi);
  return x;  // unused for nodes in front
}

}  // namespace

// Every node origin + (i + 1/2) dr outside the tank's interior, below its rim and less than
// (N + 1) dr from the tank, and nothing else; wall particles less than dr deep, unit volumes.
TEST(WallLattice, TankIsTheFluidLatticeContinued) {
  g::WallReport rep;
  const ParticleSet ps = g::generate_walls(tank_surfaces(), {lattice_spec("tank", 0, io::FluidSide::Inside)},
                                           options(), rep);
  std::set<Index> expected;
  for (long i = -6; i < 18; ++i)
    for (long j = -6; j < 18; ++j)
      for (long k = -6; k < 22; ++k) {  // k = 22 is the first node above the rim at 0.55
        const Vec3 x = kDr * Vec3(i + 0.5, j + 0.5, k + 0.5);
        const bool front = x.x() > 0 && x.x() < kTankHi.x() && x.y() > 0 && x.y() < kTankHi.y() && x.z() > 0;
        if (!front && (x - nearest_on_tank(x)).norm() < (kLayers + 1) * kDr) expected.insert({i, j, k});
      }
  std::map<Index, std::size_t> got;
  std::size_t walls = 0;
  for (std::size_t p = 0; p < ps.size(); ++p) {
    const Vec3& x = ps.position[p];
    const Index ix = index_of(x, kDr);
    ASSERT_LT((x - kDr * Vec3(ix[0] + 0.5, ix[1] + 0.5, ix[2] + 0.5)).norm(), 1e-12) << "off the lattice";
    EXPECT_TRUE(got.emplace(ix, p).second) << "node twice";
    EXPECT_DOUBLE_EQ(ps.volume[p], kDr * kDr * kDr);
    EXPECT_NEAR(ps.normal[p].norm(), 1.0, 1e-12);
    const Vec3 c = nearest_on_tank(x);
    const double depth = (c - x).norm();
    EXPECT_EQ(ps.kind[p], depth < kDr ? Kind::Wall : Kind::Fictitious) << "depth " << depth / kDr << " dr";
    if (ps.kind[p] == Kind::Wall) {
      ++walls;
      EXPECT_EQ(ps.flags[p], flag::kBehindSurface);
      EXPECT_EQ(ps.parent[p], -1);
      EXPECT_LT((ps.normal[p] - (c - x) / depth).norm(), 1e-9) << "normal towards the surface";
    }
  }
  EXPECT_EQ(got.size(), expected.size());
  for (const Index& ix : expected) EXPECT_TRUE(got.count(ix)) << ix[0] << " " << ix[1] << " " << ix[2];
  // Faces: 12 x 12 floor nodes, 4 x 12 x 22 side nodes, under and beside the fluid.
  EXPECT_EQ(rep.bodies.at(0).wall, walls);
  EXPECT_EQ(rep.bodies.at(0).wall + rep.bodies.at(0).fictitious, ps.size());
  std::printf("lattice layout, tank %g x %g x %g m at dr %g: %zu wall + %zu fictitious (%zu fill)\n",
              kTankHi.x(), kTankHi.y(), kTankHi.z(), kDr, rep.bodies[0].wall, rep.bodies[0].fictitious,
              rep.bodies[0].fill);
}

// Behind a face a fictitious node's parent is the wall node of its lattice column (k dr along
// the normal, not flagged); behind edges and corners it is a fill particle whose parent is
// the nearest wall particle.
TEST(WallLattice, ParentsAlongTheNormalAndFillBehindEdges) {
  g::WallReport rep;
  const ParticleSet ps = g::generate_walls(tank_surfaces(), {lattice_spec("tank", 0, io::FluidSide::Inside)},
                                           options(), rep);
  std::map<std::int64_t, std::size_t> by_id;
  for (std::size_t p = 0; p < ps.size(); ++p) by_id[static_cast<std::int64_t>(ps.id[p])] = p;
  std::size_t face = 0, fill = 0;
  for (std::size_t p = 0; p < ps.size(); ++p) {
    if (ps.kind[p] != Kind::Fictitious) continue;
    ASSERT_GE(ps.parent[p], 0);
    const std::size_t w = by_id.at(ps.parent[p]);
    ASSERT_EQ(ps.kind[w], Kind::Wall);
    const Vec3& x = ps.position[p];
    int outside = 0;
    for (int a = 0; a < 3; ++a) outside += x[a] < 0 || (a < 2 && x[a] > kTankHi[a]);
    if (outside == 1) {
      ++face;
      EXPECT_EQ(ps.flags[p] & flag::kFill, 0);
      const double along = (ps.position[w] - x).dot(ps.normal[w]);
      EXPECT_NEAR(((ps.position[w] - x) - along * ps.normal[w]).norm(), 0.0, 1e-12) << "parent in its column";
      EXPECT_NEAR(along / kDr, std::round(along / kDr), 1e-9);
    } else {
      ++fill;
      EXPECT_EQ(ps.flags[p] & flag::kFill, flag::kFill);
      double nearest = 1e300;
      for (std::size_t q = 0; q < ps.size(); ++q)
        if (ps.kind[q] == Kind::Wall) nearest = std::min(nearest, (ps.position[q] - x).norm());
      EXPECT_NEAR((ps.position[w] - x).norm(), nearest, 1e-12);
    }
  }
  EXPECT_GT(face, 0u);
  EXPECT_GT(fill, 0u);
  EXPECT_EQ(rep.bodies[0].fill, fill);
}

// What the layout is for: fluid lattice + walls complete each other, so Sum V_b grad W_ab
// vanishes for every fluid node with a full support (all but the top ones): a hydrostatic
// pressure field then balances gravity in the symmetric pressure term. Shown against the
// surface layout, where the first layer over the floor is off by 0.06 / dr (the 2.4 g pull of
// docs/validation.md "Why the start rings").
TEST(WallLattice, GradientSumsVanishNextToTheWalls) {
  const double h = 1.5 * kDr;
  const sph::WendlandKernel W(h);
  for (const auto layout : {g::WallLayout::Lattice, g::WallLayout::Surface}) {
    g::WallBodySpec spec = lattice_spec("tank", 0, io::FluidSide::Inside);
    spec.layout = layout;
    g::WallReport rep;
    const ParticleSet walls = g::generate_walls(tank_surfaces(), {spec}, options(), rep);
    std::vector<Vec3> pos(walls.position.begin(), walls.position.end());
    std::vector<double> vol(walls.volume.begin(), walls.volume.end());
    std::vector<Vec3> fluid;
    for (long i = 0; i < 12; ++i)
      for (long j = 0; j < 12; ++j)
        for (long k = 0; k < 20; ++k) fluid.push_back(kDr * Vec3(i + 0.5, j + 0.5, k + 0.5));
    for (const Vec3& f : fluid) pos.push_back(f), vol.push_back(kDr * kDr * kDr);
    double worst = 0, worst_floor = 0;
    for (const Vec3& a : fluid) {
      if (a.z() > 0.5 - W.support()) continue;  // the free surface's truncated supports
      Vec3 sum = Vec3::Zero();
      for (std::size_t b = 0; b < pos.size(); ++b) {
        const Vec3 r = a - pos[b];
        const double d = r.norm();
        if (d > 0 && d < W.support()) sum += vol[b] * W.dW(d) / d * r;
      }
      worst = std::max(worst, sum.norm() * kDr);
      if (a.z() < kDr && a.x() > 0.1 && a.x() < 0.2 && a.y() > 0.1 && a.y() < 0.2)
        worst_floor = std::max(worst_floor, std::abs(sum.z()) * kDr);
    }
    std::printf("%s layout: max |Sum V grad W| dr = %.3g over the fluid nodes with a full support "
                "(first layer over the middle of the floor: %.3g)\n",
                layout == g::WallLayout::Lattice ? "lattice" : "surface", worst, worst_floor);
    if (layout == g::WallLayout::Lattice) {
      EXPECT_LT(worst, 1e-12);
    } else {
      EXPECT_GT(worst_floor, 0.03);
    }
  }
}

// A box standing on the floor of a lattice tank, both lattice layout: the box's bottom face
// touches the floor, so it is left out of the box's query; no node inside the box takes its
// normal from it (none points down), and no node is given to both bodies.
TEST(WallLattice, BoxStandingOnTheFloor) {
  io::SurfaceSet s = tank_surfaces();
  s.bodies.push_back(test::solid_box("box", Vec3(0.1, 0.1, 0.0), Vec3(0.2, 0.2, 0.1)));
  g::WallReport rep;
  const ParticleSet ps = g::generate_walls(
      s, {lattice_spec("tank", 0, io::FluidSide::Inside), lattice_spec("box", 1, io::FluidSide::Outside)},
      options(), rep);
  std::set<Index> seen;
  std::size_t in_box = 0;
  for (std::size_t p = 0; p < ps.size(); ++p) {
    EXPECT_TRUE(seen.insert(index_of(ps.position[p], kDr)).second) << "node twice";
    if (ps.body[p] != 1) continue;
    ++in_box;
    const Vec3& x = ps.position[p];
    EXPECT_TRUE(x.x() > 0.1 && x.x() < 0.2 && x.y() > 0.1 && x.y() < 0.2 && x.z() > 0 && x.z() < 0.1);
    if (ps.kind[p] == Kind::Wall) {
      EXPECT_GT(ps.normal[p].z(), -0.5) << "normal from the contact face";
    }
  }
  EXPECT_EQ(in_box, 4u * 4u * 4u);  // the box's interior nodes: 4 x 4 x 4, all within 4 dr
}

// A box off the lattice on the floor of a lattice tank, the water filled by stage 1's own fill
// with its clearance: every lattice node of the tank below the water level is fluid or boundary,
// never both and never neither. Stage 1 leaves out the nodes within the clearance in front of
// the box's faces (0.15-0.45 dr off them here), so the boundary takes them; without them the
// kernel sum above such a face falls to 0.32 (cubic, alpha 1; docs/walls.md).
TEST(WallLattice, FluidAndBoundaryFillTheLatticeAroundAnOffLatticeBox) {
  const Vec3 lo(0.1037, 0.0912, 0.0), hi(0.2071, 0.2013, 0.1029);
  io::SurfaceSet s = tank_surfaces();
  s.bodies.push_back(test::solid_box("box", lo, hi));
  TriangleMesh surfaces = s.bodies[0].mesh;
  surfaces.append(s.bodies[1].mesh);
  const g::SurfaceDistance distance(surfaces);
  const g::Solid water(g::box_mesh(Vec3::Zero(), Vec3(0.3, 0.3, 0.3))), box(g::box_mesh(lo, hi));
  for (double clearance : {0.25, 0.4}) {
    g::WallOptions o = options();
    o.fluid_clearance_dr = clearance;
    g::WallReport rep;
    const ParticleSet ps = g::generate_walls(
        s, {lattice_spec("tank", 0, io::FluidSide::Inside), lattice_spec("box", 1, io::FluidSide::Outside)}, o,
        rep);
    g::FillRequest rq;
    rq.lattice = g::Lattice{Vec3::Zero(), kDr};
    rq.fluid_volumes = {&water};
    rq.excluded_solids = {&box};
    rq.clearance_surfaces = &distance;
    rq.clearance = clearance * kDr;
    rq.box_min = water.bbox_min();
    rq.box_max = water.bbox_max();
    const g::FillResult fluid = g::fill_lattice(rq);
    ASSERT_GT(fluid.removed_by_clearance, 0u);
    std::set<Index> in_fluid, in_boundary;
    for (const Vec3& x : fluid.positions) in_fluid.insert(index_of(x, kDr));
    std::size_t front = 0;
    for (std::size_t p = 0; p < ps.size(); ++p) {
      const Vec3& x = ps.position[p];
      EXPECT_TRUE(in_boundary.insert(index_of(x, kDr)).second) << "node twice";
      const bool in_the_box = (x - lo).minCoeff() > 0 && (hi - x).minCoeff() > 0;
      if (ps.body[p] == 1 && !in_the_box) {
        ++front;
        EXPECT_EQ(ps.kind[p], Kind::Wall);
        const Vec3 outward = x - x.cwiseMax(lo).cwiseMin(hi);  // from the box to the node
        EXPECT_GT(ps.normal[p].dot(outward), 0) << "normal towards the fluid";
        EXPECT_LE(outward.norm(), clearance * kDr);
      }
    }
    EXPECT_GT(front, 0u);
    std::size_t neither = 0, both = 0;
    for (long i = 0; i < 12; ++i)
      for (long j = 0; j < 12; ++j)
        for (long k = 0; k < 12; ++k) {
          const Index n{i, j, k};
          neither += !in_fluid.count(n) && !in_boundary.count(n);
          both += in_fluid.count(n) && in_boundary.count(n);
        }
    EXPECT_EQ(neither, 0u) << "clearance " << clearance << " dr";
    EXPECT_EQ(both, 0u) << "clearance " << clearance << " dr";
    std::printf("clearance %.2f dr: %zu fluid, %zu boundary particles, %zu of the box's in front of it\n",
                clearance, fluid.positions.size(), ps.size(), front);
  }
}

TEST(WallLattice, RefusesALayerSpacingOffTheLattice) {
  g::WallBodySpec spec = lattice_spec("tank", 0, io::FluidSide::Inside);
  spec.layer_spacing = 2 * kDr;
  g::WallReport rep;
  try {
    g::generate_walls(tank_surfaces(), {spec}, options(), rep);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("layer_spacing"), std::string::npos) << e.what();
  }
}

// A channel periodic along x (its x faces on the domain's faces): every node behind the four
// other faces within (N + 1) dr, once, and the gradient sums of the fluid lattice inside vanish
// across the seam too (minimum image).
TEST(WallLattice, PeriodicChannelAcrossTheSeam) {
  const double L = 12 * kDr, W = 8 * kDr, H = 6 * kDr;
  io::SurfaceSet s;
  io::SurfaceBody ch;
  ch.name = "channel";
  ch.fluid_side = io::FluidSide::Inside;
  ch.mesh = g::box_mesh(Vec3::Zero(), Vec3(L, W, H));
  g::flip_winding(ch.mesh);
  s.bodies = {ch};
  g::WallOptions o = options();
  o.periodic_axes = {0};
  o.domain_min = Vec3(0, -1, -1);
  o.domain_max = Vec3(L, 1, 1);
  g::WallReport rep;
  const ParticleSet ps = g::generate_walls(s, {lattice_spec("channel", 0, io::FluidSide::Inside)}, o, rep);
  std::set<Index> expected, got;
  for (long i = 0; i < 12; ++i)
    for (long j = -6; j < 14; ++j)
      for (long k = -6; k < 12; ++k) {
        const Vec3 x = kDr * Vec3(i + 0.5, j + 0.5, k + 0.5);
        const double dy = std::max({0.0, -x.y(), x.y() - W}), dz = std::max({0.0, -x.z(), x.z() - H});
        if ((dy > 0 || dz > 0) && std::hypot(dy, dz) < (kLayers + 1) * kDr) expected.insert({i, j, k});
      }
  for (std::size_t p = 0; p < ps.size(); ++p) {
    EXPECT_TRUE(got.insert(index_of(ps.position[p], kDr)).second) << "node twice";
    EXPECT_LT(std::abs(ps.normal[p].x()), 1e-12) << "a normal from a periodic face";
  }
  EXPECT_EQ(got, expected);
  const sph::WendlandKernel Wk(1.5 * kDr);
  double worst = 0;
  for (long i = 0; i < 12; ++i)
    for (long j = 0; j < 8; ++j)
      for (long k = 0; k < 6; ++k) {
        const Vec3 a = kDr * Vec3(i + 0.5, j + 0.5, k + 0.5);
        Vec3 sum = Vec3::Zero();
        auto add = [&](const Vec3& b, double v) {
          Vec3 r = a - b;
          r.x() -= L * std::round(r.x() / L);
          const double d = r.norm();
          if (d > 0 && d < Wk.support()) sum += v * Wk.dW(d) / d * r;
        };
        for (std::size_t p = 0; p < ps.size(); ++p) add(ps.position[p], ps.volume[p]);
        for (long i2 = 0; i2 < 12; ++i2)
          for (long j2 = 0; j2 < 8; ++j2)
            for (long k2 = 0; k2 < 6; ++k2) add(kDr * Vec3(i2 + 0.5, j2 + 0.5, k2 + 0.5), kDr * kDr * kDr);
        worst = std::max(worst, sum.norm() * kDr);
      }
  std::printf("periodic channel, lattice layout: %zu particles, max |Sum V grad W| dr = %.3g\n", ps.size(), worst);
  EXPECT_LT(worst, 1e-12);
}
