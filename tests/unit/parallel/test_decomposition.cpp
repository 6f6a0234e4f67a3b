// The domain decomposition of libs/parallel (parallel/decomposition.hpp). Serial tests cut into
// any number of parts over MPI_COMM_SELF; the tests over MPI_COMM_WORLD run as they are under
// mpiexec -n 1 or 3 (test_parallel_decomposition_3_ranks) and compare with the serial result.
// References are brute force: every cell against every box, every plane of every cut, an
// exhaustive search over all planes for which rank counts a small box can take.
#include "sphworks/core/error.hpp"
#include "sphworks/parallel/decomposition.hpp"

#include <gtest/gtest.h>
#include <mpi.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <map>
#include <string>
#include <tuple>
#include <vector>

namespace {

using sphworks::Error;
using sphworks::parallel::CellBox;
using sphworks::parallel::Decomposition;
using sphworks::parallel::WorkItem;
using Dims = std::array<int, 3>;
using Allowed = std::array<bool, 3>;
constexpr Allowed kAll{true, true, true};

// MPI for the whole test program (gtest_main's main), at the solver's thread level.
class MpiEnvironment : public testing::Environment {
 public:
  void SetUp() override {
    int initialised = 0;
    MPI_Initialized(&initialised);
    if (!initialised) {
      int provided = 0;
      MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
    }
  }
  void TearDown() override {
    int finalised = 0;
    MPI_Finalized(&finalised);
    if (!finalised) MPI_Finalize();
  }
};
[[maybe_unused]] testing::Environment* const kMpiEnvironment =
    testing::AddGlobalTestEnvironment(new MpiEnvironment);

int world_rank() {
  int r = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &r);
  return r;
}
int world_size() {
  int s = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &s);
  return s;
}

// A fixed, uneven work per cell (a hash; zero in about one cell of seven).
std::int64_t hashed_work(int i, int j, int k) {
  return (std::int64_t(i) * 7919 + std::int64_t(j) * 104729 + std::int64_t(k) * 1299709) % 7 *
         (1 + (i * 31 + j * 17 + k * 5) % 11);
}

std::vector<WorkItem> items_of(const Dims& n, std::int64_t (*work)(int, int, int)) {
  std::vector<WorkItem> items;
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i) items.push_back({{i, j, k}, work(i, j, k)});
  return items;
}

Decomposition serial(const Dims& n, const Allowed& allowed, int parts,
                     const std::vector<WorkItem>& items) {
  return Decomposition::bisect(MPI_COMM_SELF, n, allowed, parts, items);
}

// Work of the items inside a box, by brute force.
std::int64_t work_in(const CellBox& b, const std::vector<WorkItem>& items) {
  std::int64_t w = 0;
  for (const WorkItem& it : items)
    if (b.contains(it.cell)) w += it.work;
  return w;
}

// Every cell of the grid lies in exactly one box, that box's rank is owner(), no box is empty,
// and every cut's children tile their parent along its axis.
void expect_tiling(const Decomposition& d) {
  const Dims n = d.cells();
  std::int64_t total = 0;
  for (int r = 0; r < d.ranks(); ++r) {
    EXPECT_FALSE(d.box(r).empty()) << "rank " << r;
    total += d.box(r).cells();
  }
  EXPECT_EQ(total, std::int64_t(n[0]) * n[1] * n[2]);
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i) {
        int holder = -1, count = 0;
        for (int r = 0; r < d.ranks(); ++r)
          if (d.box(r).contains({i, j, k})) holder = r, ++count;
        ASSERT_EQ(count, 1) << "cell " << i << " " << j << " " << k;
        ASSERT_EQ(d.owner({i, j, k}), holder) << "cell " << i << " " << j << " " << k;
      }
  for (const auto& node : d.tree()) {
    if (node.leaf()) {
      EXPECT_EQ(node.end_rank - node.first_rank, 1);
      EXPECT_EQ(node.box, d.box(node.first_rank));
      continue;
    }
    const auto& lo = d.tree()[node.lower];
    const auto& up = d.tree()[node.upper];
    const int q = node.end_rank - node.first_rank;
    EXPECT_EQ(lo.first_rank, node.first_rank);
    EXPECT_EQ(lo.end_rank - lo.first_rank, q / 2);  // lower part: first floor(q/2) ranks
    EXPECT_EQ(up.first_rank, lo.end_rank);
    EXPECT_EQ(up.end_rank, node.end_rank);
    EXPECT_EQ(lo.box.cells() + up.box.cells(), node.box.cells());
    EXPECT_EQ(lo.box.hi[node.axis], node.plane);
    EXPECT_EQ(up.box.lo[node.axis], node.plane);
  }
}

