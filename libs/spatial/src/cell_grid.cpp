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
  global_cells_ = cells_world_;
}

CellGrid CellGrid::window(const std::array<int, 3>& lo, const std::array<int, 3>& hi) const {
  CellGrid w = *this;
  for (int k = 0; k < 3; ++k) {
    const int g = cells_world_[k];
    const bool whole = lo[k] == 0 && hi[k] == g;
    // A periodic axis cut by the decomposition: the window runs on past the grid's ends into
    // the periodic images (cells -n..2n), and is not periodic itself.
    const bool extend = box_.periodic[k] && !whole;
    const bool inside = extend ? lo[k] >= -g && lo[k] < hi[k] && hi[k] <= 2 * g && hi[k] - lo[k] <= 2 * g
                               : lo[k] >= 0 && lo[k] < hi[k] && hi[k] <= g;
    if (!inside)
      throw Error(std::string("CellGrid::window: cells [") + std::to_string(lo[k]) + ", " +
                  std::to_string(hi[k]) + ") on axis " + kAxisName[k] +
                  " are empty or outside the grid's " + std::to_string(g));
    if (extended_[k] && !whole)
      throw Error(std::string("CellGrid::window: a window of a window cut on the periodic axis ") +
                  kAxisName[k]);
    if (extend) {
      w.box_.periodic[k] = false;
      w.extended_[k] = true;
    }
    w.offset_[k] = offset_[k] + lo[k];
    w.cells_world_[k] = hi[k] - lo[k];
  }
  w.global_cells_ = global_cells_;
  w.any_extended_ = w.extended_[0] || w.extended_[1] || w.extended_[2];
  for (int gi = 0; gi < 3; ++gi) w.n_[gi] = w.cells_world_[axis_[gi]];
  w.num_cells_ = static_cast<std::size_t>(w.n_[0]) * w.n_[1] * w.n_[2];
  // This grid's slab boundaries inside the window, shifted to the window; the first slab keeps
  // the phase it has here.
  const int a2 = axis_[2], o2 = lo[a2], e2 = hi[a2];
  w.slab_layers_.assign(1, 0);
  int first = 0;
  for (std::size_t s = 1; s + 1 < slab_layers_.size(); ++s) {
    const int b = slab_layers_[s];
    if (b <= o2) first = static_cast<int>(s);
    else if (b < e2) w.slab_layers_.push_back(b - o2);
  }
  w.slab_layers_.push_back(e2 - o2);
  w.first_slab_phase_ = (first_slab_phase_ + first) % 2;
  w.cell_.clear();
  w.cell_start_.clear();
  w.cursor_.clear();
  w.order_.clear();
  w.outside_.clear();
  return w;
}

bool CellGrid::global_cell(const Vec3& x, std::array<int, 3>& cell) const {
  for (int k = 0; k < 3; ++k) {
    const double lo = box_.lo[k], hi = box_.hi[k];
    const double v = x[k];
    if (box_.periodic[k] ? !(v >= lo && v < hi) : !(v >= lo && v <= hi)) return false;
    cell[k] = std::min(static_cast<int>((v - lo) * inv_edge_[k]), global_cells_[k] - 1);
  }
  return true;
}

CellGrid::Index CellGrid::cell_of(const Vec3& x) const {
  if (any_extended_) return cell_of_extended(x);
  std::array<int, 3> ic{};
  for (int k = 0; k < 3; ++k) {
    const double lo = box_.lo[k], hi = box_.hi[k];
    const double v = x[k];
    if (box_.periodic[k] ? !(v >= lo && v < hi) : !(v >= lo && v <= hi)) return kOutside;
    // Rounding may put a point just below hi into cell n: clamp. A window: the cell of the
    // whole grid, less the offset.
    ic[k] = std::min(static_cast<int>((v - lo) * inv_edge_[k]), global_cells_[k] - 1) - offset_[k];
    if (ic[k] < 0 || ic[k] >= cells_world_[k]) return kOutside;
  }
  return static_cast<Index>(linear(ic[axis_[0]], ic[axis_[1]], ic[axis_[2]]));
}

CellGrid::Index CellGrid::cell_of_extended(const Vec3& x) const {
  std::array<int, 3> ic{};
  for (int k = 0; k < 3; ++k) {
    const double v = x[k];
    if (!std::isfinite(v)) return kOutside;
    if (!extended_[k]) {
      const double lo = box_.lo[k], hi = box_.hi[k];
      if (box_.periodic[k] ? !(v >= lo && v < hi) : !(v >= lo && v <= hi)) return kOutside;
      ic[k] = std::min(static_cast<int>((v - lo) * inv_edge_[k]), global_cells_[k] - 1) - offset_[k];
    } else {
      // Unwrapped coordinates of a periodic image: any finite position has a cell (floor);
      // inside the box the whole grid's cell (with its clamp), so that owners agree.
      const double lo = box_.lo[k], hi = box_.hi[k];
      const double t =
          (v >= lo && v < hi
               ? std::min(std::floor((v - lo) * inv_edge_[k]), double(global_cells_[k] - 1))
               : std::floor((v - lo) * inv_edge_[k])) -
          offset_[k];
      if (!(t >= 0 && t < cells_world_[k])) return kOutside;
      ic[k] = static_cast<int>(t);
    }
    if (ic[k] < 0 || ic[k] >= cells_world_[k]) return kOutside;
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

SortResult sort_particles(CellGrid& grid, ParticleSet& ps, bool remove_outside,
                          std::span<double> scratch) {
  SortResult r;
  r.wrapped = wrap_periodic(grid, ps.position);
  grid.build(ps.position, ps.id);
  for (std::size_t i : grid.outside()) r.outside_ids.push_back(ps.id[i]);
  if (r.outside_ids.empty() || remove_outside) {
    ps.permute(grid.order(), scratch);
    r.permuted = true;
  }
  return r;
}

}  // namespace sphworks::spatial
