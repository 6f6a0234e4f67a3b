// sph-post check-walls: every fluid particle of the given files must be on the fluid side of
// every body of the surface set; on a run folder (--run) also the fluid count of every snapshot
// against the first plus what the solver counted in and out (docs/post.md).
#include "commands.hpp"

#include "sphworks/core/error.hpp"
#include "sphworks/io/particle_file.hpp"
#include "sphworks/io/surface_file.hpp"
#include "sphworks/post/fluid_balance.hpp"
#include "sphworks/post/run_folder.hpp"
#include "sphworks/post/wall_crossing.hpp"

#include <filesystem>
#include <iostream>
#include <memory>

namespace sphworks::post_app {
namespace {
namespace fs = std::filesystem;
using post::FluidBalance;

int check_walls(const std::string& surfaces_file, const std::vector<std::string>& files,
                double tolerance, const FluidBalance* balance, Log& log) {
  if (!(tolerance >= 0))
    throw InputError("sph-post check-walls: --tolerance must be a non-negative length in m");
  for (const auto& f : std::vector<std::string>{surfaces_file} )
    if (!fs::exists(f))
      throw InputError(input_message(f, "", "not found", "give the run's surfaces.h5 (from sph-mesh2particles)"));
  const auto surfaces = io::read_surface_file(surfaces_file);
  post::CrossingOptions options;
  options.tolerance = tolerance;
  std::size_t total = 0, failed_files = 0, count_failures = 0;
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
    bool failed = !report.clean();
    std::string count_line;
    if (balance && balance->enabled()) {
      const post::CountCheck c = balance->check(file, f);
      count_line = ", " + c.summary();
      if (!c.ok()) {
        std::cout << f << ": t = " << file.meta.time << " s: " << c.summary() << "\n";
        ++count_failures;
        failed = true;
      }
    }
    failed_files += failed ? 1 : 0;
    log.info(f, ": ", report.checked, " fluid particles, ", report.crossings.size(), " crossings",
             count_line);
  }
  if (total > 0 || count_failures > 0) {
    std::cerr << "check failed: " << total << " wall crossings"
              << (count_failures > 0
                      ? " and " + std::to_string(count_failures) + " fluid counts off the balance"
                      : std::string())
              << " in " << failed_files << " of " << files.size()
              << (files.size() == 1 ? " file\n" : " files\n");
    return post::kExitCheckFailed;
  }
  log.info("no wall crossings in ", files.size(), files.size() == 1 ? " file" : " files",
           balance && balance->enabled() ? ", every fluid count on the balance" : "");
  return kExitOk;
}

struct CheckWallsOptions {
  std::string surfaces;
  std::vector<std::string> files;
  double tolerance = 0;
  std::string run_dir;
  post::SnapshotSelection selection;
};

int check_run(CheckWallsOptions o, Log& log) {
  if (o.run_dir.empty()) {
    if (o.surfaces.empty() || o.files.empty())
      throw InputError("sph-post check-walls: give --run RUN_DIR, or --surfaces FILE and the "
                       "particle files");
    return check_walls(o.surfaces, o.files, o.tolerance, nullptr, log);
  }
  if (!o.files.empty())
    throw InputError("sph-post check-walls: --run takes the run's snapshots; give particle "
                     "files without --run");
  const fs::path run = o.run_dir;
  if (o.surfaces.empty()) o.surfaces = (run / "surfaces.h5").string();
  const auto all = post::list_snapshots(run);
  for (const auto& e : post::select_snapshots(all, o.selection)) o.files.push_back(e.path.string());
  const FluidBalance balance(run, all.front().path);
  if (!balance.enabled())
    log.info(run.string(), "/out/mass.csv is absent (a run before open boundaries): the fluid "
             "counts are not checked");
  return check_walls(o.surfaces, o.files, o.tolerance, &balance, log);
}

}  // namespace

Command add_check_walls(CLI::App& app) {
  auto options = std::make_shared<CheckWallsOptions>();
  auto* walls = app.add_subcommand("check-walls", "wall-crossing check of particle files");
  walls->add_option("--run", options->run_dir,
                    "a run folder: its snapshots (out/snap_*.h5), with the fluid count check "
                    "against out/mass.csv, and its surfaces.h5");
  walls->add_option("--surfaces", options->surfaces,
                    "the run's surface set (surfaces.h5; default RUN/surfaces.h5 with --run)");
  walls->add_option("particles", options->files, "particle files (fluid.h5, snapshots)");
  walls->add_option("--tolerance", options->tolerance,
                    "ignore penetrations no deeper than M metres (default 0)");
  add_selection_options(walls, options->selection);
  return {walls, [options](Log& log) { return check_run(*options, log); }};
}

}  // namespace sphworks::post_app
