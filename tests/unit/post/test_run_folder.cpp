// Listing a run folder's snapshots and picking them with --from/--to/--every.
#include "sphworks/core/error.hpp"
#include "sphworks/io/particle_file.hpp"
#include "sphworks/post/run_folder.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

using namespace sphworks;
namespace fs = std::filesystem;

namespace {

/// A run folder with snapshots at t = 0, 0.1, ..., (n−1)·0.1 s, written out of time order.
fs::path make_run(int n) {
  const fs::path dir = test::scratch_dir();
  fs::create_directories(dir / "out");
  for (int k = n - 1; k >= 0; --k) {
    ParticleSet p;
    p.resize(static_cast<std::size_t>(k + 1));
    for (std::size_t i = 0; i < p.size(); ++i) p.id[i] = i;
    io::ParticleMetadata meta;
    meta.dr = 0.01;
    meta.time = 0.1 * k;
    meta.step = 10 * k;
    meta.next_id = p.size();
    char name[32];
    std::snprintf(name, sizeof name, "snap_%06d.h5", k);
    io::write_particle_file(dir / "out" / name, p, meta);
  }
  test::write_text(dir / "out" / "probes.csv", "step,time\n");  // not a snapshot
  return dir;
}

}  // namespace

TEST(RunFolder, ListsSnapshotsSortedByTimeWithTheirAttributes) {
  const auto all = post::list_snapshots(make_run(5));
  ASSERT_EQ(all.size(), 5u);
  for (int k = 0; k < 5; ++k) {
    EXPECT_DOUBLE_EQ(all[k].time, 0.1 * k);
    EXPECT_EQ(all[k].step, 10 * k);
    EXPECT_EQ(all[k].count, static_cast<std::uint64_t>(k + 1));
  }
}

TEST(RunFolder, SelectionKeepsTheRangeThenEveryNth) {
  const auto all = post::list_snapshots(make_run(10));
  post::SnapshotSelection sel;
  sel.from = 0.15;
  sel.to = 0.75;
  sel.every = 2;
  const auto kept = post::select_snapshots(all, sel);  // 0.2..0.7 → 0.2, 0.4, 0.6
  ASSERT_EQ(kept.size(), 3u);
  EXPECT_DOUBLE_EQ(kept[0].time, 0.2);
  EXPECT_DOUBLE_EQ(kept[1].time, 0.4);
  EXPECT_DOUBLE_EQ(kept[2].time, 0.6);
  EXPECT_EQ(post::select_snapshots(all, {}).size(), 10u);
}

TEST(RunFolder, BadFoldersAndSelectionsAreInputErrors) {
  const fs::path dir = test::scratch_dir();
  EXPECT_THROW(post::list_snapshots(dir / "nowhere"), InputError);
  EXPECT_THROW(post::list_snapshots(dir), InputError);  // no out/
  fs::create_directories(dir / "out");
  EXPECT_THROW(post::list_snapshots(dir), InputError);  // no snapshot
  const auto all = post::list_snapshots(make_run(3));
  post::SnapshotSelection sel;
  sel.from = 5;
  try {
    post::select_snapshots(all, sel);
    FAIL() << "an empty selection must be refused";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("span 0 to 0.2 s"), std::string::npos) << e.what();
  }
  sel = {};
  sel.every = 0;
  EXPECT_THROW(post::select_snapshots(all, sel), InputError);
}