// Whether a box fits q ranks under the cut rule, by exhaustive search over all planes.
bool fits_exhaustive(const Dims& d, const Allowed& allowed, int q,
                     std::map<std::tuple<Dims, int>, bool>& memo) {
  if (q == 1) return true;
  int a = -1;
  for (int k = 0; k < 3; ++k)
    if (allowed[k] && (a < 0 || d[k] >= d[a])) a = k;
  if (a < 0 || d[a] < 2) return false;
  const auto key = std::make_tuple(d, q);
  if (const auto it = memo.find(key); it != memo.end()) return it->second;
  bool ok = false;
  for (int p = 1; p < d[a] && !ok; ++p) {
    Dims lo = d, up = d;
    lo[a] = p;
    up[a] = d[a] - p;
    ok = fits_exhaustive(lo, allowed, q / 2, memo) && fits_exhaustive(up, allowed, q - q / 2, memo);
  }
  return memo[key] = ok;
}

// Brute-force oracle of each cut: its axis follows the rule, and no other plane whose parts
// fit their ranks has a smaller max(W_l / q_l, W_u / q_u) (nor an equal one below it).
void expect_optimal_cuts(const Decomposition& d, const Allowed& allowed,
                         const std::vector<WorkItem>& items) {
  for (const auto& node : d.tree()) {
    if (node.leaf()) continue;
    const Dims dims{node.box.hi[0] - node.box.lo[0], node.box.hi[1] - node.box.lo[1],
                    node.box.hi[2] - node.box.lo[2]};
    int a = -1;
    for (int k = 0; k < 3; ++k)
      if (allowed[k] && (a < 0 || dims[k] >= dims[a])) a = k;
    ASSERT_EQ(node.axis, a);
    const int q = node.end_rank - node.first_rank, ql = q / 2, qu = q - ql;
    const bool no_work = work_in(node.box, items) == 0;
    auto cost = [&](int plane) {  // as a double: exact enough for these small sums
      CellBox lo = node.box, up = node.box;
      lo.hi[a] = plane;
      up.lo[a] = plane;
      const double wl = no_work ? double(lo.cells()) : double(work_in(lo, items));
      const double wu = no_work ? double(up.cells()) : double(work_in(up, items));
      return std::max(wl / ql, wu / qu);
    };
    const double chosen = cost(node.plane);
    for (int plane = node.box.lo[a] + 1; plane < node.box.hi[a]; ++plane) {
      Dims lo = dims, up = dims;
      lo[a] = plane - node.box.lo[a];
      up[a] = node.box.hi[a] - plane;
      if (!sphworks::parallel::fits(lo, allowed, ql) || !sphworks::parallel::fits(up, allowed, qu))
        continue;
      if (plane < node.plane)
        EXPECT_GT(cost(plane), chosen) << "plane " << plane << " vs " << node.plane;
      else
        EXPECT_GE(cost(plane), chosen) << "plane " << plane << " vs " << node.plane;
    }
  }
}

TEST(CellBox, ContainsCountsAndEmpty) {
  const CellBox b{{1, 2, 3}, {4, 4, 5}};
  EXPECT_EQ(b.cells(), 3 * 2 * 2);
  EXPECT_FALSE(b.empty());
  EXPECT_TRUE(b.contains({1, 2, 3}));
  EXPECT_TRUE(b.contains({3, 3, 4}));
  EXPECT_FALSE(b.contains({4, 3, 4}));  // hi is excluded
  EXPECT_FALSE(b.contains({0, 3, 4}));
  const CellBox e{{1, 2, 3}, {4, 2, 5}};
  EXPECT_TRUE(e.empty());
  EXPECT_EQ(e.cells(), 0);
}

TEST(Decomposition, OneBoxOverTheGrid) {
  const Decomposition d({5, 3, 2});
  EXPECT_EQ(d.ranks(), 1);
  EXPECT_EQ(d.box(0), (CellBox{{0, 0, 0}, {5, 3, 2}}));
  EXPECT_EQ(d.describe(), "");
  expect_tiling(d);
  EXPECT_EQ(serial({5, 3, 2}, kAll, 1, items_of({5, 3, 2}, hashed_work)), d);
  EXPECT_THROW(d.owner({5, 0, 0}), Error);
  EXPECT_THROW(d.owner({0, -1, 0}), Error);
  EXPECT_THROW(d.box(1), Error);
  EXPECT_THROW(Decomposition({5, 0, 2}), Error);
  EXPECT_THROW(serial({5, 3, 2}, kAll, 0, {}), Error);
}

