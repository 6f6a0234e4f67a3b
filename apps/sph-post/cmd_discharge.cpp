// sph-post discharge: the flow rate through sections, per snapshot, as CSV (docs/post.md).
#include "commands.hpp"

#include "sphworks/core/error.hpp"
#include "sphworks/io/case_file.hpp"
#include "sphworks/post/discharge.hpp"

#include <memory>

namespace sphworks::post_app {
namespace {

struct DischargeArgs {
  std::string run_dir, out;
  std::vector<std::string> sections, polygons;
  double spacing = 0.25;
  post::SnapshotSelection selection;
  post::CaseOptions case_options;
};

int discharge(const DischargeArgs& a, Log& log) {
  const auto context = post::load_post_context(a.case_options, a.run_dir, log);
  post::DischargeOptions opt;
  opt.selection = a.selection;
  opt.out_dir = a.out;
  opt.interpolation = context.interpolation;
  opt.spacing_dr = a.spacing;
  if (!a.sections.empty() || a.polygons.empty()) {
    if (!context.config) {
      if (!a.sections.empty())
        throw InputError("sph-post discharge: --section needs the case that declares it; give "
                         "--case CASE.toml, or the section itself with --polygon");
      throw InputError("sph-post discharge: no section; give --case CASE.toml with "
                       "[post.section.NAME] tables, or --polygon \"x,y,z; x,y,z; ...\"");
    }
    const auto all = post::sections_from_case(*context.config);
    if (a.sections.empty()) {
      opt.sections = all;
    } else {
      for (const auto& name : a.sections) {
        bool found = false;
        for (const auto& s : all)
          if (s.name == name) {
            opt.sections.push_back(s);
            found = true;
          }
        if (!found) {
          std::string known;
          for (const auto& s : all) known += (known.empty() ? "" : ", ") + s.name;
          throw InputError(input_message(context.config->file().string(),
                                         "post.section." + name,
                                         "no such section (the case has: " +
                                             (known.empty() ? std::string("none") : known) + ")",
                                         "add [post.section." + name +
                                             "] polygon = \"x,y,z; ...\" or name one of them"));
        }
      }
    }
  }
  for (std::size_t i = 0; i < a.polygons.size(); ++i) {
    const std::string name = a.polygons.size() == 1 ? "polygon" : "polygon" + std::to_string(i + 1);
    opt.sections.push_back({name, post::parse_points(a.polygons[i], "--polygon")});
  }
  post::discharge(a.run_dir, opt, log);
  return kExitOk;
}

}  // namespace

Command add_discharge(CLI::App& app) {
  auto a = std::make_shared<DischargeArgs>();
  auto* c = app.add_subcommand("discharge", "flow rate through sections (.csv)");
  c->add_option("run_dir", a->run_dir, "run folder (out/snap_*.h5)")->required();
  c->add_option("--section", a->sections,
                "a [post.section.NAME] of the case (repeatable; default: all of them)");
  c->add_option("--polygon", a->polygons,
                "a section given here: \"x,y,z; x,y,z; ...\", absolute coordinates, normal by "
                "the right-hand rule (repeatable)");
  c->add_option("--spacing", a->spacing, "cell side on the section, in dr (default 0.25, <= 0.5)");
  c->add_option("--out", a->out, "output folder (default RUN_DIR/post)");
  add_selection_options(c, a->selection);
  add_case_options(c, a->case_options,
                   "case file: its sections, the solver's kernel and h",
                   "interpolation kernel");
  return {c, [a](Log& log) { return discharge(*a, log); }};
}

}  // namespace sphworks::post_app
