#pragma once
// sph-post's commands. Each command lives in its own file: it adds its CLI11 subcommand with
// its options, and hands back what to run when that subcommand was given. main.cpp lists them.
#include "sphworks/core/log.hpp"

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

/// check-walls: the solver-independent wall-crossing check (cmd_check_walls.cpp).
Command add_check_walls(CLI::App& app);

}  // namespace sphworks::post_app
