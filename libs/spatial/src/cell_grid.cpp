// Cell grid geometry and the counting sort into canonical (cell, id) order.
#include "sphworks/spatial/cell_grid.hpp"

#include "sphworks/core/error.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace sphworks::spatial {

namespace {
constexpr const char* kAxisName[3] = {"x", "y", "z"};
}

CellGrid::CellGrid(const Box& box, double min_radius, int reach) : box_(box), reach_(reach) {
  if (!(min_radius > 0) || !std::isfinite(min_radius))
    throw Error("CellGrid: the radius must be positive and finite, got " +
                std::to_string(min_radius));
  if (reach < 1 || reach > kMaxReach)
    throw Error("CellGrid: the reach must be 1 or 2, got " + std::to_string(reach));
  const double min_edge = min_radius / reach;
  double cells_total = 1;
  for (int k = 0; k < 3; ++k) {
    const double L = box.hi[k] - box.lo[k];
    if (!(L > 0) || !std::isfinite(L))
      throw Error(std::string("CellGrid: the box is empty or not finite on axis ") + kAxisName[k]);
    // Largest n with L/n >= min_edge up to kEdgeTolerance: a length that is a whole number of
    // edges up to round-off (0.3 / 0.1 = 2.9999999999999996) keeps that count.
    double nd = std::floor(L / min_edge * (1 + kEdgeTolerance));
    if (nd > 1e9) nd = 1e9;
    int n = std::max(1, static_cast<int>(nd));
    while (n > 1 && L / n < min_edge * (1 - kEdgeTolerance)) --n;
    if (box.periodic[k] && n < 2 * reach + 1)
      throw Error(std::string("CellGrid: periodic axis ") + kAxisName[k] + " of length " +
                  std::to_string(L) + " holds " + std::to_string(n) +
                  " cell(s) of edge >= " + std::to_string(min_edge) + "; a periodic axis needs at least " +
                  std::to_string(2 * reach + 1) + " (make the period at least " +
                  (reach == 1 ? std::string("3 kernel supports") : std::string("2.5 kernel supports")) + ")");
    length_[k] = L;
    cells_world_[k] = n;
    edge_[k] = L / n;
    inv_edge_[k] = n / L;
    cells_total *= n;
  }
  if (cells_total > static_cast<double>(kOutside - 1))
    throw Error("CellGrid: " + std::to_string(cells_total) +
                " cells exceed the 2^32 - 2 limit; use a smaller box or a larger cell edge");
  num_cells_ = static_cast<std::size_t>(cells_total);
  min_edge_ = std::min({edge_[0], edge_[1], edge_[2]});
  max_radius_ = std::max(reach * min_edge_, min_radius);

  // Slowest grid axis: the world axis with most cells (ties: the later axis).
  int slow = 2;
  for (int k = 1; k >= 0; --k)
    if (cells_world_[k] > cells_world_[slow]) slow = k;
  int g = 0;
  for (int k = 0; k < 3; ++k)
    if (k != slow) axis_[g++] = k;
  axis_[2] = slow;
  for (int gi = 0; gi < 3; ++gi) n_[gi] = cells_world_[axis_[gi]];

  // `reach` layers per slab, so that a slab's half stencil reaches the next slab only (a
  // thinner last slab is merged into the one before: on a periodic g2 the stencil would
  // otherwise jump over it into slab 0); an even slab count on a periodic g2 (the last slab's
  // stencil wraps to slab 0, which must then be in the other phase).
  const int n2 = n_[2];
  for (int l = 0; l < n2; l += reach) slab_layers_.push_back(l);
  if (slab_layers_.size() > 1 && n2 - slab_layers_.back() < reach) slab_layers_.pop_back();
  slab_layers_.push_back(n2);
  const std::size_t slabs = slab_layers_.size() - 1;
  if (periodic_g(2) && slabs % 2 == 1) slab_layers_.erase(slab_layers_.end() - 2);
}

CellGrid::Index CellGrid::cell_of(const Vec3& x) const {
  std::array<int, 3> ic{};
  for (int k = 0; k < 3; ++k) {
    const double lo = box_.lo[k], hi = box_.hi[k];
    const double v = x[k];
    if (box_.periodic[k] ? !(v >= lo && v < hi) : !(v >= lo && v <= hi)) return kOutside;
    // Rounding may put a point just below hi into cell n: clamp.
    ic[k] = std::min(static_cast<int>((v - lo) * inv_edge_[k]), cells_world_[k] - 1);
  }
  return static_cast<Index>(linear(ic[axis_[0]], ic[axis_[1]], ic[axis_[2]]));
}

