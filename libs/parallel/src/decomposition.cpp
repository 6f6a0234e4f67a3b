// Weighted recursive coordinate bisection of the global cell grid, and its owner lookup
// (decomposition.hpp states the rules).
#include "sphworks/parallel/decomposition.hpp"

#include "sphworks/core/error.hpp"

#include <algorithm>
#include <climits>
#include <cstddef>
#include <string>

namespace sphworks::parallel {

namespace {

constexpr const char* kAxisName[3] = {"x", "y", "z"};

// Costs are fractions W / q with W up to 2^63 and q up to 2^31: comparing two of them by cross
// multiplication needs 94 bits.
__extension__ using Int128 = __int128;

using Dims = std::array<int, 3>;

std::string dims_text(const Dims& d) {
  return std::to_string(d[0]) + " x " + std::to_string(d[1]) + " x " + std::to_string(d[2]);
}

std::string cell_text(const Dims& c) {
  return "(" + std::to_string(c[0]) + ", " + std::to_string(c[1]) + ", " + std::to_string(c[2]) +
         ")";
}

std::string ranks_text(int first, int end) {
  return end - first == 1 ? std::to_string(first)
                          : std::to_string(first) + "-" + std::to_string(end - 1);
}

Dims box_dims(const CellBox& b) {
  return {b.hi[0] - b.lo[0], b.hi[1] - b.lo[1], b.hi[2] - b.lo[2]};
}

// The cut axis of a box: the allowed axis with the most layers, ties to the later axis; -1 when
// no axis is allowed.
int cut_axis(const Dims& d, const std::array<bool, 3>& allowed) {
  int best = -1;
  for (int k = 0; k < 3; ++k)
    if (allowed[k] && (best < 0 || d[k] >= d[best])) best = k;
  return best;
}

// The plane (layers in the lower part, 1..n-1) nearest to n q_lower / q, ties to the lower one.
int proportional_layers(int n, int q_lower, int q) {
  const std::int64_t num = std::int64_t(n) * q_lower;  // target = num / q
  const std::int64_t below = num / q;
  const std::int64_t p = (num - below * q) <= ((below + 1) * q - num) ? below : below + 1;
  return static_cast<int>(std::clamp<std::int64_t>(p, 1, n - 1));
}

void check_cells(const Dims& cells, const char* who) {
  for (int k = 0; k < 3; ++k)
    if (cells[k] < 1)
      throw Error(std::string(who) + ": the grid needs at least one cell per axis, got " +
                  dims_text(cells));
}

std::string allowed_text(const std::array<bool, 3>& allowed) {
  std::string s;
  for (int k = 0; k < 3; ++k)
    if (allowed[k]) s += std::string(s.empty() ? "" : ", ") + kAxisName[k];
  return s.empty() ? "no axis" : s;
}

// All ranks found bad items (outside the grid, or negative work): `bad_total` of them over
// comm. The lowest rank holding one tells the others its first, so the message is the same
// everywhere.
[[noreturn]] void throw_bad_items(MPI_Comm comm, const Dims& cells,
                                  std::span<const WorkItem> items, std::int64_t bad_total) {
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  const auto bad = [&](const WorkItem& it) {
    for (int k = 0; k < 3; ++k)
      if (it.cell[k] < 0 || it.cell[k] >= cells[k]) return true;
    return it.work < 0;
  };
  std::int64_t example[4] = {0, 0, 0, 0};
  int mine = INT_MAX;
  for (const WorkItem& it : items)
    if (bad(it)) {
      mine = rank;
      example[0] = it.cell[0], example[1] = it.cell[1], example[2] = it.cell[2];
      example[3] = it.work;
      break;
    }
  int root = INT_MAX;
  MPI_Allreduce(&mine, &root, 1, MPI_INT, MPI_MIN, comm);
  MPI_Bcast(example, 4, MPI_INT64_T, root, comm);
  throw Error("Decomposition::bisect: " + std::to_string(bad_total) +
              " work item(s) outside the grid of " + dims_text(cells) +
              " cells or with negative work, e.g. cell (" + std::to_string(example[0]) + ", " +
              std::to_string(example[1]) + ", " + std::to_string(example[2]) + ") with work " +
              std::to_string(example[3]) + " on rank " + std::to_string(root) +
              "; items must lie in the grid (wrap periodic axes) and have work >= 0");
}

}  // namespace

bool CellBox::contains(const std::array<int, 3>& c) const {
  for (int k = 0; k < 3; ++k)
    if (c[k] < lo[k] || c[k] >= hi[k]) return false;
  return true;
}

std::int64_t CellBox::cells() const {
  if (empty()) return 0;
  return std::int64_t(hi[0] - lo[0]) * (hi[1] - lo[1]) * (hi[2] - lo[2]);
}

bool CellBox::empty() const {
  for (int k = 0; k < 3; ++k)
    if (hi[k] <= lo[k]) return true;
  return false;
}

bool fits(std::array<int, 3> dims, std::array<bool, 3> cut_allowed, int parts) {
  if (parts <= 1) return parts == 1;
  const int a = cut_axis(dims, cut_allowed);
  if (a < 0 || dims[a] < 2) return false;
  // At least q layers on the cut axis: the proportional plane gives each part at least its
  // ranks' count of layers on that axis, which stays a lower bound of its longest axis.
  if (dims[a] >= parts) return true;
  std::int64_t allowed_cells = 1;
  for (int k = 0; k < 3; ++k)
    if (cut_allowed[k]) allowed_cells *= dims[k];
  if (allowed_cells < parts) return false;  // each box needs a cell of its own
  const int q_lower = parts / 2;
  const int p = proportional_layers(dims[a], q_lower, parts);
  Dims lower = dims, upper = dims;
  lower[a] = p;
  upper[a] = dims[a] - p;
  return fits(lower, cut_allowed, q_lower) && fits(upper, cut_allowed, parts - q_lower);
}

int max_parts(std::array<int, 3> dims, std::array<bool, 3> cut_allowed, int limit) {
  std::int64_t allowed_cells = 1;
  for (int k = 0; k < 3; ++k)
    if (cut_allowed[k]) allowed_cells *= std::max(dims[k], 1);
  int q = static_cast<int>(std::min<std::int64_t>(limit, allowed_cells));
  while (q > 1 && !fits(dims, cut_allowed, q)) --q;
  return std::max(q, 1);
}

Decomposition::Decomposition(std::array<int, 3> cells) : cells_(cells) {
  check_cells(cells, "Decomposition");
  Node root;
  root.box.hi = cells;
  nodes_.push_back(root);
  boxes_.push_back(root.box);
}

Decomposition Decomposition::bisect(MPI_Comm comm, std::array<int, 3> cells,
                                    std::array<bool, 3> cut_allowed, int parts,
                                    std::span<const WorkItem> local_items) {
  check_cells(cells, "Decomposition::bisect");
  if (parts < 1)
    throw Error("Decomposition::bisect: the part count must be at least 1, got " +
                std::to_string(parts));
  // A pure function of the arguments every rank shares: every rank throws alike, before any
  // collective call.
  if (!fits(cells, cut_allowed, parts))
    throw Error("Decomposition::bisect: too many ranks (" + std::to_string(parts) +
                ") for a grid of " + dims_text(cells) + " cells cut along " +
                allowed_text(cut_allowed) + "; use at most " +
                std::to_string(max_parts(cells, cut_allowed, parts - 1)) + " ranks");

  Decomposition d(cells);
  d.boxes_.assign(static_cast<std::size_t>(parts), CellBox{});
  d.nodes_[0].end_rank = parts;

  // Each item's current node; items move down the tree with their cell.
  std::vector<int> item_node(local_items.size(), 0);
  std::vector<int> level;  // nodes cut at this level (two ranks or more)
  if (parts > 1) level.push_back(0);
  std::vector<int> slot;    // per node: its index in `level`, or -1
  std::vector<std::size_t> offset;  // per entry of level: start of its histogram in `buffer`
  std::vector<int> axis;            // per entry of level
  std::vector<std::int64_t> buffer;
  bool first = true;
  do {
    // Layout: [bad-item count (first level only)] then one histogram per box of the level,
    // one entry per layer along its cut axis.
    offset.assign(level.size(), 0);
    axis.assign(level.size(), -1);
    std::size_t size = first ? 1 : 0;
    slot.assign(d.nodes_.size(), -1);
    for (std::size_t e = 0; e < level.size(); ++e) {
      const Node& node = d.nodes_[level[e]];
      slot[level[e]] = static_cast<int>(e);
      axis[e] = cut_axis(box_dims(node.box), cut_allowed);
      offset[e] = size;
      size += static_cast<std::size_t>(node.box.hi[axis[e]] - node.box.lo[axis[e]]);
    }
    buffer.assign(size, 0);
    for (std::size_t i = 0; i < local_items.size(); ++i) {
      const WorkItem& it = local_items[i];
      if (first) {
        bool bad = it.work < 0;
        for (int k = 0; k < 3; ++k) bad = bad || it.cell[k] < 0 || it.cell[k] >= cells[k];
        if (bad) {
          ++buffer[0];
          item_node[i] = -1;  // left out from here on
          continue;
        }
      }
      if (item_node[i] < 0) continue;
      const int e = slot[item_node[i]];
      if (e < 0) continue;  // in a leaf
      const int a = axis[e];
      buffer[offset[e] + static_cast<std::size_t>(it.cell[a] - d.nodes_[level[e]].box.lo[a])] +=
          it.work;
    }
    // Integer sums: the result is the same for any spread of the items over the ranks.
    MPI_Allreduce(MPI_IN_PLACE, buffer.data(), static_cast<int>(buffer.size()), MPI_INT64_T,
                  MPI_SUM, comm);
    if (first && buffer[0] > 0) throw_bad_items(comm, cells, local_items, buffer[0]);
    first = false;

    std::vector<int> next;
    for (std::size_t e = 0; e < level.size(); ++e) {
      const int id = level[e];
      const Node node = d.nodes_[id];  // copy: push_back below may reallocate
      const int a = axis[e];
      const int n = node.box.hi[a] - node.box.lo[a];
      const int q = node.end_rank - node.first_rank;
      const int q_lower = q / 2, q_upper = q - q_lower;
      std::int64_t* h = buffer.data() + offset[e];
      std::int64_t total = 0;
      for (int j = 0; j < n; ++j) total += h[j];
      if (total == 0) {  // no work: split by cell count (every layer has the same)
        const std::int64_t layer_cells = node.box.cells() / n;
        for (int j = 0; j < n; ++j) h[j] = layer_cells;
        total = layer_cells * n;
      }
      // Scan the planes upwards; keep the first strictly cheaper one among those whose two
      // parts still fit their ranks. cost = max(W_l / q_l, W_u / q_u) as (num, den).
      const Dims dims = box_dims(node.box);
      int best = -1;
      std::int64_t best_num = 0, best_den = 1;
      std::int64_t below = 0;
      for (int p = 1; p < n; ++p) {
        below += h[p - 1];
        const std::int64_t above = total - below;
        const bool lower_heavier = Int128(below) * q_upper >= Int128(above) * q_lower;
        const std::int64_t num = lower_heavier ? below : above;
        const std::int64_t den = lower_heavier ? q_lower : q_upper;
        if (best >= 0 && Int128(num) * best_den >= Int128(best_num) * den) continue;
        Dims lower = dims, upper = dims;
        lower[a] = p;
        upper[a] = n - p;
        if (!fits(lower, cut_allowed, q_lower) || !fits(upper, cut_allowed, q_upper)) continue;
        best = p, best_num = num, best_den = den;
      }
      if (best < 0)  // cannot happen: fits(node) guarantees its proportional plane
        throw Error("Decomposition::bisect: internal error: no plane for a box of " +
                    dims_text(dims) + " cells and " + std::to_string(q) + " ranks");

      Node lo = node, up = node;
      lo.box.hi[a] = node.box.lo[a] + best;
      up.box.lo[a] = lo.box.hi[a];
      lo.end_rank = node.first_rank + q_lower;
      up.first_rank = lo.end_rank;
      Node& cut = d.nodes_[id];
      cut.axis = a;
      cut.plane = lo.box.hi[a];
      cut.lower = static_cast<int>(d.nodes_.size());
      cut.upper = cut.lower + 1;
      d.nodes_.push_back(lo);
      d.nodes_.push_back(up);
      for (int child = d.nodes_[id].lower; child <= d.nodes_[id].upper; ++child) {
        const Node& c = d.nodes_[child];
        if (c.end_rank - c.first_rank >= 2)
          next.push_back(child);
        else
          d.boxes_[c.first_rank] = c.box;
      }
    }
    // Items of the cut boxes go down to the child holding their cell.
    for (std::size_t i = 0; i < local_items.size(); ++i) {
      const int id = item_node[i];
      if (id < 0 || id >= static_cast<int>(slot.size()) || slot[id] < 0) continue;
      const Node& node = d.nodes_[id];
      item_node[i] = local_items[i].cell[node.axis] < node.plane ? node.lower : node.upper;
    }
    level.swap(next);
  } while (!level.empty());
  if (parts == 1) d.boxes_[0] = d.nodes_[0].box;
  return d;
}

const CellBox& Decomposition::box(int rank) const {
  if (rank < 0 || rank >= ranks())
    throw Error("Decomposition::box: rank " + std::to_string(rank) + " outside [0, " +
                std::to_string(ranks()) + ")");
  return boxes_[static_cast<std::size_t>(rank)];
}

int Decomposition::owner(const std::array<int, 3>& cell) const {
  if (!nodes_[0].box.contains(cell))
    throw Error("Decomposition::owner: cell " + cell_text(cell) + " outside the grid of " +
                dims_text(cells_) + " cells");
  int id = 0;
  while (!nodes_[id].leaf()) {
    const Node& n = nodes_[id];
    id = cell[n.axis] < n.plane ? n.lower : n.upper;
  }
  return nodes_[id].first_rank;
}

std::string Decomposition::describe() const {
  std::string out;
  // Depth first, lower part first; the tree is at most ~31 levels deep (floor/ceil halving).
  std::vector<std::pair<int, int>> stack{{0, 0}};  // (node, depth)
  while (!stack.empty()) {
    const auto [id, depth] = stack.back();
    stack.pop_back();
    const Node& n = nodes_[id];
    if (n.leaf()) continue;
    const Node& lo = nodes_[n.lower];
    const Node& up = nodes_[n.upper];
    out += std::string(2 * static_cast<std::size_t>(depth), ' ') + kAxisName[n.axis] + " = " +
           std::to_string(n.plane) + " (ranks " + ranks_text(lo.first_rank, lo.end_rank) +
           " | " + ranks_text(up.first_rank, up.end_rank) + ")\n";
    stack.push_back({n.upper, depth + 1});
    stack.push_back({n.lower, depth + 1});
  }
  return out;
}

double work_imbalance(MPI_Comm comm, std::int64_t local_work) {
  // max and -min in one reduction, then the sum.
  std::int64_t extremes[2] = {local_work, -local_work};
  MPI_Allreduce(MPI_IN_PLACE, extremes, 2, MPI_INT64_T, MPI_MAX, comm);
  std::int64_t sum = 0;
  MPI_Allreduce(&local_work, &sum, 1, MPI_INT64_T, MPI_SUM, comm);
  if (-extremes[1] < 0)
    throw Error("work_imbalance: negative work " + std::to_string(-extremes[1]) +
                " on some rank; the modelled work must be >= 0");
  int size = 1;
  MPI_Comm_size(comm, &size);
  if (sum == 0) return 1.0;
  const double mean = static_cast<double>(sum) / size;
  return static_cast<double>(extremes[0]) / mean;
}

}  // namespace sphworks::parallel
