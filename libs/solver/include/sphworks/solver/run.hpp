#pragma once
// A whole sph-solve run in a run folder (docs/user-guide.md "sph-solve"):
//
//   in   RUN/fluid.h5, RUN/walls.h5 (optional: none for a periodic box or a free droplet),
//        RUN/surfaces.h5 (optional: body names for forces.csv)
//   out  RUN/out/snap_NNNNNN.h5    one particle file per output time (output.fields)
//        RUN/out/particles.xmf     the series for ParaView (File > Open, XDMF reader)
//        RUN/out/probes.csv        probes, sampled every step (output.probe_interval)
//        RUN/out/forces.csv        force of the fluid on each body, N
//        RUN/out/checkpoint.h5     every output.checkpoint_every steps, at the end, and when a
//                                  guard stops the run: --restart resumes from it
//
// A fresh run refuses a folder that already holds a run (nothing written before is
// overwritten) unless asked to overwrite; --restart continues bit for bit (same threads).
#include "sphworks/solver/settings.hpp"

#include <cstdint>
#include <csignal>
#include <filesystem>

namespace sphworks {
class Log;
}
namespace sphworks::io {
class CaseConfig;
}

namespace sphworks::solver {

struct RunOptions {
  std::filesystem::path run_dir;
  bool restart = false;         ///< resume from RUN/out/checkpoint.h5
  bool overwrite = false;       ///< a fresh run may replace an existing RUN/out
  std::int64_t until_step = 0;  ///< stop after this step (total count); 0: run to t_end
  /// Set (non-zero, the signal's number) by a signal handler: the run stops after the step in
  /// progress, on every rank at the same step, and writes its checkpoint as at the end, so
  /// that --restart goes on exactly (a cluster's SIGTERM before its time limit, Ctrl-C).
  const volatile std::sig_atomic_t* stop_signal = nullptr;
};

struct RunSummary {
  std::int64_t steps = 0;        ///< steps taken by this invocation
  std::int64_t last_step = 0;    ///< step counter at the end
  double time = 0;               ///< s, physical time at the end
  double wall_seconds = 0;
  std::size_t particles = 0, fluid = 0;
  std::int64_t deleted_open = 0;
  std::int64_t constrained = 0;  ///< wall-constraint corrections, whole run
  double particle_steps_per_second = 0;
  int snapshots = 0;
  int stopped_by_signal = 0;     ///< the signal that stopped the run before t_end; 0: none
  /// Peak resident memory of the process above what it held before the run (libraries), i.e.
  /// the particles, the cell list, the work arrays and the file buffers; 0: unknown.
  double peak_memory_bytes = 0;
  // Across MPI ranks (docs/parallel.md); 1 rank: ranks = 1 and the rest 0.
  int ranks = 1;
  std::uint64_t migrated = 0;       ///< particles that changed owner, all ranks, whole run
  std::uint64_t fluid_ghosts = 0;   ///< sum over ranks of the most fluid ghosts a rank held
  std::uint64_t min_fluid_owned = 0;  ///< the fewest fluid particles a rank owned at the end
  int rebalances = 0;
  double worst_after_rebalance = 0;  ///< modelled max/mean work right after a rebalance
};

RunSummary run_solver(const io::CaseConfig& cfg, const RunOptions& options, Log& log);

}  // namespace sphworks::solver
