// sph-post surface: the free surface (iso-surface phi_f = 0.5 of the fluid fraction) of every
// selected snapshot, as .vtp files and a .pvd series (docs/post.md "surface").
#include "commands.hpp"

#include "sphworks/core/error.hpp"
#include "sphworks/post/free_surface.hpp"
#include "sphworks/post/pressure_map.hpp"

#include <memory>

namespace sphworks::post_app {
namespace {

struct SurfaceArgs {
  std::string run_dir, out;
  post::SnapshotSelection selection;
  post::CaseOptions case_options;
  double spacing = 0;
  double level = 0.5;
};

int surface(const SurfaceArgs& a, Log& log) {
  // The run folder first: a wrong folder is named before anything about the case.
  post::list_snapshots(a.run_dir);
  const auto context = post::load_post_context(a.case_options, a.run_dir, log);
  post::SurfaceRunOptions o;
  o.selection = a.selection;
  o.kernel = context.interpolation.kernel;
  o.alpha = context.interpolation.alpha;
  o.spacing = a.spacing;
  o.level = a.level;
  o.out_dir = a.out;
  o.periodic = context.periodic;
  o.periodic_frame = context.domain_frame;
  if (o.periodic.any())
    log.info("surface: periodic along", o.periodic.axes[0] ? " x" : "",
             o.periodic.axes[1] ? " y" : "", o.periodic.axes[2] ? " z" : "",
             " (the case's domain.periodic): the surface continues across those faces");
  const auto files = post::write_surface_series(a.run_dir, o, log);
  log.info("surface: ", files.size() - 1, files.size() == 2 ? " surface" : " surfaces",
           " and ", files.back().string());
  return kExitOk;
}

}  // namespace

Command add_surface(CLI::App& app) {
  auto a = std::make_shared<SurfaceArgs>();
  auto* c = app.add_subcommand(
      "surface", "free surface (iso-surface of the fluid fraction) per snapshot (.vtp, .pvd)");
  c->add_option("run_dir", a->run_dir, "run folder (out/snap_*.h5; fluid.h5 for masses)")
      ->required();
  c->add_option("--out", a->out, "output folder (default RUN_DIR/post/surface)");
  add_selection_options(c, a->selection);
  c->add_option("--spacing", a->spacing, "grid spacing, m (default dr/2; dr/16 to the support)");
  c->add_option("--level", a->level, "iso-value of the fluid fraction (default 0.5)");
  add_case_options(c, a->case_options,
                   "case file: the solver's kernel and h (default: the recommended "
                   "preset's), and its periodic axes (the surface continues across them)",
                   "kernel");
  return {c, [a](Log& log) { return surface(*a, log); }};
}

}  // namespace sphworks::post_app
