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
      "sph-post: turns a run's particle files into what an engineer reads (docs/post.md).\n\n"
      "  sph-post check-walls --surfaces surfaces.h5 PARTICLES.h5...   wall-crossing check\n"
      "  sph-post surface RUN        free surface (fluid fraction 0.5) per snapshot, .vtp + .pvd\n"
      "  sph-post pressure-map RUN   wall pressure on each body's surface, p_max/p_min over time\n"
      "  sph-post discharge RUN      flow rate through a section, CSV\n"
      "  sph-post jet RUN            a spillway jet: centreline, landing zone, throw distance\n"
      "  sph-post plot RUN           PNG plots of probes and forces (against reference data)\n\n"
      "RUN is the run folder (holding out/snap_*.h5); --from/--to/--every pick snapshots.\n"
      "sph-post COMMAND --help lists a command's options.\n"
      "Exit codes: 0 done, 3 check failed (wall crossings), 2 bad usage or input, 1 runtime "
      "failure.",
      "sph-post"};
  apps::CommonFlags common;
  apps::add_common_flags(app, common);
  app.require_subcommand(0, 1);
  app.fallthrough();  // --quiet and --version also after the command name
  const std::vector<post_app::Command> commands{
      post_app::add_check_walls(app),
      post_app::add_plot(app),
      post_app::add_pressure_map(app),
      post_app::add_discharge(app),
      post_app::add_jet(app),
      post_app::add_surface(app),
      post_app::add_summary(app),
  };
  if (const auto done = apps::parse_command_line(app, argc, argv)) return *done;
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
