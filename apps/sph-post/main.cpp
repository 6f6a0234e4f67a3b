// sph-post: particle files in, what an engineer reads out. Thin: the commands, one per file
// (commands.hpp), parse their options and call libs/post.
#include "sphworks/core/app_main.hpp"
#include "sphworks/core/error.hpp"
#include "sphworks/core/log.hpp"
#include "sphworks/core/version.hpp"

#include "command_line.hpp"
#include "commands.hpp"

#include <CLI/CLI.hpp>

#include <iostream>
#include <vector>

using namespace sphworks;

namespace {

int run(int argc, char** argv) {
  CLI::App app{
      "sph-post: turns particle files into what an engineer reads.\n\n"
      "  sph-post check-walls --surfaces surfaces.h5 PARTICLES.h5... [--tolerance M]\n\n"
      "check-walls: every fluid particle must be on the fluid side of every body of the\n"
      "surface set; prints one line per crossing (id, time, place, body, depth).\n"
      "Exit codes: 0 clean, 3 check failed (crossings), 2 bad usage or input, 1 runtime failure.",
      "sph-post"};
  apps::CommonFlags common;
  apps::add_common_flags(app, common);
  app.require_subcommand(0, 1);
  app.fallthrough();  // --quiet and --version also after the command name
  const std::vector<post_app::Command> commands{
      post_app::add_check_walls(app),
  };
  if (const auto done = apps::parse_command_line(app, common, argc, argv)) return *done;
  Log log(std::cerr, common.quiet ? LogLevel::Warn : LogLevel::Info);
  for (const auto& command : commands)
    if (*command.subcommand) {
      log.info("sph-post ", version(), ": ", command.subcommand->get_name());
      return command.run(log);
    }
  throw InputError("sph-post: no command given; usage: sph-post COMMAND ... (see --help)");
}

}  // namespace

int main(int argc, char** argv) {
  return run_guarded([&] { return run(argc, argv); });
}
