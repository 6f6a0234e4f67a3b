#pragma once
// One row of a run's key results (sph-post summary, docs/post.md "summary"), for comparing
// design variants (sph-run's sweep table): the quasi-steady window, the head over the crest,
// the discharge and the discharge coefficient there, the jet's throw distance and landing
// centroid, its take-off speed and angle and the ballistic range, the extreme pressures of
// chosen probes. Everything is read from the files the solver and the other sph-post commands
// wrote; nothing is recomputed from snapshots.
#include "sphworks/core/log.hpp"
#include "sphworks/io/case_file.hpp"

#include <filesystem>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace sphworks::post {

struct SummaryOptions {
  std::string spillway;    ///< [geometry.NAME] of type spillway: the crest's elevation, width
  std::string head_probe;  ///< a height probe upstream of the crest
  std::string section;     ///< a [post.section.NAME] (its post/discharge_NAME.csv)
  std::string jet;         ///< a [post.jet.NAME] (its post/jet_NAME.csv)
  std::vector<std::string> pressure_probes;
  double variation = 0.02;  ///< the head's (max - min) / mean allowed in the window
  double min_window = 1.0;  ///< s: a shorter steady stretch is no window
  double gravity = 9.81;    ///< m/s^2
  /// The jet's launch angle above the horizontal (radians; the spillway's lip angle), for the
  /// ballistic range; NaN without a jet.
  double launch_angle = std::numeric_limits<double>::quiet_NaN();
};

/// The options from the case's [post.summary] table and fluid.gravity.
SummaryOptions summary_options(const io::CaseConfig& config);

/// The quasi-steady window in a head series: the longest stretch ending at the last sample
/// over which (max - min) <= variation * mean of the head over the crest (head - crest). The
/// result is (from, to); both NaN when it is shorter than min_window or the head is not above
/// the crest.
std::pair<double, double> steady_window(const std::vector<double>& time,
                                        const std::vector<double>& head, double crest,
                                        double variation, double min_window);

/// Named values (column heading with unit, value; NaN where unknown), in a fixed order.
using SummaryRow = std::vector<std::pair<std::string, double>>;

/// The run's summary; also written to `run_dir`/post/summary.csv (a header and one row).
/// InputError naming the key for a probe, section or jet the case does not have.
SummaryRow summarize_run(const std::filesystem::path& run_dir, const SummaryOptions& options,
                         const io::CaseConfig& config, Log& log);

}  // namespace sphworks::post
