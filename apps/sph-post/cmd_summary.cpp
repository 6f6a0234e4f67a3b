// sph-post summary: one row of a run's key results (docs/post.md "summary").
#include "commands.hpp"

#include "sphworks/core/error.hpp"
#include "sphworks/io/case_file.hpp"
#include "sphworks/post/run_summary.hpp"

#include <memory>

namespace sphworks::post_app {
namespace {

struct SummaryArgs {
  std::string run_dir;
  post::CaseOptions case_options;
};

int summary(const SummaryArgs& a, Log& log) {
  if (a.case_options.case_file.empty())
    throw InputError("sph-post summary: give the case, --case CASE.toml: its [post.summary] "
                     "table names the probes, section, jet and spillway");
  const auto config = io::CaseConfig::load(a.case_options.case_file, a.case_options.variant,
                                           a.case_options.sets);
  const auto row = post::summarize_run(a.run_dir, post::summary_options(config), config, log);
  for (const auto& [name, value] : row) log.info("  ", name, ": ", value);
  return kExitOk;
}

}  // namespace

Command add_summary(CLI::App& app) {
  auto a = std::make_shared<SummaryArgs>();
  auto* c = app.add_subcommand("summary", "one row of the run's key results (post/summary.csv)");
  c->add_option("run_dir", a->run_dir, "run folder (out/, post/)")->required();
  add_case_options(c, a->case_options, "case file: its [post.summary] table (required)");
  return {c, [a](Log& log) { return summary(*a, log); }};
}

}  // namespace sphworks::post_app