TEST(Decomposition, BoxesTileTheGridAndOwnerAgreesForOneToNineParts) {
  const Dims n{13, 7, 5};
  const auto items = items_of(n, hashed_work);
  for (const Allowed& allowed : {kAll, Allowed{true, false, true}}) {
    for (int parts = 1; parts <= 9; ++parts) {
      SCOPED_TRACE("parts " + std::to_string(parts));
      const Decomposition d = serial(n, allowed, parts, items);
      ASSERT_EQ(d.ranks(), parts);
      expect_tiling(d);
      expect_optimal_cuts(d, allowed, items);
    }
  }
}

TEST(Decomposition, NoWorkSplitsByCellCountOnTheLongestAxis) {
  // 10 layers along x for 3 ranks: lower 3 (1 rank) vs upper 7 (3.5 per rank) beats 4 vs 6 (3
  // per rank, but 4 for the lower rank); the 7 layers for 2 ranks: 3 | 4 and 4 | 3 tie, so 3.
  const Decomposition d = serial({10, 4, 4}, kAll, 3, {});
  EXPECT_EQ(d.describe(), "x = 3 (ranks 0 | 1-2)\n  x = 6 (ranks 1 | 2)\n");
  // Items of zero work are no work either.
  EXPECT_EQ(serial({10, 4, 4}, kAll, 3, {{{9, 0, 0}, 0}, {{1, 1, 1}, 0}}), d);
  // Ties between axes go to the later one: 8 x 8 x 4 cuts y; with y forbidden, x.
  EXPECT_EQ(serial({8, 8, 4}, kAll, 2, {}).describe(), "y = 4 (ranks 0 | 1)\n");
  EXPECT_EQ(serial({8, 8, 4}, {true, false, true}, 2, {}).describe(), "x = 4 (ranks 0 | 1)\n");
}

TEST(Decomposition, UniformWorkGivesEachPartItsShareWithinOneLayer) {
  const Dims n{24, 12, 10};
  const auto items = items_of(n, [](int, int, int) -> std::int64_t { return 3; });
  for (int parts = 2; parts <= 9; ++parts) {
    SCOPED_TRACE("parts " + std::to_string(parts));
    const Decomposition d = serial(n, kAll, parts, items);
    for (const auto& node : d.tree()) {
      if (node.leaf()) continue;
      const int q = node.end_rank - node.first_rank;
      const CellBox& lo = d.tree()[node.lower].box;
      const int layers = node.box.hi[node.axis] - node.box.lo[node.axis];
      const std::int64_t layer = 3 * node.box.cells() / layers;  // work of one layer
      const double share = double(work_in(node.box, items)) * (q / 2) / q;
      EXPECT_LE(std::abs(double(work_in(lo, items)) - share), double(layer));
    }
  }
  // Power-of-two counts on a grid they divide: all boxes equal.
  const auto ones = items_of({16, 16, 16}, [](int, int, int) -> std::int64_t { return 1; });
  for (int parts : {2, 4, 8}) {
    const Decomposition d = serial({16, 16, 16}, kAll, parts, ones);
    for (int r = 0; r < parts; ++r) EXPECT_EQ(d.box(r).cells(), 4096 / parts) << r;
  }
}

TEST(Decomposition, DamBreakBlockBalancesWithinTheGranularityBound) {
  // A long tank of 160 x 40 x 30 cells; the water column fills x < 48, z < 17 across the whole
  // width with 100 units of work per cell, the rest holds 1 per cell (walls, spray). On a
  // coarser grid (120 x 30 x 30) a single heavy layer is 12 % of a rank's share: the bound
  // below then allows 1.17 and the test would not say whether the cut rule is good.
  const Dims n{160, 40, 30};
  const auto items = items_of(n, [](int i, int, int k) -> std::int64_t {
    return i < 48 && k < 17 ? 100 : 1;
  });
  const double total = double(work_in(CellBox{{0, 0, 0}, n}, items));
  for (int parts : {2, 4}) {
    SCOPED_TRACE("parts " + std::to_string(parts));
    const Decomposition d = serial(n, kAll, parts, items);
    expect_optimal_cuts(d, kAll, items);
    // A cut of a box of q ranks whose heaviest layer is L leaves at most W/q + L/q_lower per
    // rank in each part (the optimum is at most one layer past the balance point). Chained down
    // the tree, this bounds each box by what the cell granularity allows.
    std::vector<double> bound(d.tree().size(), 0);
    bound[0] = total / parts;
    for (std::size_t id = 0; id < d.tree().size(); ++id) {
      const auto& node = d.tree()[id];
      if (node.leaf()) continue;
      double heaviest = 0;
      for (int c = node.box.lo[node.axis]; c < node.box.hi[node.axis]; ++c) {
        CellBox layer = node.box;
        layer.lo[node.axis] = c;
        layer.hi[node.axis] = c + 1;
        heaviest = std::max(heaviest, double(work_in(layer, items)));
      }
      const int ql = (node.end_rank - node.first_rank) / 2;
      bound[node.lower] = bound[node.upper] = bound[id] + heaviest / ql;
    }
    double max_work = 0, max_bound = 0;
    for (std::size_t id = 0; id < d.tree().size(); ++id) {
      const auto& node = d.tree()[id];
      if (!node.leaf()) continue;
      const double w = double(work_in(node.box, items));
      EXPECT_LE(w, bound[id] * (1 + 1e-12)) << "rank " << node.first_rank;
      max_work = std::max(max_work, w);
      max_bound = std::max(max_bound, bound[id]);
    }
    const double mean = total / parts;
    std::cout << "[ dam break ] parts " << parts << ": max/mean " << max_work / mean
              << ", granularity bound " << max_bound / mean << "\n" << d.describe();
    ASSERT_LE(max_bound / mean, 1.15);  // the granularity allows 1.15 here
    EXPECT_LE(max_work / mean, 1.15);
  }
}

