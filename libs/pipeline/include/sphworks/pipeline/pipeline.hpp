#pragma once
// sph-run's engine (docs/sph-run.md): the four stages of one case and variant in their run
// folder — particles (sph-mesh2particles), walls (sph-wall), solve (sph-solve, under mpiexec
// for more than one rank), post (sph-post) — each skipped when nothing it read changed since
// it last succeeded, the solver resumed from its checkpoint when it was interrupted, and a
// manifest.json that says what ran.
#include "sphworks/core/log.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace sphworks::pipeline {

/// The stages in order.
const std::vector<std::string>& stage_names();

struct Request {
  std::filesystem::path case_file;
  std::string variant;
  std::vector<std::string> sets;  ///< --set KEY=VALUE, in order
  int np = 1;                     ///< MPI ranks of the solver
  std::filesystem::path run_dir;  ///< empty: io::default_run_dir
  std::string force_from;         ///< a stage name: run it and every later one; "" none
  bool dry_run = false;           ///< print what would run, run nothing
  bool quiet = false;             ///< the stages' output to their logs only
  std::string command;            ///< the sph-run command line, for the manifest
  /// Where sph-run is: the stages are beside it (an install's bin/) or in the build tree's
  /// sibling folders (build/apps/sph-run/ -> build/apps/sph-solve/sph-solve).
  std::filesystem::path bin_dir;
  std::vector<std::string> mpiexec;  ///< the MPI launcher and its options ("-n N" is added)
};

struct StageOutcome {
  std::string name, action;  ///< action: ran, resumed, skipped (dry run: would run, ...)
  int exit_code = 0;
  double seconds = 0.0;
};

struct Result {
  std::filesystem::path run_dir;
  std::vector<StageOutcome> stages;
  int exit_code = 0;  ///< 0, or the failed stage's code, or 128 + signal when interrupted
};

/// Runs the pipeline. InputError for a bad case or request (before anything runs); a failing
/// stage ends the run with its exit code, recorded in the manifest.
Result run_pipeline(const Request& request, Log& log);

}  // namespace sphworks::pipeline
