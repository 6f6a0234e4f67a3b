#pragma once
// Cell list of the neighbour search (design §3 `spatial`, §5 "a cell list rebuilt each step",
// §5b canonical order; docs/neighbours.md).
//
// Terms.
//   box        an axis-aligned box [lo, hi] with, per world axis, periodic or not; the period of a
//              periodic axis is the box length L on that axis.
//   cell edge  L_k / n_k on world axis k, with n_k the largest count whose edge is >= the
//              requested minimum edge (the interaction radius, i.e. the kernel support; up to
//              a relative round-off tolerance, see max_radius()). A
//              periodic axis needs n_k >= 3, so that the 27 cells around any cell are distinct
//              and a pair closer than the radius has exactly one periodic image in reach.
//   grid axes  the world axes reordered as g0 (fastest), g1, g2 (slowest): g2 is the world axis
//              with the most cells (ties: the later of x, y, z), g0 and g1 the two others in
//              x, y, z order. Linear cell index c = i0 + n0 (i1 + n1 i2). Putting the longest
//              axis slowest gives the parallel pair loop the most slabs (pair_loop.hpp).
//   canonical  particles sorted by (cell, then id) — unique when ids are unique, so the storage
//   order      order after a rebuild depends only on positions and ids, never on the previous
//              order or the thread count (design §5b).
//
// Use, each step:
//     wrap_periodic(grid, ps.position);          // periodic axes: positions back into the box
//     grid.build(ps.position, ps.id);            // cells, canonical order, CSR cell_start
//     if (!grid.outside().empty()) { ... }       // non-periodic axes: caller's policy (open/stop)
//     ps.permute(grid.order());                  // storage now cell-sorted (outside ones dropped)
// or sort_particles(grid, ps) for the whole sequence. After the permute, the particles of cell c
// are the storage range [cell_start()[c], cell_start()[c+1]).
#include "sphworks/core/particle_set.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace sphworks::spatial {

/// The domain box of a cell grid.
struct Box {
  Vec3 lo = Vec3::Zero();
  Vec3 hi = Vec3::Zero();
  std::array<bool, 3> periodic{false, false, false};  ///< per world axis x, y, z
};

class CellGrid {
 public:
  using Index = std::uint32_t;  ///< cell and particle indices inside the grid (< 2^32 - 1)

  /// The largest reach: how many cells the stencils span on each side of a cell.
  static constexpr int kMaxReach = 2;

  /// Builds the geometry of the grid for pair loops up to the radius `min_radius`. With
  /// `reach` = 1 the cells are at least min_radius wide and a stencil spans 3 x 3 x 3 cells;
  /// with reach 2 they are at least min_radius/2 wide and it spans 5 x 5 x 5: the candidates
  /// tested per particle fall from 27 to 15.6 radius^3 (docs/neighbours.md). Throws
  /// sphworks::Error if the box is empty or not finite, min_radius is not positive, reach is
  /// not 1 or 2, a periodic axis would hold fewer than 2 reach + 1 cells, or the cell count
  /// exceeds 2^32 - 2.
  CellGrid(const Box& box, double min_radius, int reach = 1);
  int reach() const { return reach_; }

  /// A window of this grid for one MPI rank (docs/parallel.md): the cells [lo, hi) in this
  /// grid's cell coordinates per world axis, with the same box, edges, grid axes and slabs. A
  /// window's cell_of() computes the cell as this grid does and subtracts the window's offset,
  /// its slabs are this grid's slabs cut to the window and keep their phase, so the pair loops
  /// visit the pairs of a particle whose whole stencil lies in the window in the same order as
  /// on this grid: the sums are bit-identical. A window that spans a periodic axis whole stays
  /// periodic there. One that cuts a periodic axis runs on into the periodic images (cells
  /// from -n to 2n on that axis, for ghosts at shifted positions) and is not periodic there:
  /// its particles are found in the cell of their stored position (no wrap), and the sums agree
  /// with the whole grid's to round-off only. Error when it is empty or outside those ranges.
  CellGrid window(const std::array<int, 3>& lo, const std::array<int, 3>& hi) const;
  /// First cell of the window in the grid it was cut from, per world axis (0 for a whole grid).
  int offset(int k) const { return offset_[k]; }
  /// Cells per world axis of the grid a window was cut from (cells(k) for a whole grid).
  int global_cells(int k) const { return global_cells_[k]; }
  /// The cell of x in the coordinates of the grid the window was cut from (world axes); false
  /// when x is outside the box or not finite (the same test as cell_of on the whole grid).
  bool global_cell(const Vec3& x, std::array<int, 3>& cell) const;

  const Box& box() const { return box_; }
  /// Period (box length) on world axis k.
  double length(int k) const { return length_[k]; }
  /// Cells on world axis k, and their edge.
  int cells(int k) const { return cells_world_[k]; }
  double edge(int k) const { return edge_[k]; }
  /// Smallest cell edge.
  double min_edge() const { return min_edge_; }
  /// The largest radius the pair loops accept: reach times the smallest edge, or the requested
  /// radius when round-off made an edge smaller than radius/reach by up to kEdgeTolerance
  /// (relative). With the radius equal to reach edges, a pair whose distance is within that
  /// tolerance of the radius may be missed: kernels and their derivatives vanish there (to
  /// ~1e-36 of their peak).
  double max_radius() const { return max_radius_; }
  static constexpr double kEdgeTolerance = 1e-12;
  std::size_t num_cells() const { return num_cells_; }

