// sph-run: the pipeline of one case per design variant (docs/sph-run.md). Thin: the command
// line here, the work in sphworks::pipeline.
#include "sphworks/core/app_main.hpp"
#include "sphworks/core/error.hpp"
#include "sphworks/core/log.hpp"
#include "sphworks/io/case_file.hpp"
#include "sphworks/pipeline/pipeline.hpp"
#include "sphworks/pipeline/process.hpp"
#include "sphworks/pipeline/summary.hpp"
#include "sphworks/pipeline/sweep.hpp"

#include "command_line.hpp"

#include <CLI/CLI.hpp>

#include <filesystem>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using namespace sphworks;

namespace {

std::vector<std::string> split_words(const std::string& s) {
  std::istringstream in(s);
  std::vector<std::string> out;
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

int run(int argc, char** argv) {
  CLI::App app{
      "sph-run: the four stages of a case in its run folder - particles (sph-mesh2particles),\n"
      "walls (sph-wall), solve (sph-solve, under mpiexec with --np N > 1), post (sph-post).\n\n"
      "  sph-run CASE.toml [--variant NAME] [--set KEY=VALUE ...] [--np N]\n"
      "          [--sweep KEY=V1,V2,... ...] [--run-dir DIR] [--force STAGE] [--dry-run]\n\n"
      "Runs in runs/<case>/<variant>/ (a sweep: one sub-folder per combination, and\n"
      "summary.csv beside them) and writes manifest.json there: parameters, software, input\n"
      "hashes, each stage's commands, timings and exit status. A stage is skipped when nothing\n"
      "it read changed since it last succeeded; an interrupted solve resumes from its last\n"
      "checkpoint when the same command is run again. Stage logs: DIR/logs/<stage>.log.\n"
      "Exit codes: 0 success, 2 bad usage or input, 1 runtime failure, else a stage's code\n"
      "(128 + N when stopped by signal N).",
      "sph-run"};
  std::string case_file, variant, run_dir, force, mpiexec = SPHWORKS_MPIEXEC;
  std::vector<std::string> sets, sweeps;
  int np = 1;
  bool dry_run = false;
  app.add_option("case", case_file, "case file (TOML)")->required();
  app.add_option("--variant", variant, "named variant of the case ([variants.NAME])");
  app.add_option("--set", sets, "override a case key, e.g. --set solver.t_end=0.5")->take_all();
  app.add_option("--np", np, "MPI ranks of the solver (default 1: no mpiexec)")
      ->check(CLI::PositiveNumber);
  app.add_option("--sweep", sweeps,
                 "run every value: KEY=V1,V2,... (repeatable: every combination)")
      ->take_all();
  app.add_option("--run-dir", run_dir, "run folder (default: runs/<case>/<variant>)");
  app.add_option("--force", force, "run this stage and every later one, changed or not")
      ->check(CLI::IsMember({"particles", "walls", "solve", "post"}));
  app.add_flag("--dry-run", dry_run, "print what would run and why, run nothing");
  app.add_option("--mpiexec", mpiexec, "MPI launcher with its options (default: " +
                                           std::string(SPHWORKS_MPIEXEC) + ")");
  apps::CommonFlags common;
  apps::add_common_flags(app, common);
  if (const auto done = apps::parse_command_line(app, argc, argv)) return *done;
  Log log(std::cerr, common.quiet ? LogLevel::Warn : LogLevel::Info);

  pipeline::Request base;
  base.case_file = case_file;
  base.variant = variant;
  base.sets = sets;
  base.np = np;
  base.force_from = force;
  base.dry_run = dry_run;
  base.quiet = common.quiet;
  base.mpiexec = split_words(mpiexec);
  base.bin_dir = fs::canonical("/proc/self/exe").parent_path();
  std::vector<std::string> args(argv, argv + argc);
  base.command = pipeline::shell_join(args);

  const auto points = pipeline::expand_sweeps(sweeps);
  if (points.empty()) {
    base.run_dir = run_dir;
    const auto r = pipeline::run_pipeline(base, log);
    if (r.exit_code == 0 && !dry_run)
      log.info("sph-run: done; ", r.run_dir.string(), "/manifest.json says what ran");
    return r.exit_code;
  }
  // The sweep's folder: the variant's; each point below it.
  const fs::path sweep_dir =
      run_dir.empty() ? io::default_run_dir(io::CaseConfig::load(case_file, variant, sets), variant)
                      : fs::path(run_dir);
  std::vector<pipeline::Result> results;
  int failed = 0, code = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    pipeline::Request r = base;
    r.sets.insert(r.sets.end(), points[i].sets.begin(), points[i].sets.end());
    r.run_dir = sweep_dir / points[i].label;
    log.info("sph-run: sweep point ", i + 1, " of ", points.size(), ": ", points[i].label);
    results.push_back(pipeline::run_pipeline(r, log));
    if (results.back().exit_code != 0) {
      ++failed;
      code = results.back().exit_code;
      if (pipeline::interrupted()) break;
    }
  }
  if (!dry_run) {
    pipeline::write_sweep_summary(sweep_dir / "summary.csv", points, results);
    // An interrupt stops the sweep: the points after it were not run (not succeeded).
    const std::size_t not_run = points.size() - results.size();
    const std::string skipped =
        not_run ? ", " + std::to_string(not_run) + " not run (interrupted)" : "";
    log.info("sph-run: ", results.size() - static_cast<std::size_t>(failed), " of ", points.size(),
             " runs succeeded", skipped, "; table: ", (sweep_dir / "summary.csv").string());
    std::string why;
    if (pipeline::plot_sweep_summary(sweep_dir / "summary.csv", sweep_dir / "summary.png", points,
                                     why))
      log.info("sph-run: picture: ", (sweep_dir / "summary.png").string());
    else
      log.info("sph-run: no picture of the sweep: ", why);
  }
  return failed ? code : kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  return run_guarded([&] { return run(argc, argv); });
}
