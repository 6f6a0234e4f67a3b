#pragma once
// The table across the runs of a sweep (docs/sph-run.md): one row per run folder.
#include "sphworks/pipeline/pipeline.hpp"
#include "sphworks/pipeline/sweep.hpp"

#include <filesystem>
#include <vector>

namespace sphworks::pipeline {

/// Writes `file` (CSV): per point its folder, the swept values, how each stage ended and how
/// long it took. `results[i]` belongs to `points[i]`.
void write_sweep_summary(const std::filesystem::path& file, const std::vector<SweepPoint>& points,
                         const std::vector<Result>& results);

/// The sweep's picture `png` (with the gnuplot script and data beside it, to redraw): the
/// throw distance, the discharge coefficient, the head over the crest and the first pressure
/// maximum of summary.csv against the first swept key, when its values are numbers. Returns
/// false (and says why in `why`) when there is nothing to plot or gnuplot failed.
bool plot_sweep_summary(const std::filesystem::path& csv, const std::filesystem::path& png,
                        const std::vector<SweepPoint>& points, std::string& why);

}  // namespace sphworks::pipeline