void CellGrid::build(std::span<const Vec3> pos, std::span<const std::uint64_t> id) {
  if (pos.size() != id.size())
    throw Error("CellGrid::build: " + std::to_string(pos.size()) + " positions but " +
                std::to_string(id.size()) + " ids");
  if (pos.size() >= static_cast<std::size_t>(kOutside))
    throw Error("CellGrid::build: 2^32 - 1 particles or more in one grid");
  const auto N = static_cast<std::ptrdiff_t>(pos.size());
  cell_.resize(pos.size());

  // 1. Cell of each particle (independent per particle: parallel).
  bool unwrapped = false;
#pragma omp parallel for schedule(static) reduction(|| : unwrapped)
  for (std::ptrdiff_t i = 0; i < N; ++i) {
    const Vec3& x = pos[i];
    Index c = cell_of(x);
    if (c == kOutside && x.allFinite()) {
      // Outside is a caller's policy only on non-periodic axes; a finite position outside a
      // periodic axis means wrap_periodic was not called.
      for (int k = 0; k < 3; ++k)
        if (box_.periodic[k] && !(x[k] >= box_.lo[k] && x[k] < box_.hi[k])) unwrapped = true;
    }
    cell_[i] = c;
  }
  if (unwrapped)
    throw Error("CellGrid::build: a position lies outside a periodic axis of the box; call "
                "wrap_periodic before build");

  // 2. Counting sort: histogram, exclusive prefix sum, stable scatter (serial: O(N), a small
  // part of a step; the final order is canonical whatever the scatter order).
  cell_start_.assign(num_cells_ + 1, 0);
  outside_.clear();
  for (std::ptrdiff_t i = 0; i < N; ++i) {
    if (cell_[i] == kOutside)
      outside_.push_back(static_cast<std::size_t>(i));
    else
      ++cell_start_[cell_[i] + 1];
  }
  for (std::size_t c = 0; c < num_cells_; ++c) cell_start_[c + 1] += cell_start_[c];
  cursor_.assign(cell_start_.begin(), cell_start_.end() - 1);
  order_.resize(cell_start_.back());
  for (std::ptrdiff_t i = 0; i < N; ++i) {
    const Index c = cell_[i];
    if (c != kOutside) order_[cursor_[c]++] = static_cast<std::size_t>(i);
  }

  // 3. Within each cell, by id. The previous step's storage was canonical, so each cell is
  // nearly sorted already (only particles that changed cell are out of place): insertion sort,
  // stable, close to linear. Cells are independent: parallel.
  const auto ncells = static_cast<std::ptrdiff_t>(num_cells_);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t c = 0; c < ncells; ++c) {
    const std::size_t b = cell_start_[c], e = cell_start_[c + 1];
    for (std::size_t k = b + 1; k < e; ++k) {
      const std::size_t p = order_[k];
      const std::uint64_t key = id[p];
      std::size_t m = k;
      while (m > b && id[order_[m - 1]] > key) {
        order_[m] = order_[m - 1];
        --m;
      }
      order_[m] = p;
    }
  }
}

std::size_t wrap_periodic(const CellGrid& grid, std::span<Vec3> pos) {
  const Box& box = grid.box();
  std::size_t changed = 0;
  for (int k = 0; k < 3; ++k) {
    if (!box.periodic[k]) continue;
    const double lo = box.lo[k], hi = box.hi[k], L = grid.length(k);
    for (Vec3& x : pos) {
      double v = x[k];
      if ((v >= lo && v < hi) || !std::isfinite(v)) continue;
      double t = v - lo;
      t -= L * std::floor(t / L);
      v = lo + t;
      // lo + t may round up to hi (t just below L) or below lo (t a tiny negative): both are
      // the point lo within round-off of the period.
      if (!(v >= lo && v < hi)) v = lo;
      x[k] = v;
      ++changed;
    }
  }
  return changed;
}

SortResult sort_particles(CellGrid& grid, ParticleSet& ps, bool remove_outside) {
  SortResult r;
  r.wrapped = wrap_periodic(grid, ps.position);
  grid.build(ps.position, ps.id);
  for (std::size_t i : grid.outside()) r.outside_ids.push_back(ps.id[i]);
  if (r.outside_ids.empty() || remove_outside) {
    ps.permute(grid.order());
    r.permuted = true;
  }
  return r;
}

}  // namespace sphworks::spatial
