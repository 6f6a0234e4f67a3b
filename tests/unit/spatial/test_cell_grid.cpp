// CellGrid: geometry (cell counts, axis order, slabs), the canonical (cell, id) sort, outside
// reporting, periodic wrapping, sort_particles on a ParticleSet.
#include "sphworks/core/error.hpp"
#include "sphworks/spatial/cell_grid.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>

namespace {

using sphworks::Vec3;
using sphworks::spatial::Box;
using sphworks::spatial::CellGrid;

Box make_box(Vec3 lo, Vec3 hi, bool px, bool py, bool pz) {
  Box b;
  b.lo = lo;
  b.hi = hi;
  b.periodic = {px, py, pz};
  return b;
}

TEST(CellGrid, CellCountsEdgesAndAxisOrder) {
  // Lengths 10, 4, 30.5 at min edge 3: 3, 1, 10 cells (edge >= 3 on every axis).
  const CellGrid g(make_box(Vec3(-1, 0, 2), Vec3(9, 4, 32.5), false, false, false), 3.0);
  EXPECT_EQ(g.cells(0), 3);
  EXPECT_EQ(g.cells(1), 1);
  EXPECT_EQ(g.cells(2), 10);
  for (int k = 0; k < 3; ++k) EXPECT_GE(g.edge(k), 3.0);
  EXPECT_DOUBLE_EQ(g.edge(0), 10.0 / 3);
  EXPECT_EQ(g.num_cells(), 30u);
  EXPECT_DOUBLE_EQ(g.min_edge(), 30.5 / 10);
  // The axis with most cells (z) is slowest; x then y.
  EXPECT_EQ(g.axis(2), 2);
  EXPECT_EQ(g.axis(0), 0);
  EXPECT_EQ(g.axis(1), 1);
  // x has most cells: x slowest, then y fastest, z middle.
  const CellGrid gx(make_box(Vec3(0, 0, 0), Vec3(20, 4, 7), false, false, false), 1.0);
  EXPECT_EQ(gx.axis(2), 0);
  EXPECT_EQ(gx.axis(0), 1);
  EXPECT_EQ(gx.axis(1), 2);
  // Ties: the later axis is slowest.
  const CellGrid gt(make_box(Vec3(0, 0, 0), Vec3(5, 5, 2), false, false, false), 1.0);
  EXPECT_EQ(gt.axis(2), 1);
  // A length that is an exact multiple of the edge keeps its count (no floor() rounding loss).
  const CellGrid ge(make_box(Vec3(0, 0, 0), Vec3(0.3, 0.3, 0.3), true, true, true), 0.1);
  EXPECT_EQ(ge.cells(0), 3);
  EXPECT_GE(ge.edge(0), 0.1 * (1 - CellGrid::kEdgeTolerance));
  EXPECT_EQ(ge.max_radius(), 0.1);
}

TEST(CellGrid, RefusesBadGeometry) {
  EXPECT_THROW(CellGrid(make_box(Vec3(0, 0, 0), Vec3(2.9, 10, 10), true, false, false), 1.0),
               sphworks::Error);  // periodic axis with 2 cells
  EXPECT_NO_THROW(CellGrid(make_box(Vec3(0, 0, 0), Vec3(2.9, 10, 10), false, false, false), 1.0));
  EXPECT_THROW(CellGrid(make_box(Vec3(0, 0, 0), Vec3(0, 1, 1), false, false, false), 0.1),
               sphworks::Error);
  EXPECT_THROW(CellGrid(make_box(Vec3(0, 0, 0), Vec3(1, 1, 1), false, false, false), 0.0),
               sphworks::Error);
  EXPECT_THROW(CellGrid(make_box(Vec3(0, 0, 0), Vec3(1e6, 1e6, 1e6), false, false, false), 1.0),
               sphworks::Error);  // 1e18 cells
  // Reach 2: cells of half the radius; a periodic axis needs 5 of them.
  EXPECT_THROW(CellGrid(make_box(Vec3(0, 0, 0), Vec3(2.4, 10, 10), true, false, false), 1.0, 2),
               sphworks::Error);  // 4 cells of 0.6
  const CellGrid g2(make_box(Vec3(0, 0, 0), Vec3(2.5, 10, 10), true, false, false), 1.0, 2);
  EXPECT_EQ(g2.cells(0), 5);
  EXPECT_DOUBLE_EQ(g2.edge(0), 0.5);
  EXPECT_DOUBLE_EQ(g2.max_radius(), 1.0);
  EXPECT_THROW(CellGrid(make_box(Vec3(0, 0, 0), Vec3(1, 1, 1), false, false, false), 1.0, 3),
               sphworks::Error);
}

TEST(CellGrid, SlabsEvenOnPeriodicSlowAxis) {
  for (int n = 3; n <= 8; ++n) {
    const CellGrid gp(make_box(Vec3(0, 0, 0), Vec3(3, 3, n), false, false, true), 1.0);
    ASSERT_EQ(gp.axis(2), 2);
    const auto s = gp.slab_layers();
    EXPECT_EQ(s.front(), 0);
    EXPECT_EQ(s.back(), n);
    EXPECT_EQ((s.size() - 1) % 2, 0u) << n;
    for (std::size_t k = 0; k + 1 < s.size(); ++k) EXPECT_GE(s[k + 1] - s[k], 1);
    const CellGrid gn(make_box(Vec3(0, 0, 0), Vec3(3, 3, n), true, true, false), 1.0);
    EXPECT_EQ(gn.slab_layers().size(), static_cast<std::size_t>(n + 1));
  }
  // Reach 2: every slab at least two layers thick (a slab's half stencil must not jump over
  // the next one), an even count on a periodic slow axis.
  for (int n = 5; n <= 12; ++n)
    for (bool periodic : {false, true}) {
      const CellGrid g(make_box(Vec3(0, 0, 0), Vec3(2, 2, 0.5 * n), false, false, periodic), 1.0,
                       2);
      ASSERT_EQ(g.n(2), n);
      const auto s = g.slab_layers();
      EXPECT_EQ(s.front(), 0);
      EXPECT_EQ(s.back(), n);
      if (periodic) {
        EXPECT_EQ((s.size() - 1) % 2, 0u) << n;
      }
      for (std::size_t k = 0; k + 1 < s.size(); ++k) EXPECT_GE(s[k + 1] - s[k], 2) << n;
    }
}

// Shuffled ids and positions: the sorted storage is in (cell, id) order, cell_start is the CSR
// of it, and the order does not depend on the input order.
TEST(CellGrid, BuildGivesCanonicalOrder) {
  const CellGrid::Index none = CellGrid::kOutside;
  CellGrid g(make_box(Vec3(0, 0, 0), Vec3(4, 5, 6), true, false, false), 1.0);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> ux(0, 4), uy(0, 5), uz(0, 6);
  const std::size_t N = 3000;
  std::vector<Vec3> pos(N);
  std::vector<std::uint64_t> id(N);
  for (std::size_t i = 0; i < N; ++i) {
    pos[i] = Vec3(ux(rng), uy(rng), uz(rng));
    id[i] = 1000 + 3 * i;
  }
  std::shuffle(id.begin(), id.end(), rng);
  g.build(pos, id);
  ASSERT_TRUE(g.outside().empty());
  ASSERT_EQ(g.order().size(), N);
  std::vector<Vec3> sp(N);
  std::vector<std::uint64_t> sid(N);
  for (std::size_t i = 0; i < N; ++i) {
    sp[i] = pos[g.order()[i]];
    sid[i] = id[g.order()[i]];
  }
  const auto cs = g.cell_start();
  ASSERT_EQ(cs.size(), g.num_cells() + 1);
  EXPECT_EQ(cs.back(), N);
  for (std::size_t c = 0; c < g.num_cells(); ++c)
    for (std::size_t i = cs[c]; i < cs[c + 1]; ++i) {
      ASSERT_EQ(g.cell_of(sp[i]), c);
      ASSERT_NE(g.cell_of(sp[i]), none);
      if (i > cs[c]) {
        ASSERT_LT(sid[i - 1], sid[i]);
      }
    }
  // Rebuilding from the sorted storage, or from a reversed one, gives the same order.
  std::vector<Vec3> rp(sp.rbegin(), sp.rend());
  std::vector<std::uint64_t> rid(sid.rbegin(), sid.rend());
  g.build(rp, rid);
  for (std::size_t i = 0; i < N; ++i) ASSERT_EQ(rid[g.order()[i]], sid[i]);
  g.build(sp, sid);
  for (std::size_t i = 0; i < N; ++i) ASSERT_EQ(g.order()[i], i);
}

TEST(CellGrid, OutsideIsReportedAndLeftOut) {
  CellGrid g(make_box(Vec3(0, 0, 0), Vec3(3, 3, 3), false, false, true), 1.0);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<Vec3> pos = {Vec3(0.5, 0.5, 0.5), Vec3(-0.1, 1, 1), Vec3(3, 3, 0),
                           Vec3(1, 3.0001, 1), Vec3(nan, 1, 1), Vec3(2.9, 2.9, 2.9)};
  std::vector<std::uint64_t> id = {10, 11, 12, 13, 14, 15};
  g.build(pos, id);
  ASSERT_EQ(g.outside().size(), 3u);
  EXPECT_EQ(g.outside()[0], 1u);
  EXPECT_EQ(g.outside()[1], 3u);
  EXPECT_EQ(g.outside()[2], 4u);
  EXPECT_EQ(g.order().size(), 3u);  // x == hi on a non-periodic axis is inside (last cell)
  EXPECT_EQ(g.num_sorted(), 3u);
  // A finite position outside the periodic axis: wrap_periodic was forgotten.
  pos.push_back(Vec3(1, 1, 3.0));
  id.push_back(16);
  EXPECT_THROW(g.build(pos, id), sphworks::Error);
  id.pop_back();
  EXPECT_THROW(g.build(pos, id), sphworks::Error);  // length mismatch
}

TEST(CellGrid, WrapPeriodic) {
  const CellGrid g(make_box(Vec3(-1, 0, 0), Vec3(2, 3, 3), true, false, true), 1.0);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<Vec3> pos = {Vec3(0.25, 5, 1), Vec3(2.0, 1, -0.5), Vec3(-1.5, 1, 7.25),
                           Vec3(-1 - 1e-17, 1, 1), Vec3(nan, 1, 1), Vec3(1.9999999999999998, 1, 1)};
  const auto before = pos;
  const std::size_t n = sphworks::spatial::wrap_periodic(g, pos);
  EXPECT_EQ(n, 4u);  // x and z of particles 1 and 2
  EXPECT_EQ(pos[0], before[0]);                     // inside: untouched, bit for bit
  EXPECT_EQ(pos[0].y(), 5.0);                       // y is not periodic: never wrapped
  EXPECT_DOUBLE_EQ(pos[1].x(), -1.0);
  EXPECT_DOUBLE_EQ(pos[1].z(), 2.5);
  EXPECT_DOUBLE_EQ(pos[2].x(), 1.5);
  EXPECT_DOUBLE_EQ(pos[2].z(), 1.25);
  EXPECT_EQ(pos[3].x(), -1.0);                      // -1 - 1e-17 == -1 in double: inside
  EXPECT_TRUE(std::isnan(pos[4].x()));
  EXPECT_EQ(pos[5], before[5]);
  for (const Vec3& x : pos)
    if (std::isfinite(x.x())) {
      EXPECT_GE(x.x(), -1.0);
      EXPECT_LT(x.x(), 2.0);
    }
}

TEST(CellGrid, SortParticlesPermutesTheSet) {
  CellGrid g(make_box(Vec3(0, 0, 0), Vec3(4, 4, 4), true, true, false), 1.0);
  sphworks::ParticleSet ps;
  ps.resize(5);
  const Vec3 p[5] = {Vec3(3.5, 3.5, 3.5), Vec3(0.5, 0.5, 0.5), Vec3(4.5, 0.5, 0.5),
                     Vec3(1, 1, 4.5), Vec3(0.6, 0.5, 0.5)};
  const std::uint64_t ids[5] = {50, 40, 30, 20, 10};
  for (int i = 0; i < 5; ++i) {
    ps.position[i] = p[i];
    ps.id[i] = ids[i];
    ps.density[i] = 1000 + i;
  }
  // Particle id 20 is above the non-periodic top: a `stop` policy leaves the set unpermuted.
  auto r = sphworks::spatial::sort_particles(g, ps, false);
  EXPECT_FALSE(r.permuted);
  ASSERT_EQ(r.outside_ids, std::vector<std::uint64_t>{20});
  EXPECT_EQ(r.wrapped, 1u);
  EXPECT_EQ(ps.size(), 5u);
  EXPECT_EQ(ps.id[0], 50u);
  // `open`: deleted. Ids 30 (wrapped to x = 0.5), 40 and 10 share cell 0: by id.
  r = sphworks::spatial::sort_particles(g, ps, true);
  EXPECT_TRUE(r.permuted);
  ASSERT_EQ(ps.size(), 4u);
  EXPECT_EQ(ps.id[0], 10u);
  EXPECT_EQ(ps.id[1], 30u);
  EXPECT_EQ(ps.id[2], 40u);
  EXPECT_EQ(ps.id[3], 50u);
  EXPECT_EQ(ps.density[0], 1004);
  EXPECT_EQ(ps.density[1], 1002);
  EXPECT_DOUBLE_EQ(ps.position[1].x(), 0.5);
  ps.check_consistent();
}

}  // namespace
