// sph-post pressure-map: the wall pressure of each body on its (refined) surface mesh, per
// snapshot, and its extremes over the selected snapshots (docs/post.md).
#include "commands.hpp"

#include "sphworks/core/error.hpp"
#include "sphworks/post/pressure_map.hpp"

#include <memory>

namespace sphworks::post_app {
namespace {

struct PressureMapArgs {
  std::string run_dir, out;
  post::SnapshotSelection selection;
  post::CaseOptions case_options;
};

int pressure_map(const PressureMapArgs& a, Log& log) {
  const auto context = post::load_post_context(a.case_options, a.run_dir, log);
  post::PressureMapOptions opt;
  opt.selection = a.selection;
  opt.out_dir = a.out;
  opt.interpolation = context.interpolation;
  const auto r = post::pressure_maps(a.run_dir, opt, log);
  log.info("pressure maps of ", r.bodies.size(), r.bodies.size() == 1 ? " body" : " bodies",
           " over ", r.snapshots, r.snapshots == 1 ? " snapshot" : " snapshots", ": ",
           r.files.size(), " files");
  return kExitOk;
}

}  // namespace

Command add_pressure_map(CLI::App& app) {
  auto a = std::make_shared<PressureMapArgs>();
  auto* c = app.add_subcommand("pressure-map", "wall pressure on the surface meshes (.vtp)");
  c->add_option("run_dir", a->run_dir, "run folder (surfaces.h5, walls.h5, out/snap_*.h5)")
      ->required();
  c->add_option("--out", a->out, "output folder (default RUN_DIR/post)");
  add_selection_options(c, a->selection);
  add_case_options(c, a->case_options,
                   "case file: the solver's kernel and h (default: the recommended preset's)",
                   "interpolation kernel");
  return {c, [a](Log& log) { return pressure_map(*a, log); }};
}

}  // namespace sphworks::post_app
