// sph-post: particle files in, what an engineer reads out. First command: check-walls, the
// solver-independent wall-crossing check. Thin: parses the command line and calls libs.
#include "sphworks/core/app_main.hpp"
#include "sphworks/core/error.hpp"
#include "sphworks/core/log.hpp"
#include "sphworks/core/version.hpp"
#include "sphworks/io/particle_file.hpp"
#include "sphworks/io/surface_file.hpp"
#include "sphworks/post/wall_crossing.hpp"

#include "command_line.hpp"

#include <CLI/CLI.hpp>

#include <filesystem>
#include <iostream>

using namespace sphworks;
namespace fs = std::filesystem;

namespace {

int check_walls(const std::string& surfaces_file, const std::vector<std::string>& files,
                double tolerance, Log& log) {
  if (!(tolerance >= 0))
    throw InputError("sph-post check-walls: --tolerance must be a non-negative length in m");
  for (const auto& f : std::vector<std::string>{surfaces_file} )
    if (!fs::exists(f))
      throw InputError(input_message(f, "", "not found", "give the run's surfaces.h5 (from sph-mesh2particles)"));
  const auto surfaces = io::read_surface_file(surfaces_file);
  post::CrossingOptions options;
  options.tolerance = tolerance;
  std::size_t total = 0, failed_files = 0;
  for (const auto& f : files) {
    if (!fs::exists(f))
      throw InputError(input_message(f, "", "not found", "give existing particle files (fluid.h5, snap_*.h5)"));
    auto file = io::read_particle_file(f);
    // Both files store positions relative to their own local origin: bring the particles
    // into the surfaces' frame.
    const Vec3 shift = file.meta.local_origin - surfaces.local_origin;
    if (shift.squaredNorm() > 0)
      for (auto& x : file.particles.position) x += shift;
    const auto report = post::check_wall_crossings(surfaces, file.particles, options);
    for (const auto& c : report.crossings)
      std::cout << f << ": " << post::crossing_line(c, file.meta.time) << "\n";
    total += report.crossings.size();
    failed_files += report.clean() ? 0 : 1;
    log.info(f, ": ", report.checked, " fluid particles, ", report.crossings.size(), " crossings");
  }
  if (total > 0) {
    std::cerr << "check failed: " << total << " wall crossings in " << failed_files << " of "
              << files.size() << (files.size() == 1 ? " file\n" : " files\n");
    return post::kExitCheckFailed;
  }
  log.info("no wall crossings in ", files.size(), files.size() == 1 ? " file" : " files");
  return kExitOk;
}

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
  auto* walls = app.add_subcommand("check-walls", "wall-crossing check of particle files");
  std::string surfaces;
  std::vector<std::string> files;
  double tolerance = 0;
  walls->add_option("--surfaces", surfaces, "the run's surface set (surfaces.h5)")->required();
  walls->add_option("particles", files, "particle files (fluid.h5, snapshots)")->required();
  walls->add_option("--tolerance", tolerance,
                    "ignore penetrations no deeper than M metres (default 0)");
  if (const auto done = apps::parse_command_line(app, common, argc, argv)) return *done;
  Log log(std::cerr, common.quiet ? LogLevel::Warn : LogLevel::Info);
  if (!*walls) throw InputError("sph-post: no command given; usage: sph-post check-walls "
                                "--surfaces surfaces.h5 PARTICLES.h5... (see --help)");
  log.info("sph-post ", version(), ": check-walls");
  return check_walls(surfaces, files, tolerance, log);
}

}  // namespace

int main(int argc, char** argv) {
  return run_guarded([&] { return run(argc, argv); });
}
