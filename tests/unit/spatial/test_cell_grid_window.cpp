// A window of a cell grid (one MPI rank's cells): the pair loops give the particles whose whole
// stencil lies in the window the same sums, bit for bit, as the whole grid does.
#include "sphworks/spatial/pair_loop.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace {

using sphworks::ParticleSet;
using sphworks::Vec3;
using sphworks::spatial::Box;
using sphworks::spatial::CellGrid;

ParticleSet random_set(std::size_t n, const Box& box, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  ParticleSet ps;
  ps.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    ps.id[i] = 1000 + (i * 7919) % n;
    for (int k = 0; k < 3; ++k) ps.position[i][k] = box.lo[k] + u(rng) * (box.hi[k] - box.lo[k]);
    ps.mass[i] = 1 + u(rng);
  }
  return ps;
}

// A symmetric pair sum (into a and b) and a gather, both sensitive to the order of the terms.
struct Sums {
  std::vector<double> pair, gather;
};

Sums sums(CellGrid& grid, ParticleSet& ps, double R, int threads) {
  sphworks::spatial::sort_particles(grid, ps, true);
  Sums s{std::vector<double>(ps.size(), 0.0), std::vector<double>(ps.size(), 0.0)};
  sphworks::spatial::for_each_pair_parallel(
      grid, ps.position, R,
      [&](std::size_t a, std::size_t b, const Vec3& r, double r2) {
        const double w = std::exp(-r2) * (1 + 0.1 * r.x());
        s.pair[a] += w * ps.mass[b];
        s.pair[b] += w * ps.mass[a] * 1.0000001;
      },
      threads);
  sphworks::spatial::for_each_neighbour(
      grid, ps.position, R,
      [&](std::size_t a, std::size_t b, const Vec3& r, double r2) {
        s.gather[a] += std::sqrt(r2) * ps.mass[b] + 1e-3 * r.z();
      },
      threads);
  return s;
}

void check_window(const Box& box, double R, const std::array<int, 3>& lo,
                  const std::array<int, 3>& hi, int threads) {
  ParticleSet all = random_set(6000, box, 7);
  CellGrid whole(box, R, 2);
  const Sums ref = sums(whole, all, R, threads);
  std::map<std::uint64_t, std::size_t> index_of;
  for (std::size_t i = 0; i < all.size(); ++i) index_of[all.id[i]] = i;

  CellGrid win = whole.window(lo, hi);
  ParticleSet part;
  std::vector<std::size_t> keep;
  std::array<int, 3> c{};
  for (std::size_t i = 0; i < all.size(); ++i) {
    ASSERT_TRUE(whole.global_cell(all.position[i], c));
    bool in = true;
    for (int k = 0; k < 3; ++k) in = in && c[k] >= lo[k] && c[k] < hi[k];
    if (in) keep.push_back(i);
  }
  part = all;
  part.permute(keep);
  const Sums got = sums(win, part, R, threads);
  std::size_t inner = 0;
  for (std::size_t i = 0; i < part.size(); ++i) {
    ASSERT_TRUE(whole.global_cell(part.position[i], c));
    bool deep = true;  // the whole stencil inside the window (or at the grid's edge)
    for (int k = 0; k < 3; ++k) {
      const int r = win.reach();
      deep = deep && (c[k] - r >= lo[k] || lo[k] == 0) &&
             (c[k] + r < hi[k] || hi[k] == whole.cells(k));
    }
    if (!deep) continue;
    ++inner;
    const std::size_t j = index_of.at(part.id[i]);
    ASSERT_EQ(got.pair[i], ref.pair[j]) << "particle " << part.id[i];
    ASSERT_EQ(got.gather[i], ref.gather[j]) << "particle " << part.id[i];
  }
  EXPECT_GT(inner, 100u);
}

TEST(CellGridWindow, PairAndGatherSumsAreBitIdenticalInside) {
  Box box;
  box.lo = Vec3(0, 0, 0);
  box.hi = Vec3(3.2, 1.0, 1.1);
  const double R = 0.12;
  CellGrid whole(box, R, 2);
  ASSERT_EQ(whole.axis(2), 0);  // x is the slow axis: windows along it cut the slabs
  // Windows starting on odd and even layers of x (slab phases), cut in y too.
  for (int x0 : {0, 3, 6, 7, 13}) {
    SCOPED_TRACE("x0 = " + std::to_string(x0));
    check_window(box, R, {x0, 2, 0}, {x0 + 19, whole.cells(1), whole.cells(2)}, 2);
    check_window(box, R, {x0, 0, 3}, {whole.cells(0), 11, whole.cells(2)}, 1);
  }
}

TEST(CellGridWindow, PeriodicAxisSpannedWhole) {
  Box box;
  box.lo = Vec3(0, 0, 0);
  box.hi = Vec3(3.0, 1.0, 1.0);
  box.periodic = {false, true, false};
  const double R = 0.12;
  CellGrid whole(box, R, 2);
  check_window(box, R, {5, 0, 0}, {22, whole.cells(1), whole.cells(2)}, 2);
  // Cut on the periodic axis: the window runs on into the images and is not periodic there;
  // a position one period up lies in the image cells past the grid's end.
  const CellGrid cut = whole.window({5, -2, 0}, {22, 5, whole.cells(2)});
  EXPECT_FALSE(cut.box().periodic[1]);
  EXPECT_EQ(cut.offset(1), -2);
  const Vec3 x(0.5, 0.05, 0.5);
  ASSERT_NE(cut.cell_of(x), CellGrid::kOutside);
  EXPECT_EQ(cut.cell_of(x + Vec3(0, 1.0, 0)), CellGrid::kOutside);  // cell n + 0: past hi = 5
  EXPECT_NE(cut.cell_of(x - Vec3(0, 0.1, 0)), CellGrid::kOutside);  // an image below 0
  EXPECT_THROW(whole.window({5, -whole.cells(1) - 1, 0}, {22, 3, whole.cells(2)}), sphworks::Error);
}

TEST(CellGridWindow, CellsAndRefusals) {
  Box box;
  box.hi = Vec3(1, 1, 1);
  CellGrid whole(box, 0.1, 1);
  const CellGrid w = whole.window({2, 3, 4}, {5, 7, 9});
  EXPECT_EQ(w.cells(0), 3);
  EXPECT_EQ(w.offset(2), 4);
  EXPECT_EQ(w.global_cells(1), whole.cells(1));
  EXPECT_EQ(w.cell_of(Vec3(0.05, 0.05, 0.05)), CellGrid::kOutside);
  EXPECT_EQ(w.cell_of(Vec3(0.25, 0.35, 0.45)), w.linear(0, 0, 0) + 0 * w.num_cells());
  EXPECT_THROW(whole.window({2, 3, 4}, {2, 7, 9}), sphworks::Error);
  EXPECT_THROW(whole.window({2, 3, 4}, {5, 7, 11}), sphworks::Error);
}

}  // namespace
