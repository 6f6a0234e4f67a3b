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

}  // namespace sphworks::pipeline
