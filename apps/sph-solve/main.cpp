// sph-solve: the particles of a run folder in, the time series of the flow out.
// Thin: parses the command line and calls libs/solver.
#include "sphworks/core/app_main.hpp"
#include "sphworks/core/error.hpp"
#include "sphworks/core/log.hpp"
#include "sphworks/core/version.hpp"
#include "sphworks/io/case_file.hpp"
#include "sphworks/io/parameters.hpp"
#include "sphworks/solver/mpi_session.hpp"
#include "sphworks/solver/run.hpp"

#include "command_line.hpp"

#include <CLI/CLI.hpp>

#include <cstdlib>
#include <csignal>
#include <filesystem>
#include <iostream>
#include <optional>

using namespace sphworks;
namespace fs = std::filesystem;

namespace {

// SIGTERM (a batch system's warning before its time limit, sph-run passing one on) and SIGINT
// (Ctrl-C): the first asks the run to stop after the step in progress with a checkpoint; a
// second one ends the process at once.
volatile std::sig_atomic_t g_stop_signal = 0;

extern "C" void request_stop(int sig) {
  if (g_stop_signal != 0) {
    std::signal(sig, SIG_DFL);
    std::raise(sig);
    return;
  }
  g_stop_signal = sig;
}

int run(int argc, char** argv) {
  CLI::App app{
      "sph-solve: WCSPH or ISPH time integration of the particles of a run folder.\n\n"
      "  sph-solve CASE.toml [--variant NAME] [--set KEY=VALUE ...] [--run-dir DIR]\n"
      "            [--restart | --overwrite] [--until-step N]\n\n"
      "Reads DIR/fluid.h5 and DIR/walls.h5 (sph-mesh2particles, sph-wall; DIR defaults to\n"
      "runs/<case>/<variant>) and writes DIR/out/: snap_NNNNNN.h5 snapshots, particles.xmf\n"
      "(open it in ParaView), probes.csv, forces.csv and checkpoint.h5. The scheme and its\n"
      "options are the [solver] keys of the case (see --help-case); --set solver.t_end=2\n"
      "changes one. Exit codes: 0 success, 2 bad usage or input, 1 runtime failure (a guard:\n"
      "NaN, a particle through a wall, a collapsing time step; the last good state is then in\n"
      "DIR/out/checkpoint.h5).",
      "sph-solve"};
  std::string case_file, variant, run_dir, record;
  std::vector<std::string> sets;
  bool restart = false, overwrite = false, help_case = false;
  std::int64_t until_step = 0;
  app.add_option("case", case_file, "case file (TOML)");
  app.add_option("--variant", variant, "named variant of the case");
  app.add_option("--set", sets, "override a case key, e.g. --set solver.t_end=0.5")->take_all();
  app.add_option("--run-dir", run_dir, "run folder (default: runs/<case>/<variant>)");
  app.add_flag("--restart", restart, "resume from DIR/out/checkpoint.h5");
  app.add_flag("--overwrite", overwrite, "replace the output of an earlier run in DIR/out");
  app.add_option("--until-step", until_step, "stop after this step (total count), then checkpoint")
      ->check(CLI::NonNegativeNumber);
  app.add_flag("--help-case", help_case, "print every case-file key and exit");
  apps::add_record_option(app, record);
  apps::CommonFlags common;
  apps::add_common_flags(app, common);
  if (const auto done = apps::parse_command_line(app, argc, argv)) return *done;
  if (help_case) {
    std::cout << io::case_parameters().help_text();
    return kExitOk;
  }
  if (case_file.empty())
    throw InputError("sph-solve: no case file given; usage: sph-solve CASE.toml (see --help)");
  if (restart && overwrite)
    throw InputError("sph-solve: --restart continues a run and --overwrite replaces it: give one");
  // Across MPI ranks only rank 0 talks (the others' errors reach main's catch).
  int rank = 0, mpi_ready = 0;
  MPI_Initialized(&mpi_ready);
  if (mpi_ready) MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  Log log(std::cerr, rank != 0 ? LogLevel::Error : common.quiet ? LogLevel::Warn : LogLevel::Info);
  const auto config = io::CaseConfig::load(case_file, variant, sets);
  // ISPH's pressure solve (hypre) runs on an MPI communicator: one rank without mpiexec.
  std::optional<solver::MpiSession> mpi;
  if (config.string("solver.scheme") == "isph") mpi.emplace(&argc, &argv);
  const fs::path dir = apps::run_dir_of(config, variant, run_dir);
  log.info("sph-solve ", version(), ": ", config.file().string(),
           variant.empty() ? "" : " variant ", variant, " in ", dir.string());
  solver::RunOptions opt;
  opt.run_dir = dir;
  opt.restart = restart;
  opt.overwrite = overwrite;
  opt.until_step = until_step;
  opt.stop_signal = &g_stop_signal;
  std::signal(SIGTERM, request_stop);
  std::signal(SIGINT, request_stop);
  const auto r = solver::run_solver(config, opt, log);
  log.info("done: step ", r.last_step, ", t = ", r.time, " s; ", r.steps, " steps in ",
           format_duration(r.wall_seconds), ", ", r.particle_steps_per_second,
           " particle-steps/s; ", r.snapshots, " snapshots; ", r.deleted_open,
           " fluid particles left through open faces; ", r.constrained,
           " wall-constraint corrections");
  if (r.peak_memory_bytes > 0)
    log.info("peak memory of the run ", r.peak_memory_bytes / 1048576.0, " MiB = ",
             r.peak_memory_bytes / static_cast<double>(r.particles), " bytes per particle");
  if (r.stopped_by_signal != 0) {
    log.warn("stopped by signal ", r.stopped_by_signal, " at step ", r.last_step, ", t = ", r.time,
             " s before t_end; continue with --restart (", (dir / "out/checkpoint.h5").string(),
             ")");
    return 128 + r.stopped_by_signal;
  }
  if (!record.empty() && rank == 0) io::write_key_record(config, record);
  return kExitOk;
}

// Started by an MPI launcher (mpiexec sets OMPI_COMM_WORLD_SIZE, srun and other PMIx/PMI
// launchers PMIX_RANK or PMI_RANK): MPI from the start, so that every rank joins the run.
// Without one, sph-solve starts MPI only for ISPH (a singleton).
bool under_mpi_launcher() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK"})
    if (std::getenv(v) != nullptr) return true;
  return false;
}

}  // namespace

int main(int argc, char** argv) {
  std::optional<solver::MpiSession> mpi;
  if (under_mpi_launcher()) {
    try {
      mpi.emplace(&argc, &argv);
    } catch (const std::exception& e) {
      std::cerr << "error: " << e.what() << "\n";
      return kExitRuntime;
    }
  }
  if (!mpi || mpi->size() == 1) return run_guarded([&] { return run(argc, argv); });
  // Several ranks: an error all ranks agreed on is printed once, by rank 0, and every rank
  // exits with its code; an error on some ranks only stops the whole job (MPI_Abort), with
  // the message of the rank that had it, instead of leaving the others waiting.
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    const int code = dynamic_cast<const InputError*>(&e) ? kExitInput : kExitRuntime;
    if (dynamic_cast<const CollectiveFailure*>(&e)) {
      if (mpi->rank() == 0) std::cerr << "error: " << e.what() << "\n";
      return code;
    }
    std::cerr << "error: " << e.what() << " [rank " << mpi->rank() << " of " << mpi->size()
              << "; stopping all ranks]\n";
    std::cerr.flush();
    MPI_Abort(MPI_COMM_WORLD, code);
    return code;
  }
}
