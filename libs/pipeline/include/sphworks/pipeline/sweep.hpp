#pragma once
// Parameter sweeps: `--sweep KEY=V1,V2,...` (repeatable, all combinations), each point a run
// of its own in a sub-folder named after its values (docs/sph-run.md).
#include <string>
#include <utility>
#include <vector>

namespace sphworks::pipeline {

struct SweepPoint {
  std::string label;  ///< sub-folder name, e.g. "lip_angle=20+bucket_radius=3"
  std::vector<std::pair<std::string, std::string>> values;  ///< key, value
  std::vector<std::string> sets;                            ///< "key=value" overrides
};

/// The points of the sweeps, the first sweep varying slowest. Values are split at commas
/// outside brackets, so vectors work: --sweep geometry.gate.max=[1,2,3],[1,2,4]. InputError
/// for a spec without "=", an empty value, or a key swept twice.
std::vector<SweepPoint> expand_sweeps(const std::vector<std::string>& specs);

}  // namespace sphworks::pipeline
