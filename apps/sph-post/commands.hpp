#pragma once
// sph-post's commands. Each command lives in its own file: it adds its CLI11 subcommand with
// its options, and hands back what to run when that subcommand was given. main.cpp lists them.
#include "sphworks/core/log.hpp"
#include "sphworks/post/pressure_map.hpp"
#include "sphworks/post/run_folder.hpp"

#include <CLI/CLI.hpp>

#include <functional>
#include <string>
#include <vector>

namespace sphworks::post_app {

struct Command {
  CLI::App* subcommand = nullptr;
  /// Runs the command after parsing; returns the exit code.
  std::function<int(Log&)> run;
};

/// --from/--to/--every on a command that works on a run folder's snapshots.
inline void add_selection_options(CLI::App* command, post::SnapshotSelection& selection) {
  command->add_option("--from", selection.from, "first snapshot time to use, s (default: first)");
  command->add_option("--to", selection.to, "last snapshot time to use, s (default: last)");
  command->add_option("--every", selection.every,
                      "use every N-th snapshot of the range (default 1)");
}

/// --case/--variant/--set on a command that reads the case; with `kernel_help` (non-null) also
/// --kernel/--alpha for the interpolation kernel ("interpolation kernel", "kernel").
inline void add_case_options(CLI::App* command, post::CaseOptions& o, const std::string& case_help,
                             const char* kernel_help = nullptr) {
  command->add_option("--case", o.case_file, case_help);
  command->add_option("--variant", o.variant, "variant of the case");
  command->add_option("--set", o.sets, "override a case key (KEY=VALUE)")->take_all();
  if (!kernel_help) return;
  command->add_option("--kernel", o.kernel, std::string(kernel_help) + ": quartic, cubic, wendland");
  command->add_option("--alpha", o.alpha, std::string(kernel_help) + " h = ALPHA dr");
}

/// check-walls: the solver-independent wall-crossing check (cmd_check_walls.cpp).
Command add_check_walls(CLI::App& app);
/// plot: PNG plots of probes and forces against reference data (cmd_plot.cpp).
Command add_plot(CLI::App& app);
/// pressure-map, discharge, jet: maps and series of a run folder (cmd_<name>.cpp).
Command add_pressure_map(CLI::App& app);
Command add_discharge(CLI::App& app);
/// summary: one row of a run's key results (cmd_summary.cpp).
Command add_summary(CLI::App& app);
Command add_jet(CLI::App& app);
/// surface: the free surface of each snapshot, .vtp + .pvd (cmd_surface.cpp).
Command add_surface(CLI::App& app);

}  // namespace sphworks::post_app