TEST(Decomposition, AForbiddenAxisIsNeverCut) {
  const Dims n{6, 10, 8};
  const auto items = items_of(n, hashed_work);
  for (const Allowed& allowed : {Allowed{true, false, true}, Allowed{false, false, true}}) {
    for (int parts = 2; parts <= 8; ++parts) {
      const Decomposition d = serial(n, allowed, parts, items);
      for (const auto& node : d.tree())
        if (!node.leaf()) {
          EXPECT_TRUE(allowed[node.axis]) << "parts " << parts;
        }
      for (int r = 0; r < parts; ++r)
        for (int k = 0; k < 3; ++k)
          if (!allowed[k]) {
            EXPECT_EQ(d.box(r).lo[k], 0);
            EXPECT_EQ(d.box(r).hi[k], n[k]);
          }
      expect_tiling(d);
    }
  }
}

TEST(Decomposition, TooManyRanksIsRefusedWithTheLargestCountThatFits) {
  // 3 x 3 cells fit 7 ranks but not 8: the 4 ranks of the lower part need 2 of the 3 rows and
  // leave 1 row for the other 4.
  EXPECT_NO_THROW(serial({3, 3, 1}, kAll, 7, {}));
  try {
    serial({3, 3, 1}, kAll, 8, {});
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("too many ranks (8) for a grid of 3 x 3 x 1 cells"),
              std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("use at most 7 ranks"), std::string::npos) << e.what();
  }
  try {
    serial({4, 4, 4}, {false, true, false}, 5, {});
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("use at most 4 ranks"), std::string::npos) << e.what();
  }
}

TEST(Decomposition, FitsExactlyTheRankCountsAnExhaustiveSearchFinds) {
  for (const Allowed& allowed : {kAll, Allowed{true, false, true}}) {
    std::map<std::tuple<Dims, int>, bool> memo;
    for (int a = 1; a <= 5; ++a)
      for (int b = 1; b <= 5; ++b)
        for (int c = 1; c <= 5; ++c) {
          const Dims n{a, b, c};
          int largest = 0;
          for (int q = 1; q <= a * b * c + 1; ++q) {
            const bool exhaustive = fits_exhaustive(n, allowed, q, memo);
            ASSERT_EQ(sphworks::parallel::fits(n, allowed, q), exhaustive)
                << a << " x " << b << " x " << c << ", " << q << " ranks";
            if (exhaustive) {
              EXPECT_EQ(largest, q - 1)
                  << "a gap below " << q << " on " << a << "x" << b << "x" << c;
              largest = q;
            }
          }
          EXPECT_EQ(sphworks::parallel::max_parts(n, allowed, a * b * c + 1), largest);
          // bisect succeeds exactly where the search says (cells of uneven work).
          if (largest < a * b * c + 1) {
            EXPECT_THROW(serial(n, allowed, largest + 1, items_of(n, hashed_work)), Error);
          }
          expect_tiling(serial(n, allowed, largest, items_of(n, hashed_work)));
        }
  }
}

