#pragma once
// sph-solve across MPI ranks (docs/parallel.md): what the schemes and the run loop ask of the
// decomposition. A run on one process has no Distribution (a null pointer): the schemes then
// run their serial code, unchanged. Under `mpiexec -n N` (N > 1) each rank holds one.
//
//   the grid      the global cell grid of the run (its box reduced over all ranks) and this
//                 rank's window of it (parallel::Halo)
//   exchange()    each step, in the schemes' prepare(): migration, ghosts, canonical order
//   refresh()     between the stages of a step: ghosts get their owners' current values
//   balance       every kBalanceEvery steps the modelled work per rank is compared; when the
//                 slowest rank's exceeds the mean by more than kRebalanceAbove the boxes are
//                 cut again (weighted recursive bisection) and the particles migrate
//   agree()       a step's guards on every rank: an error on one stops all with its message
//   reductions    max, min and sums over ranks
#include "sphworks/core/particle_set.hpp"
#include "sphworks/parallel/halo.hpp"
#include "sphworks/solver/state.hpp"
#include "sphworks/spatial/cell_grid.hpp"

#include <mpi.h>

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace sphworks {
class Log;
}

namespace sphworks::solver {

struct Settings;

/// Balance bookkeeping of a run (logged; the 4-rank test reads it).
struct BalanceStats {
  int rebalances = 0;
  double last_imbalance = 1;          ///< modelled max/mean at the last check
  double worst_after_rebalance = 0;   ///< max over rebalances of max/mean right after it
  std::int64_t first_rebalance_step = -1;
};

class Distribution {
 public:
  /// Steps between two balance checks, and the imbalance (max/mean modelled work) that
  /// triggers a rebalance.
  static constexpr int kBalanceEvery = 10;
  static constexpr double kRebalanceAbove = 1.10;

  /// Collective. `initial`: this rank's part of the initial particles (any part). The grid's
  /// box is the serial run's (design: grid_box), reduced over ranks; the first decomposition
  /// is cut with a kind-weighted count (fluid counts 8 boundary particles).
  Distribution(MPI_Comm comm, const Settings& settings, const SimState& initial);

  MPI_Comm comm() const { return halo_.comm(); }
  int rank() const { return halo_.rank(); }
  int size() const { return halo_.size(); }
  const spatial::Box& global_box() const { return global_box_; }

  /// The schemes' sort: particles outside the box are a GuardFailure (as sort_or_fail), then
  /// Halo::exchange with the Verlet arrays of `st` when present (on every rank alike), the
  /// balance check every kBalanceEvery steps (logged on rank 0 to set_log's log).
  void exchange(SimState& st);
  void set_log(Log* log) { log_ = log; }
  spatial::CellGrid& grid() { return halo_.grid(); }
  const spatial::CellGrid& grid() const { return halo_.grid(); }
  const std::vector<std::uint8_t>& ghost() const { return halo_.ghost(); }
  bool is_ghost(std::size_t i) const { return holds_ghosts_ && halo_.ghost()[i] != 0; }
  template <class T>
  void refresh(std::vector<T>& v) {
    halo_.refresh(v);
  }
  /// Removes the ghosts from the storage (and from the Verlet arrays), keeping the owned
  /// particles' order, except those at the ascending indices `also_remove` (open faces).
  void drop_ghosts(SimState& st, const std::vector<std::size_t>& also_remove,
                   std::vector<std::size_t>& keep);
  /// The indices of the owned particles among the `n` of the storage (all of them between
  /// steps, when the rank holds no ghost), ascending: the rows of the files.
  std::vector<std::size_t> owned_rows(std::size_t n) const;
  /// Whether the storage holds ghosts now (from exchange() to drop_ghosts()).
  bool holds_ghosts() const { return holds_ghosts_; }
  /// The cut tree (one line per cut) and the boxes, for the log.
  std::string describe() const;
  /// The owner of the probe point p (clamped into the grid).
  bool owns_point(const Vec3& p) const { return halo_.owner_of(p) == rank(); }

  double max(double x) const;
  double min(double x) const;
  std::int64_t sum(std::int64_t x) const;
  void sum(std::vector<double>& v) const;  ///< in place, element-wise
  bool any(bool x) const;

  /// Runs f on every rank; if it threw on any rank, every rank throws the error of the lowest
  /// such rank (same type: GuardFailure, InputError or Error) with that rank's message.
  void agree(const std::function<void()>& f) const;

  const parallel::HaloStats& halo_stats() const { return halo_.stats(); }
  const BalanceStats& balance_stats() const { return balance_; }
  /// Modelled work of this rank's cells (docs/parallel.md "Work model"), after exchange().
  std::int64_t local_work() const { return local_work_; }

 private:
  void model_work(const ParticleSet& ps);  // local_work_, items_ from the window's cell counts
  Log* log_ = nullptr;
  bool holds_ghosts_ = false;

  spatial::Box global_box_;
  parallel::Halo halo_;
  std::vector<parallel::WorkItem> items_;
  std::int64_t local_work_ = 0;
  BalanceStats balance_;
  std::array<bool, 3> cut_allowed_{};
};

}  // namespace sphworks::solver
