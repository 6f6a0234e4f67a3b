#pragma once
// A run folder as the stages leave it (docs/file-format.md): surfaces.h5, fluid.h5, walls.h5
// from the first two stages, and out/ from sph-solve with snap_NNNNNN.h5, probes.csv,
// forces.csv. sph-post commands take the run folder and pick snapshots with --from/--to/--every.
#include <cstdint>
#include <filesystem>
#include <limits>
#include <vector>

namespace sphworks::post {

/// One snapshot file of a run, with the attributes read from it (no dataset read).
struct SnapshotEntry {
  std::filesystem::path path;
  double time = 0.0;        ///< s
  std::int64_t step = 0;
  std::uint64_t count = 0;  ///< particles in the file
};

/// Which snapshots a command works on: those with from ≤ time ≤ to, then every `every`-th of
/// them (the first one always kept).
struct SnapshotSelection {
  double from = -std::numeric_limits<double>::infinity();
  double to = std::numeric_limits<double>::infinity();
  int every = 1;
};

/// The snapshots of `run_dir`/out (snap_*.h5), sorted by time. InputError naming the folder
/// when `run_dir` or its out/ folder does not exist or holds no snapshot, or when a file is no
/// particle file.
std::vector<SnapshotEntry> list_snapshots(const std::filesystem::path& run_dir);

/// The entries `selection` keeps; InputError when from > to or every < 1, or when nothing is
/// left (naming the run's time range, so the user can fix --from/--to).
std::vector<SnapshotEntry> select_snapshots(const std::vector<SnapshotEntry>& all,
                                            const SnapshotSelection& selection);

}  // namespace sphworks::post