  /// World axis of grid axis g (g = 0 fastest, 2 slowest), cells along it, periodicity.
  int axis(int g) const { return axis_[g]; }
  int n(int g) const { return n_[g]; }
  bool periodic_g(int g) const { return box_.periodic[axis_[g]]; }
  /// Linear index of the cell with grid coordinates (i0, i1, i2).
  std::size_t linear(int i0, int i1, int i2) const {
    return static_cast<std::size_t>(i0) +
           static_cast<std::size_t>(n_[0]) * (static_cast<std::size_t>(i1) +
                                              static_cast<std::size_t>(n_[1]) * i2);
  }

  /// Cell of a position inside the box (x == hi on a non-periodic axis is in the last cell);
  /// kOutside when some coordinate is outside [lo, hi] on a non-periodic axis, outside
  /// [lo, hi) on a periodic one, or not finite.
  static constexpr Index kOutside = 0xffffffffu;
  Index cell_of(const Vec3& x) const;

  /// Sorts particles into cells. `pos` and `id` are the current storage (same length). Computes
  /// order() (new index i <- old index order()[i], canonical (cell, id) order, outside particles
  /// left out), outside() (old indices of particles outside the box on a non-periodic axis or
  /// with a non-finite position, ascending) and cell_start() (CSR over the permuted storage,
  /// size num_cells() + 1). Buffers are reused between calls: no allocation once sizes are
  /// stable. Throws sphworks::Error if a finite position lies outside a periodic axis (call
  /// wrap_periodic first) or there are 2^32 - 1 particles or more. Parallel (OpenMP) where it
  /// pays; the result does not depend on the thread count.
  void build(std::span<const Vec3> pos, std::span<const std::uint64_t> id);

  std::span<const std::size_t> order() const { return order_; }
  std::span<const std::size_t> outside() const { return outside_; }
  std::span<const Index> cell_start() const { return cell_start_; }
  /// Particles in the sorted storage (cell_start().back()).
  std::size_t num_sorted() const { return cell_start_.empty() ? 0 : cell_start_.back(); }

  /// Layer boundaries along grid axis 2 of the slabs of the parallel symmetric loop (size
  /// slabs+1, from 0 to n(2)). `reach` layers per slab (the last one takes the remainder);
  /// when g2 is periodic with an odd slab count the last two slabs are one, so the count is
  /// even (pair_loop.hpp explains why).
  std::span<const int> slab_layers() const { return slab_layers_; }
  /// Phase (0 even, 1 odd) of the first slab: 0 on a whole grid, the parity of the slab in the
  /// whole grid on a window.
  int first_slab_phase() const { return first_slab_phase_; }

 private:
  Box box_;
  std::array<double, 3> length_{}, edge_{}, inv_edge_{};
  std::array<int, 3> cells_world_{};
  std::array<int, 3> axis_{};  // grid axis -> world axis
  std::array<int, 3> n_{};     // cells along grid axes
  double min_edge_ = 0, max_radius_ = 0;
  int reach_ = 1;
  std::size_t num_cells_ = 0;
  std::vector<int> slab_layers_;
  int first_slab_phase_ = 0;
  std::array<bool, 3> extended_{false, false, false};  // a cut periodic axis (window only)
  bool any_extended_ = false;
  Index cell_of_extended(const Vec3& x) const;
  std::array<int, 3> offset_{0, 0, 0};
  std::array<int, 3> global_cells_{};

  // Buffers of build(), kept to avoid allocating each step.
  std::vector<Index> cell_;  // cell of each particle in the old storage
  std::vector<Index> cell_start_;
  std::vector<Index> cursor_;
  std::vector<std::size_t> order_;
  std::vector<std::size_t> outside_;
};

/// Wraps positions into [lo, hi) on the periodic axes (x <- lo + (x - lo) mod L). Positions
/// already inside are left bit-for-bit unchanged; non-finite ones are left alone (build()
/// reports them). Returns the number of coordinates changed (a particle wrapped on two axes
/// counts twice).
std::size_t wrap_periodic(const CellGrid& grid, std::span<Vec3> pos);

/// What sort_particles did.
struct SortResult {
  std::size_t wrapped = 0;                 ///< positions wrapped on periodic axes
  std::vector<std::uint64_t> outside_ids;  ///< ids of particles outside the box (ascending index)
  bool permuted = false;                   ///< storage is now cell-sorted
};

/// The whole rebuild on a particle set: wrap_periodic, build, then ps.permute(order). Particles
/// outside the box on a non-periodic axis are listed in outside_ids; with remove_outside (the
/// `open` face policy) they are deleted by the permute, otherwise (a `stop` policy, which wants
/// the last good state) the set is left unpermuted and the caller stops. Ghost bookkeeping: the
/// permuted set is all owned (ParticleSet::permute). `scratch`: the permute's work buffer, when
/// the caller has a spare array of at least ps.size() doubles (ParticleSet::permute).
SortResult sort_particles(CellGrid& grid, ParticleSet& ps, bool remove_outside,
                          std::span<double> scratch = {});

}  // namespace sphworks::spatial