TEST(Decomposition, SameResultForAnyOrderOrSplitOfTheItems) {
  const Dims n{11, 9, 7};
  auto items = items_of(n, hashed_work);
  const Decomposition ref = serial(n, kAll, 6, items);
  std::reverse(items.begin(), items.end());
  EXPECT_EQ(serial(n, kAll, 6, items), ref);
  std::vector<WorkItem> halves;  // every cell's work in two items
  for (const WorkItem& it : items) {
    halves.push_back({it.cell, it.work / 2});
    halves.push_back({it.cell, it.work - it.work / 2});
  }
  std::rotate(halves.begin(), halves.begin() + 101, halves.end());
  EXPECT_EQ(serial(n, kAll, 6, halves), ref);
  EXPECT_EQ(serial(n, kAll, 6, halves).describe(), ref.describe());
}

TEST(Decomposition, BadItemsAreRefused) {
  EXPECT_THROW(serial({4, 4, 4}, kAll, 2, {{{4, 0, 0}, 1}}), Error);
  EXPECT_THROW(serial({4, 4, 4}, kAll, 2, {{{0, -1, 0}, 1}}), Error);
  EXPECT_THROW(serial({4, 4, 4}, kAll, 1, {{{0, 0, 9}, 1}}), Error);  // also with one part
  EXPECT_THROW(serial({4, 4, 4}, kAll, 2, {{{1, 1, 1}, -3}}), Error);
}

// --- over MPI_COMM_WORLD: any spread of the items gives the serial result ---

TEST(DecompositionWorld, AnySpreadOverTheRanksGivesTheSerialResult) {
  const int rank = world_rank(), size = world_size();
  const Dims n{17, 9, 6};
  const auto all = items_of(n, hashed_work);
  const int count = static_cast<int>(all.size());
  // Three spreads: round robin; uneven contiguous chunks (quadratic bounds); all items on the
  // last rank in reverse order, their work split in two items.
  std::vector<std::vector<WorkItem>> spreads(3);
  for (int i = 0; i < count; ++i)
    if (i % size == rank) spreads[0].push_back(all[i]);
  const auto bound = [&](int r) { return int(std::int64_t(count) * r * r / (size * size)); };
  for (int i = bound(rank); i < bound(rank + 1); ++i) spreads[1].push_back(all[i]);
  if (rank == size - 1)
    for (int i = count - 1; i >= 0; --i) {
      spreads[2].push_back({all[i].cell, all[i].work / 3});
      spreads[2].push_back({all[i].cell, all[i].work - all[i].work / 3});
    }
  for (int parts : {size, 5, 8}) {
    const Decomposition ref = serial(n, kAll, parts, all);
    for (std::size_t s = 0; s < spreads.size(); ++s) {
      const Decomposition d = Decomposition::bisect(MPI_COMM_WORLD, n, kAll, parts, spreads[s]);
      EXPECT_EQ(d, ref) << "spread " << s << ", parts " << parts << "\n" << d.describe();
      EXPECT_EQ(d.describe(), ref.describe()) << "spread " << s << ", parts " << parts;
    }
  }
}

TEST(DecompositionWorld, AnItemOutsideTheGridOnOneRankFailsOnEveryRankAlike) {
  const int rank = world_rank(), size = world_size();
  std::vector<WorkItem> items{{{rank % 4, 0, 0}, 5}};
  if (rank == size - 1) items.push_back({{99, 0, 0}, 2});
  try {
    Decomposition::bisect(MPI_COMM_WORLD, {4, 4, 4}, kAll, size, items);
    ADD_FAILURE() << "no error on rank " << rank;
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("1 work item(s) outside the grid of 4 x 4 x 4 cells"), std::string::npos) << m;
    EXPECT_NE(m.find("cell (99, 0, 0) with work 2 on rank " + std::to_string(size - 1)),
              std::string::npos) << m;
  }
  // The communicator is still usable in step: a good call afterwards works.
  EXPECT_EQ(Decomposition::bisect(MPI_COMM_WORLD, {4, 4, 4}, kAll, 2, {}).describe(),
            "z = 2 (ranks 0 | 1)\n");
}

TEST(DecompositionWorld, WorkImbalanceIsMaxOverMean) {
  using sphworks::parallel::work_imbalance;
  const int rank = world_rank(), size = world_size();
  EXPECT_DOUBLE_EQ(work_imbalance(MPI_COMM_WORLD, rank + 1), 2.0 * size / (size + 1));
  EXPECT_DOUBLE_EQ(work_imbalance(MPI_COMM_WORLD, 0), 1.0);
  EXPECT_DOUBLE_EQ(work_imbalance(MPI_COMM_WORLD, rank == 0 ? 6 : 0), double(size));
  EXPECT_DOUBLE_EQ(work_imbalance(MPI_COMM_WORLD, 7), 1.0);
  EXPECT_THROW(work_imbalance(MPI_COMM_WORLD, rank == size - 1 ? -1 : 4), Error);
}

}  // namespace
