#include "sphworks/post/run_folder.hpp"

#include "sphworks/core/error.hpp"
#include "sphworks/io/particle_file.hpp"

#include <algorithm>
#include <sstream>
#include <string>

namespace sphworks::post {
namespace fs = std::filesystem;

std::vector<SnapshotEntry> list_snapshots(const fs::path& run_dir) {
  if (!fs::is_directory(run_dir))
    throw InputError(input_message(run_dir.string(), "", "is no folder",
                                   "give the run folder (the one holding out/)"));
  const fs::path out = run_dir / "out";
  if (!fs::is_directory(out))
    throw InputError(input_message(run_dir.string(), "", "has no out/ folder",
                                   "run sph-solve on the case first"));
  std::vector<SnapshotEntry> all;
  for (const auto& e : fs::directory_iterator(out)) {
    const std::string name = e.path().filename().string();
    if (!e.is_regular_file() || name.rfind("snap_", 0) != 0 || e.path().extension() != ".h5")
      continue;
    SnapshotEntry s;
    s.path = e.path();
    const auto meta = io::read_particle_metadata(s.path, &s.count);
    s.time = meta.time;
    s.step = meta.step;
    all.push_back(std::move(s));
  }
  if (all.empty())
    throw InputError(input_message(out.string(), "", "holds no snapshot (snap_*.h5)",
                                   "run sph-solve on the case first"));
  std::sort(all.begin(), all.end(), [](const SnapshotEntry& a, const SnapshotEntry& b) {
    return a.time != b.time ? a.time < b.time : a.path < b.path;
  });
  return all;
}

std::vector<SnapshotEntry> select_snapshots(const std::vector<SnapshotEntry>& all,
                                            const SnapshotSelection& sel) {
  if (!(sel.from <= sel.to))
    throw InputError("sph-post: --from must not be later than --to");
  if (sel.every < 1) throw InputError("sph-post: --every must be a whole number >= 1");
  std::vector<SnapshotEntry> kept;
  std::size_t in_range = 0;
  for (const auto& s : all) {
    if (s.time < sel.from || s.time > sel.to) continue;
    if (in_range++ % static_cast<std::size_t>(sel.every) == 0) kept.push_back(s);
  }
  if (kept.empty()) {
    std::ostringstream m;
    m << "sph-post: no snapshot between --from " << sel.from << " s and --to " << sel.to
      << " s; the run's snapshots span " << all.front().time << " to " << all.back().time
      << " s";
    throw InputError(m.str());
  }
  return kept;
}

}  // namespace sphworks::post
