// sph-post check-walls: every fluid particle of the given files must be on the fluid side of
// every body of the surface set (docs/post.md).
#include "commands.hpp"

#include "sphworks/core/error.hpp"
#include "sphworks/io/particle_file.hpp"
#include "sphworks/io/surface_file.hpp"
#include "sphworks/post/wall_crossing.hpp"

#include <filesystem>
#include <iostream>
#include <memory>

namespace sphworks::post_app {
namespace {
namespace fs = std::filesystem;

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

struct CheckWallsOptions {
  std::string surfaces;
  std::vector<std::string> files;
  double tolerance = 0;
};

}  // namespace

Command add_check_walls(CLI::App& app) {
  auto options = std::make_shared<CheckWallsOptions>();
  auto* walls = app.add_subcommand("check-walls", "wall-crossing check of particle files");
  walls->add_option("--surfaces", options->surfaces, "the run's surface set (surfaces.h5)")
      ->required();
  walls->add_option("particles", options->files, "particle files (fluid.h5, snapshots)")
      ->required();
  walls->add_option("--tolerance", options->tolerance,
                    "ignore penetrations no deeper than M metres (default 0)");
  return {walls, [options](Log& log) {
            return check_walls(options->surfaces, options->files, options->tolerance, log);
          }};
}

}  // namespace sphworks::post_app
