#pragma once
// Spatial domain decomposition of the global cell grid (design §3 `parallel`; docs/parallel.md
// "Decomposition"): each rank owns one box of whole cells of spatial::CellGrid, in GLOBAL cell
// coordinates per world axis x, y, z.
//
// Terms.
//   cell        integer coordinates (i, j, k) on world axes x, y, z, 0 <= c_k < cells(k).
//   layer       the cells of a box with one coordinate on an axis: a box of n_k cells along
//               axis k has n_k layers normal to k.
//   work        an integer the caller models per cell (particles, pairs, ...): the
//               decomposition only sums it. Integers make every sum exact, so the boxes do
//               not depend on how the items are spread over the ranks, nor on their order.
//   cut tree    weighted recursive coordinate bisection: a box of q ranks is cut by one cell
//               plane into a lower part for its first floor(q/2) ranks and an upper part for
//               the other ceil(q/2); each part is cut again until every box holds one rank.
//
// Rules of a cut (bisect):
//   axis   the longest allowed axis of the box (most layers; ties: the later of x, y, z), only
//          among the axes with cut_allowed[k] (periodic axes are never cut).
//   plane  minimises max(W_lower / q_lower, W_upper / q_upper) over the planes whose two parts
//          can each still be cut into their ranks (see fits()); ties: the lowest plane. When
//          the box holds no work at all, the cell count of each layer is its work.
//   fits   a box fits q ranks when q = 1, or when its proportional plane (the one nearest to
//          n q_lower / q, ties lowest) leaves two parts that fit q_lower and q_upper. A box
//          whose longest allowed axis has at least q layers always fits. (On every box of up
//          to 10 cells a side and 400 cells, an exhaustive search over all planes fits exactly
//          the same rank counts; the unit tests repeat that up to 5 cells a side.) Because
//          only planes that keep both parts fitting are candidates, the bisection never meets
//          a box it cannot cut: whether a rank count is possible depends on the grid alone,
//          never on the work.
#include <mpi.h>

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace sphworks::parallel {

/// A box of whole cells in global cell coordinates, per WORLD axis x, y, z: [lo, hi).
struct CellBox {
  std::array<int, 3> lo{}, hi{};
  bool contains(const std::array<int, 3>& c) const;
  /// Number of cells (0 when empty).
  std::int64_t cells() const;
  /// True when some axis has hi <= lo.
  bool empty() const;
  bool operator==(const CellBox&) const = default;
};

/// One rank's local item for the bisection: its global cell and its integer modelled work
/// (>= 0). Several items may name the same cell; their work adds up.
struct WorkItem {
  std::array<int, 3> cell;
  std::int64_t work;
};

class Decomposition {
 public:
  /// One node of the cut tree. Node 0 is the root (the whole grid, all ranks); nodes are
  /// stored level by level, lower child before upper child.
  struct Node {
    CellBox box;
    int first_rank = 0, end_rank = 1;  ///< the ranks [first_rank, end_rank) of this box
    int axis = -1;                     ///< world axis of the cut; -1 for a leaf (one rank)
    int plane = 0;                     ///< the cut: lower = c[axis] < plane, upper the rest
    int lower = -1, upper = -1;        ///< child node indices (-1 for a leaf)
    bool leaf() const { return axis < 0; }
    bool operator==(const Node&) const = default;
  };

  /// One box over the whole grid (1 rank). Throws sphworks::Error when some count is < 1.
  explicit Decomposition(std::array<int, 3> cells);

  /// Collective over comm: weighted recursive coordinate bisection of the grid into `parts`
  /// boxes (rules above; parts is the size of comm in the solver, any count in tests). The
  /// work of the items of all ranks of comm counts: one MPI_Allreduce of int64 per-layer
  /// histograms per level of the tree, all boxes of a level in one buffer. Deterministic: the
  /// same items, spread over any ranks in any order, give the same Decomposition on every rank.
  /// Throws sphworks::Error, with the same message on every rank, when cells or parts are < 1,
  /// when the grid does not fit `parts` ranks ("too many ranks ...; use at most N ranks"; no
  /// communication happens then), or when some rank holds an item outside the grid or with
  /// negative work. The summed work must fit in int64.
  static Decomposition bisect(MPI_Comm comm, std::array<int, 3> cells,
                              std::array<bool, 3> cut_allowed, int parts,
                              std::span<const WorkItem> local_items);

  int ranks() const { return static_cast<int>(boxes_.size()); }
  std::array<int, 3> cells() const { return cells_; }
  /// The box of a rank; throws sphworks::Error for a rank outside [0, ranks()).
  const CellBox& box(int rank) const;
  /// Rank whose box holds the cell; O(log P) through the cut tree. Throws sphworks::Error when
  /// the cell is outside the grid (wrap periodic coordinates first).
  int owner(const std::array<int, 3>& cell) const;
  /// The cut tree, for logs and docs: one line per cut, depth first, indented two spaces per
  /// level ("x = 17 (ranks 0-1 | 2-3)"); empty for one rank.
  std::string describe() const;
  std::span<const Node> tree() const { return nodes_; }
  /// Equal grids, boxes and tree.
  bool operator==(const Decomposition&) const = default;

 private:
  std::array<int, 3> cells_{};
  std::vector<CellBox> boxes_;  // per rank
  std::vector<Node> nodes_;
};

/// Whether a box of dims[k] cells per axis can be cut into `parts` boxes by the rules above
/// (a pure function of the grid: callers may check a rank count before any work is known).
bool fits(std::array<int, 3> dims, std::array<bool, 3> cut_allowed, int parts);
/// The largest count q <= limit with fits(dims, cut_allowed, q) (at least 1).
int max_parts(std::array<int, 3> dims, std::array<bool, 3> cut_allowed, int limit);

/// max over ranks / mean over ranks of `local_work` (collective; 1 when the mean is 0).
/// Throws sphworks::Error on every rank when some rank passes a negative work.
double work_imbalance(MPI_Comm comm, std::int64_t local_work);

}  // namespace sphworks::parallel
