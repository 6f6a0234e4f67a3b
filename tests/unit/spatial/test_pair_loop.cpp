// Pair iteration against a brute-force O(N^2) oracle: the same unordered pairs with the same
// minimum-image r_ab and r^2 bit for bit, for 0-3 periodic axes, 3, 4, 5 and many cells per
// axis, radius equal to the cell edge and smaller, random points and lattices; symmetric
// accumulation equal to the oracle, bit-identical across thread counts, antisymmetric sums
// vanishing; the gather and point-query variants; the loops restricted to wet cells.
#include "sphworks/core/error.hpp"
#include "sphworks/spatial/pair_loop.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numeric>
#include <random>
#include <tuple>

namespace {

using sphworks::Vec3;
using sphworks::spatial::Box;
using sphworks::spatial::CellGrid;
using sphworks::spatial::norm2;

// The textbook minimum image, written independently of the loops' shifts.
Vec3 min_image(Vec3 d, const CellGrid& g) {
  for (int k = 0; k < 3; ++k) {
    if (!g.box().periodic[k]) continue;
    const double L = g.length(k);
    if (d[k] > 0.5 * L) d[k] -= L;
    else if (d[k] < -0.5 * L) d[k] += L;
  }
  return d;
}

struct Pair {
  std::size_t a, b;
  Vec3 d;
  double r2;
  bool operator<(const Pair& o) const { return std::tie(a, b) < std::tie(o.a, o.b); }
};

void expect_same(std::vector<Pair>& got, std::vector<Pair>& want, const std::string& what) {
  std::sort(got.begin(), got.end());
  std::sort(want.begin(), want.end());
  ASSERT_EQ(got.size(), want.size()) << what;
  for (std::size_t i = 0; i < got.size(); ++i) {
    ASSERT_EQ(got[i].a, want[i].a) << what;
    ASSERT_EQ(got[i].b, want[i].b) << what;
    ASSERT_EQ(got[i].d, want[i].d) << what << " pair " << got[i].a << "," << got[i].b;
    ASSERT_EQ(got[i].r2, want[i].r2) << what;
  }
}

// A grid of n[k] cells of edge `edge` per axis (box length n edge), and the cell-sorted positions.
struct Scene {
  CellGrid grid;
  std::vector<Vec3> pos;
};

Scene make(std::array<int, 3> n, std::array<bool, 3> periodic, double edge, bool lattice,
           std::size_t npts, unsigned seed, int reach = 1) {
  Box box;
  box.lo = Vec3(-0.7, 1.3, 0.2);
  for (int k = 0; k < 3; ++k) box.hi[k] = box.lo[k] + n[k] * edge;
  box.periodic = periodic;
  Scene s{CellGrid(box, reach * edge, reach), {}};
  for (int k = 0; k < 3; ++k) EXPECT_EQ(s.grid.cells(k), n[k]);
  std::vector<Vec3> p;
  std::mt19937_64 rng(seed);
  if (lattice) {
    // Spacing edge/2 (exactly periodic): many pairs at exactly the radius and at ties.
    for (int i = 0; i < 2 * n[0]; ++i)
      for (int j = 0; j < 2 * n[1]; ++j)
        for (int k = 0; k < 2 * n[2]; ++k)
          p.push_back(box.lo + Vec3(i + 0.5, j + 0.5, k + 0.5) * (0.5 * edge));
  } else {
    std::uniform_real_distribution<double> u(0, 1);
    for (std::size_t i = 0; i < npts; ++i)
      p.push_back(box.lo + Vec3(u(rng), u(rng), u(rng)).cwiseProduct(box.hi - box.lo));
    // Points on the faces: lo everywhere, hi on the non-periodic axes.
    p.push_back(box.lo);
    Vec3 top = box.hi;
    for (int k = 0; k < 3; ++k)
      if (periodic[k]) top[k] = box.lo[k] + 0.5 * edge;
    p.push_back(top);
  }
  std::vector<std::uint64_t> id(p.size());
  std::iota(id.begin(), id.end(), 5);
  std::shuffle(id.begin(), id.end(), rng);
  s.grid.build(p, id);
  EXPECT_TRUE(s.grid.outside().empty());
  for (std::size_t i : s.grid.order()) s.pos.push_back(p[i]);
  return s;
}

std::vector<Pair> brute_pairs(const Scene& s, double radius) {
  std::vector<Pair> out;
  const double R2 = radius * radius;
  for (std::size_t a = 0; a < s.pos.size(); ++a)
    for (std::size_t b = a + 1; b < s.pos.size(); ++b) {
      const Vec3 d = min_image(s.pos[a] - s.pos[b], s.grid);
      const double r2 = norm2(d);
      if (r2 < R2) out.push_back({a, b, d, r2});
    }
  return out;
}

// A functor that takes a particle's pairs in batches (detail::SymmetricBatch): records each as
// the unordered pair (lower index first, r_ab of that orientation: -r for a swapped one).
struct BatchRecorder {
  std::vector<std::vector<Pair>>* per;
  void symmetric_batch(std::size_t a, const sphworks::spatial::detail::PairHits& h) const {
    for (int i = 0; i < h.n; ++i) {
      const std::size_t b = h.b[i];
      const Vec3 d(h.d0[i], h.d1[i], h.d2[i]);
      if (a < b) (*per)[a].push_back({a, b, d, h.r2[i]});
      else (*per)[b].push_back({b, a, Vec3(-d), h.r2[i]});
    }
  }
};
static_assert(sphworks::spatial::detail::SymmetricBatch<BatchRecorder>);

// One test per combination of periodic axes (0, 1, 2 and 3 periodic).
class PairLoopPeriodic : public ::testing::TestWithParam<std::array<bool, 3>> {};

TEST_P(PairLoopPeriodic, MatchesBruteForce) {
  const std::array<bool, 3> m = GetParam();
  // Reach 1 (cells one radius wide) and reach 2 (half a radius, 5^3 stencil; a periodic axis
  // needs 5 cells).
  const std::array<std::array<int, 3>, 5> shapes1 = {{{3, 4, 5}, {5, 3, 4}, {4, 5, 3}, {3, 3, 3},
                                                      {12, 3, 10}}};
  const std::array<std::array<int, 3>, 5> shapes2 = {{{5, 6, 7}, {7, 5, 6}, {6, 7, 5}, {5, 5, 5},
                                                      {12, 5, 10}}};
  int configs = 0;
  std::vector<Pair> want, got, both;
  std::vector<std::vector<Pair>> per;
  for (int reach : {1, 2})
  for (const auto& n : reach == 1 ? shapes1 : shapes2)
    for (bool lattice : {false, true}) {
      const std::size_t npts = std::max<std::size_t>(700, 6 * n[0] * n[1] * n[2]);
      const Scene s = make(n, m, 0.9, lattice, npts, 11u + configs, reach);
      for (double frac : {1.0, 0.6}) {
        const double radius = frac * reach * s.grid.min_edge();
        const std::string what = "reach " + std::to_string(reach) + " cells " +
                                 std::to_string(n[0]) + "x" + std::to_string(n[1]) +
                                 "x" + std::to_string(n[2]) + " periodic " +
                                 std::to_string(m[0]) + std::to_string(m[1]) +
                                 std::to_string(m[2]) + (lattice ? " lattice" : " random") +
                                 " radius/edge " + std::to_string(frac);
        want = brute_pairs(s, radius);
        ASSERT_GT(want.size(), s.pos.size()) << what;  // a meaningful number of pairs

        got.clear();
        sphworks::spatial::for_each_pair(s.grid, s.pos, radius,
                                         [&](std::size_t a, std::size_t b, const Vec3& d,
                                             double r2) { got.push_back({a, b, d, r2}); });
        for (const Pair& p : got) ASSERT_LT(p.a, p.b) << what;
        expect_same(got, want, what + " for_each_pair");

        // Parallel: each pair pushed into the lower particle's own list (writes of a only).
        per.assign(s.pos.size(), {});
        sphworks::spatial::for_each_pair_parallel(
            s.grid, s.pos, radius,
            [&](std::size_t a, std::size_t b, const Vec3& d, double r2) {
              per[a].push_back({a, b, d, r2});
            },
            2);
        got.clear();
        for (const auto& v : per) got.insert(got.end(), v.begin(), v.end());
        expect_same(got, want, what + " for_each_pair_parallel");

        // The batched path (the SIMD filter where the CPU has AVX-512): the same pairs, r_ab
        // and r2 bit for bit.
        per.assign(s.pos.size(), {});
        sphworks::spatial::for_each_pair_parallel(s.grid, s.pos, radius, BatchRecorder{&per}, 2);
        got.clear();
        for (const auto& v : per) got.insert(got.end(), v.begin(), v.end());
        expect_same(got, want, what + " for_each_pair_parallel, batched");

        // Gather: both orientations, r_ba = min_image(x_b - x_a) computed directly.
        both.clear();
        for (const Pair& p : want) {
          both.push_back(p);
          const Vec3 d = min_image(s.pos[p.b] - s.pos[p.a], s.grid);
          both.push_back({p.b, p.a, d, norm2(d)});
        }
        per.assign(s.pos.size(), {});
        sphworks::spatial::for_each_neighbour(
            s.grid, s.pos, radius,
            [&](std::size_t a, std::size_t b, const Vec3& d, double r2) {
              per[a].push_back({a, b, d, r2});
            },
            2);
        got.clear();
        for (const auto& v : per) got.insert(got.end(), v.begin(), v.end());
        expect_same(got, both, what + " for_each_neighbour");
      }
      ++configs;
    }
  EXPECT_EQ(configs, 20);
}

// ActiveCells (active_cells.hpp): the loops given wet and near cells make the calls of the full
// loops that involve a wet particle (pair loop: a or b; gather OfWet: a; FromWet: b), in the
// same order per particle, and fewer calls in all. Wet: a slab on the low x face (next to the periodic
// seam when x is periodic) and every 37th particle; or a checkerboard of cells, where a stencil
// row of 2 reach + 1 cells breaks into up to reach + 1 ranges (spray: the ISPH `seed` still tank
// crashed on it when the range arrays held two per row).
TEST_P(PairLoopPeriodic, ActiveCellsLeaveOutOnlyDryCalls) {
  const std::array<bool, 3> m = GetParam();
  int configs = 0;
  for (int pattern : {0, 1})
  for (int reach : {1, 2})
    for (const std::array<int, 3>& n :
         {std::array<int, 3>{5, 6, 7}, std::array<int, 3>{12, 5, 10}}) {
      const Scene s = make(n, m, 0.9, false, 8 * n[0] * n[1] * n[2], 101u + configs, reach);
      const double radius = reach * s.grid.min_edge();
      const std::size_t N = s.pos.size();
      std::vector<char> wet(N);
      for (std::size_t i = 0; i < N; ++i) {
        if (pattern == 0) {
          wet[i] = s.pos[i].x() < s.grid.box().lo.x() + 0.6 || i % 37 == 0;
          continue;
        }
        int parity = 0;
        for (int k = 0; k < 3; ++k)
          parity += std::min(static_cast<int>(std::floor((s.pos[i][k] - s.grid.box().lo[k]) / 0.9)), n[k] - 1);
        wet[i] = parity % 2 == 0;
      }
      sphworks::spatial::ActiveCells active;
      active.build(s.grid, [&](std::size_t i) { return wet[i] != 0; });
      ASSERT_GT(active.wet_cells(), 0u);
      ASSERT_LT(active.wet_cells(), s.grid.num_cells());
      const std::string what = "pattern " + std::to_string(pattern) + " reach " + std::to_string(reach) + " periodic " +
                               std::to_string(m[0]) + std::to_string(m[1]) + std::to_string(m[2]);
      using PerParticle = std::vector<std::vector<Pair>>;
      const auto record = [&](PerParticle& per) {
        per.assign(N, {});
        return [&per](std::size_t a, std::size_t b, const Vec3& d, double r2) {
          per[a].push_back({a, b, d, r2});
        };
      };
      // The calls with a wet particle, in order, are those of the full loop; the calls left
      // out are calls without one (calls without one may remain: a dry pair in a wet cell).
      const auto expect_filtered = [&](const PerParticle& full, const PerParticle& part,
                                       auto keep, const std::string& loop) {
        std::size_t kept = 0, n_full = 0, n_part = 0;
        for (std::size_t a = 0; a < N; ++a) {
          std::vector<Pair> want, got;
          for (const Pair& p : full[a])
            if (keep(p)) want.push_back(p);
          for (const Pair& p : part[a])
            if (keep(p)) got.push_back(p);
          kept += want.size();
          n_full += full[a].size();
          n_part += part[a].size();
          ASSERT_EQ(got.size(), want.size()) << what << " " << loop << " particle " << a;
          for (std::size_t k = 0; k < want.size(); ++k) {
            ASSERT_EQ(got[k].b, want[k].b) << what << " " << loop;
            ASSERT_EQ(got[k].d, want[k].d) << what << " " << loop;
            ASSERT_EQ(got[k].r2, want[k].r2) << what << " " << loop;
          }
        }
        EXPECT_GT(kept, 0u) << what << " " << loop;
        EXPECT_LT(n_part, n_full) << what << " " << loop;  // the cells leave something out
      };
      PerParticle full, part;
      sphworks::spatial::for_each_pair_parallel(s.grid, s.pos, radius, record(full), 2);
      sphworks::spatial::for_each_pair_parallel(s.grid, s.pos, radius, record(part), 2, &active);
      expect_filtered(full, part, [&](const Pair& p) { return wet[p.a] || wet[p.b]; },
                      "for_each_pair_parallel");
      sphworks::spatial::for_each_neighbour(s.grid, s.pos, radius, record(full), 2);
      sphworks::spatial::for_each_neighbour(s.grid, s.pos, radius, record(part), 2, &active,
                                            sphworks::spatial::Gather::OfWet);
      expect_filtered(full, part, [&](const Pair& p) { return wet[p.a] != 0; }, "gather OfWet");
      sphworks::spatial::for_each_neighbour(s.grid, s.pos, radius, record(part), 2, &active,
                                            sphworks::spatial::Gather::FromWet);
      expect_filtered(full, part, [&](const Pair& p) { return wet[p.b] != 0; }, "gather FromWet");
      ++configs;
    }
  EXPECT_EQ(configs, 8);
}

INSTANTIATE_TEST_SUITE_P(Axes, PairLoopPeriodic,
                         ::testing::Values(std::array<bool, 3>{false, false, false},
                                           std::array<bool, 3>{true, false, false},
                                           std::array<bool, 3>{false, true, false},
                                           std::array<bool, 3>{false, false, true},
                                           std::array<bool, 3>{true, true, false},
                                           std::array<bool, 3>{true, false, true},
                                           std::array<bool, 3>{false, true, true},
                                           std::array<bool, 3>{true, true, true}));

TEST(PairLoop, PointQueryMatchesBruteForce) {
  for (const auto& m : {std::array<bool, 3>{false, false, false}, std::array<bool, 3>{true, false, true},
                        std::array<bool, 3>{true, true, true}}) {
    const Scene s = make({4, 3, 5}, m, 1.0, false, 800, 3);
    const double radius = 0.8;
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> u(-0.3, 1.3);  // also outside the box
    for (int q = 0; q < 200; ++q) {
      const Vec3 p0 = s.grid.box().lo + Vec3(u(rng), u(rng), u(rng)).cwiseProduct(
                                            s.grid.box().hi - s.grid.box().lo);
      Vec3 p = p0;
      sphworks::spatial::wrap_periodic(s.grid, std::span<Vec3>(&p, 1));
      std::vector<Pair> want, got;
      for (std::size_t b = 0; b < s.pos.size(); ++b) {
        const Vec3 d = min_image(p - s.pos[b], s.grid);
        if (norm2(d) < radius * radius) want.push_back({0, b, d, norm2(d)});
      }
      sphworks::spatial::for_each_near(s.grid, s.pos, p0, radius,
                                       [&](std::size_t b, const Vec3& d, double r2) {
                                         got.push_back({0, b, d, r2});
                                       });
      expect_same(got, want, "point query");
    }
  }
}

// A smooth pair weight and an antisymmetric pair vector (pressure-force-like).
double weight(double r2, double R2) {
  const double t = 1 - r2 / R2;
  return t * t * t;
}
double gfun(double r2, double R2) { return (1 - std::sqrt(r2 / R2)) / (0.05 + r2); }

struct Sums {
  std::vector<double> w;
  std::vector<Vec3> v;
};

Sums symmetric_sums(const Scene& s, double radius, int threads) {
  const double R2 = radius * radius;
  Sums out{std::vector<double>(s.pos.size(), 0.0), std::vector<Vec3>(s.pos.size(), Vec3::Zero())};
  sphworks::spatial::for_each_pair_parallel(
      s.grid, s.pos, radius,
      [&](std::size_t a, std::size_t b, const Vec3& d, double r2) {
        const double w = weight(r2, R2);
        out.w[a] += w;
        out.w[b] += w;
        const Vec3 f = d * gfun(r2, R2);
        out.v[a] += f;
        out.v[b] -= f;
      },
      threads);
  return out;
}

bool bit_identical(const Sums& x, const Sums& y) {
  return x.w.size() == y.w.size() &&
         std::memcmp(x.w.data(), y.w.data(), x.w.size() * sizeof(double)) == 0 &&
         std::memcmp(x.v.data(), y.v.data(), x.v.size() * sizeof(Vec3)) == 0;
}

TEST(PairLoop, SymmetricAccumulationIsExactDeterministicAndConserving) {
  // Periodic slow axes with 3, 4 and 5 layers (odd counts: the two-layer last slab), a
  // non-periodic one, and a larger mixed box.
  const std::array<std::array<int, 3>, 5> shapes = {{{3, 3, 3}, {3, 3, 4}, {4, 3, 5}, {3, 4, 7},
                                                     {5, 4, 6}}};
  // Reach 2: slabs of two layers; 5, 6, 7 and 9 periodic layers give 2, 2 (merged), 2 (merged)
  // and 4 slabs.
  const std::array<std::array<int, 3>, 4> shapes2 = {{{5, 5, 5}, {5, 5, 6}, {5, 6, 7}, {6, 5, 9}}};
  const std::array<std::array<bool, 3>, 3> masks = {
      {{true, true, true}, {false, false, false}, {true, false, true}}};
  std::vector<std::pair<int, std::array<int, 3>>> cases;
  for (const auto& n : shapes) cases.push_back({1, n});
  for (const auto& n : shapes2) cases.push_back({2, n});
  for (const auto& [reach, n] : cases)
    for (const auto& m : masks) {
      const double edge = 1.0 / reach;
      const Scene s = make(n, m, edge, false, 40 * n[0] * n[1] * n[2] / (reach * reach), 17, reach);
      const double radius = 1.0;
      const double R2 = radius * radius;
      const std::string what = "reach " + std::to_string(reach) + " cells " +
                               std::to_string(n[0]) + "x" + std::to_string(n[1]) + "x" +
                               std::to_string(n[2]) + " periodic " + std::to_string(m[0]) +
                               std::to_string(m[1]) + std::to_string(m[2]);
      const Sums one = symmetric_sums(s, radius, 1);
      for (int threads : {2, 3, 4})
        for (int rep = 0; rep < 2; ++rep)
          EXPECT_TRUE(bit_identical(one, symmetric_sums(s, radius, threads)))
              << what << " threads " << threads;

      // Oracle: for each a, the sum over all b != a in index order.
      const std::size_t N = s.pos.size();
      Vec3 total = Vec3::Zero();
      double scale = 0;
      for (std::size_t a = 0; a < N; ++a) {
        double w = 0, wabs = 0;
        Vec3 v = Vec3::Zero();
        double vabs = 0;
        for (std::size_t b = 0; b < N; ++b) {
          if (b == a) continue;
          const Vec3 d = min_image(s.pos[a] - s.pos[b], s.grid);
          const double r2 = norm2(d);
          if (!(r2 < R2)) continue;
          w += weight(r2, R2);
          wabs += weight(r2, R2);
          v += d * gfun(r2, R2);
          vabs += d.norm() * gfun(r2, R2);
        }
        ASSERT_LE(std::abs(one.w[a] - w), 1e-12 * std::max(wabs, 1e-300)) << what << " a " << a;
        ASSERT_LE((one.v[a] - v).norm(), 1e-12 * std::max(vabs, 1e-300)) << what << " a " << a;
        total += one.v[a];
        scale += vabs;
      }
      ASSERT_GT(scale, 0);
      EXPECT_LE(total.norm(), 1e-12 * scale) << what;  // equal and opposite: momentum balance
    }
}

// The order in which each particle receives its contributions is the same for any thread
// count (a stronger statement than equal sums), and the gather gives the same lists too.
TEST(PairLoop, ContributionOrderIndependentOfThreads) {
  const Scene s = make({5, 4, 7}, {true, false, true}, 1.0, false, 5000, 23);
  auto sequence = [&](int threads) {
    std::vector<std::vector<std::size_t>> seq(s.pos.size());
    sphworks::spatial::for_each_pair_parallel(
        s.grid, s.pos, 1.0,
        [&](std::size_t a, std::size_t b, const Vec3&, double) {
          seq[a].push_back(b);
          seq[b].push_back(a);
        },
        threads);
    return seq;
  };
  auto gather = [&](int threads) {
    std::vector<std::vector<std::size_t>> seq(s.pos.size());
    sphworks::spatial::for_each_neighbour(
        s.grid, s.pos, 1.0,
        [&](std::size_t a, std::size_t b, const Vec3&, double) { seq[a].push_back(b); }, threads);
    return seq;
  };
  const auto one = sequence(1);
  EXPECT_EQ(one, sequence(2));
  EXPECT_EQ(one, sequence(4));
  const auto g1 = gather(1);
  EXPECT_EQ(g1, gather(2));
  EXPECT_EQ(g1, gather(3));
}

TEST(PairLoop, RefusesBadUse) {
  Scene s = make({3, 3, 3}, {false, false, false}, 1.0, false, 100, 1);
  auto nop = [](std::size_t, std::size_t, const Vec3&, double) {};
  EXPECT_THROW(sphworks::spatial::for_each_pair(s.grid, s.pos, 1.01, nop), sphworks::Error);
  EXPECT_THROW(sphworks::spatial::for_each_pair(s.grid, s.pos, 0.0, nop), sphworks::Error);
  s.pos.pop_back();
  EXPECT_THROW(sphworks::spatial::for_each_pair_parallel(s.grid, s.pos, 1.0, nop), sphworks::Error);
  EXPECT_THROW(sphworks::spatial::for_each_neighbour(s.grid, s.pos, 1.0, nop), sphworks::Error);
}

}  // namespace
