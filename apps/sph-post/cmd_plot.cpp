// sph-post plot: PNG plots of a run's probes and forces, against the case's reference data
// when it names some (docs/post.md "plot").
#include "commands.hpp"

#include "sphworks/core/error.hpp"
#include "sphworks/io/case_file.hpp"
#include "sphworks/post/plot.hpp"

#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

namespace sphworks::post_app {
namespace {
namespace fs = std::filesystem;

struct PlotOptions {
  std::string run_dir, out_dir, case_file, variant, reference;
  std::vector<std::string> sets, columns;
  std::optional<double> filter_ms;
};

std::vector<std::string> split_list(const std::vector<std::string>& given) {
  // --reference-columns takes "H1=12,H2=11" or "H1=12 H2=11" (CLI11 splits on spaces).
  std::vector<std::string> out;
  for (const auto& g : given) {
    std::stringstream s(g);
    for (std::string e; std::getline(s, e, ',');)
      if (!e.empty()) out.push_back(e);
  }
  return out;
}

int plot(const PlotOptions& o, Log& log) {
  const fs::path run(o.run_dir);
  if (!fs::is_directory(run))
    throw InputError(input_message(o.run_dir, "", "is no folder",
                                   "give the run folder (the one holding out/probes.csv)"));
  std::optional<io::CaseConfig> config;
  if (!o.case_file.empty())
    config = io::CaseConfig::load(o.case_file, o.variant, o.sets);
  else if (!o.variant.empty() || !o.sets.empty())
    throw InputError("sph-post plot: --variant and --set need --case CASE.toml");

  post::PlotRequest rq;
  rq.probes = post::read_csv_series(run / "out" / "probes.csv");
  if (rq.probes.dropped_partial_row)
    log.info(rq.probes.file.string(), ": last row incomplete (the run is writing it), left out");
  const fs::path forces = run / "out" / "forces.csv";
  if (fs::exists(forces)) {
    rq.forces = post::read_csv_series(forces);
  } else {
    log.info(forces.string(), " not found: no force plots");
  }

  // The filter: --filter-ms, else the case's post.plot.moving_average, else raw.
  rq.filter = config ? config->real("post.plot.moving_average") : 0.0;
  if (o.filter_ms) {
    if (!(*o.filter_ms >= 0) || !std::isfinite(*o.filter_ms))
      throw InputError("sph-post plot: --filter-ms must be a window in ms >= 0 (0: raw signals)");
    rq.filter = *o.filter_ms / 1000;
  }

  // The reference: --reference FILE replaces the case's file; the columns come from
  // --reference-columns, else from the case.
  fs::path ref_file;
  std::vector<std::string> entries = split_list(o.columns);
  std::string origin = "--reference-columns";
  if (!o.reference.empty())
    ref_file = o.reference;
  else if (config && config->has("post.reference.file"))
    ref_file = config->path("post.reference.file");
  if (entries.empty() && config && config->has("post.reference.columns")) {
    entries = config->strings("post.reference.columns");
    origin = config->where("post.reference.columns") + " (post.reference.columns)";
  }
  if (!ref_file.empty()) {
    if (entries.empty())
      throw InputError(input_message(
          ref_file.string(), "", "no column mapping for this reference file",
          "give --reference-columns NAME=COLUMN,... or post.reference.columns in the case"));
    const auto mapping = post::parse_reference_mapping(entries, origin);
    rq.reference = post::read_reference_table(ref_file, mapping);
    rq.reference_origin = origin;
    rq.reference_label = config ? config->string("post.reference.label") : "reference";
  } else if (!o.columns.empty()) {
    throw InputError(
        "sph-post plot: --reference-columns without a reference file; give "
        "--reference FILE or a case with post.reference.file");
  }

  if (config) {
    std::string name = config->string("case.name");
    if (name.empty()) name = config->file().stem().string();
    rq.run_label = name + (o.variant.empty() ? "" : " (" + o.variant + ")");
  } else {
    rq.run_label =
        run.filename().empty() ? run.parent_path().filename().string() : run.filename().string();
  }

  const fs::path out = o.out_dir.empty() ? run / "post" / "plots" : fs::path(o.out_dir);
  const auto set = post::make_plot_set(rq);
  const auto images = post::render_plot_set(set, out);
  log.info(rq.probes.rows(), " rows of probes, t = ", set.t_begin, " to ", set.t_end, " s; ",
           post::filter_text(rq.filter, rq.reference.has_value()),
           rq.reference ? "; reference " + rq.reference->file.string() : std::string());
  for (const auto& p : set.pages)
    for (const auto& panel : p.panels)
      for (const auto& e : panel.empty_curves)
        log.info(p.image, ": ", panel.title, ": ", e, " has no valid sample in the time range");
  for (const auto& i : images) std::cout << i.string() << "\n";
  log.info(images.size(), " plots in ", out.string(), " (gnuplot script ",
           (out / post::kPlotScript).string(), ")");
  return kExitOk;
}

}  // namespace

Command add_plot(CLI::App& app) {
  auto o = std::make_shared<PlotOptions>();
  auto* cmd = app.add_subcommand("plot", "PNG plots of the probes and forces of a run");
  cmd->add_option("run", o->run_dir, "run folder (holding out/probes.csv, out/forces.csv)")
      ->required();
  cmd->add_option("--out", o->out_dir, "plot folder (default RUN/post/plots)");
  cmd->add_option("--case", o->case_file,
                  "the run's case file: its post.reference.* keys name the reference data, "
                  "post.plot.moving_average the filter");
  cmd->add_option("--variant", o->variant, "variant of the case");
  cmd->add_option("--set", o->sets, "override a case key, e.g. --set post.plot.moving_average=0")
      ->take_all();
  cmd->add_option("--reference", o->reference,
                  "reference data file (replaces the case's post.reference.file)");
  cmd->add_option("--reference-columns", o->columns,
                  "NAME=COLUMN,... of the reference file, e.g. time=1,H2=11 (columns from 1)");
  cmd->add_option("--filter-ms", o->filter_ms,
                  "centred moving-average window in ms on every signal; 0: raw (default: the "
                  "case's post.plot.moving_average, else raw)");
  return {cmd, [o](Log& log) { return plot(*o, log); }};
}

}  // namespace sphworks::post_app
