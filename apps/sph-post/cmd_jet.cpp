// sph-post jet: the jet leaving a lip and its landing zone, per snapshot (docs/post.md).
#include "commands.hpp"

#include "sphworks/core/error.hpp"
#include "sphworks/io/case_file.hpp"
#include "sphworks/post/discharge.hpp"
#include "sphworks/post/jet.hpp"

#include <memory>

namespace sphworks::post_app {
namespace {

struct JetArgs {
  std::string run_dir, out, lip, point, direction, terrain;
  double bin = 0, band = 0;  // 0: the case's, else the defaults
  post::SnapshotSelection selection;
  post::CaseOptions case_options;
};

int jet(const JetArgs& a, Log& log) {
  post::CaseOptions case_options = a.case_options;
  case_options.interpolates = false;  // the jet bins particles, it interpolates nothing
  const auto context = post::load_post_context(case_options, a.run_dir, log);
  post::JetOptions opt;
  opt.selection = a.selection;
  opt.out_dir = a.out;
  if (context.config) opt.gravity = context.config->vec3("fluid.gravity");
  if (!a.lip.empty()) {
    if (!context.config)
      throw InputError("sph-post jet: --lip needs the case that declares it; give --case "
                       "CASE.toml, or the lip itself with --point and --direction");
    if (!a.point.empty())
      throw InputError("sph-post jet: give the lip by --lip NAME or by --point/--direction, "
                       "not both");
    opt.lip = post::lip_from_case(*context.config, a.lip);
  } else {
    if (a.point.empty() || a.direction.empty())
      throw InputError("sph-post jet: no lip; give --lip NAME with --case CASE.toml, or "
                       "--point \"x,y,z\" and --direction \"dx,dy,dz\"");
    opt.lip.name = "lip";
    opt.lip.points = post::parse_points(a.point, "--point", 1);
    const auto d = post::parse_points(a.direction, "--direction", 1);
    if (d.size() != 1) throw InputError("--direction: give one vector \"dx,dy,dz\"");
    opt.lip.direction = d.front();
  }
  if (!a.terrain.empty()) opt.lip.terrain = a.terrain;
  if (a.bin != 0) opt.lip.bin_dr = a.bin;
  if (a.band != 0) opt.lip.band_dr = a.band;
  if (!(opt.lip.bin_dr > 0) || !(opt.lip.band_dr > 0))
    throw InputError("sph-post jet: --bin and --band must be positive (multiples of dr)");
  const auto r = post::jet(a.run_dir, opt, log);
  log.info("jet '", opt.lip.name, "' over ", r.snapshots, " snapshots: ", r.files.size(),
           " files");
  return kExitOk;
}

}  // namespace

Command add_jet(CLI::App& app) {
  auto a = std::make_shared<JetArgs>();
  auto* c = app.add_subcommand("jet", "jet centreline and landing zone (.csv, .vtp)");
  c->add_option("run_dir", a->run_dir, "run folder (surfaces.h5, out/snap_*.h5)")->required();
  c->add_option("--lip", a->lip, "a [post.jet.NAME] of the case");
  c->add_option("--point", a->point,
                "the lip given here: \"x,y,z\" or a polyline \"x,y,z; x,y,z; ...\", absolute");
  c->add_option("--direction", a->direction, "launch direction \"dx,dy,dz\" (with --point)");
  c->add_option("--terrain", a->terrain,
                "body of surfaces.h5 the jet lands on (default: the one with fluid side up)");
  c->add_option("--bin", a->bin, "centreline bin length, in dr (default 2)");
  c->add_option("--band", a->band, "landing band above the terrain, in dr (default 3)");
  c->add_option("--out", a->out, "output folder (default RUN_DIR/post)");
  add_selection_options(c, a->selection);
  add_case_options(c, a->case_options, "case file: its lips and gravity");
  return {c, [a](Log& log) { return jet(*a, log); }};
}

}  // namespace sphworks::post_app
