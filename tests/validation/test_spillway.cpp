// The ski-jump spillway against the ballistic range (issue 9, `long`; docs/validation.md
// "long: the spillway's jet"): cases/spillway's design flood (`flood`: `coarse`'s spacing, a
// head of 4.5 m, a 20 m bucket, free-slip walls), swept over lip angles of 20°, 30° and 40° by sph-run. In each
// run the jet leaves the bucket and lands in the valley; in the quasi-steady window (sph-post
// summary: the head over the crest within 2 %) its throw distance (sph-post jet) is within 15 %
// of the ballistic range from that run's mean lip velocity, lip angle and drop height (of the
// jet's centroid at the lip), and the three distances are in the ballistic order. The discharge
// coefficient there is printed for docs/validation.md.
#include "csv_table.hpp"
#include "sphworks/geometry/spillway.hpp"
#include "sphworks/io/case_file.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <map>

namespace fs = std::filesystem;
using sphworks::test::quote;

namespace {

struct JetRun {
  double lip_angle = 0, throw_distance = 0, ballistic = 0, cd = 0, head_variation = 0;
};

double mean_finite(const std::vector<double>& v) {
  double s = 0;
  int n = 0;
  for (double x : v)
    if (std::isfinite(x)) {
      s += x;
      ++n;
    }
  return n ? s / n : std::nan("");
}

// The run's jet: throw distance, landing height, lip speed and launch height over the
// snapshots of the quasi-steady window with a landing (all snapshots with one if the run has no
// window; the head's check then fails), from post/summary.csv, post/jet_lip.csv and
// post/jet_lip_centreline.csv (the first bin past the lip).
JetRun measure(const fs::path& run, double lip_angle, double lip_z) {
  JetRun r;
  r.lip_angle = lip_angle;
  const auto summary = sphworks::test::read_csv_table(run / "post/summary.csv");
  const auto value = [&](const char* column) {
    return summary.rows.empty() ? std::nan("") : summary.rows[0][summary.column(column)];
  };
  r.cd = value("discharge coefficient [-]");
  r.head_variation = value("head variation [%]");
  const double from = value("window from [s]"), to = value("window to [s]");
  const bool window = std::isfinite(from) && std::isfinite(to);
  const auto jet = sphworks::test::read_csv_table(run / "post/jet_lip.csv");
  const int d = jet.column("throw distance [m]"), lz = jet.column("landing z [m]");
  std::vector<double> dist, land_z, landed_times;
  for (const auto& row : jet.rows)
    if (std::isfinite(row[d]) && (!window || (row[1] >= from && row[1] <= to))) {
      dist.push_back(row[d]);
      land_z.push_back(row[lz]);
      landed_times.push_back(row[1]);
    }
  EXPECT_GE(dist.size(), 5u) << run << ": the jet did not land in the valley"
                            << (window ? " in the quasi-steady window" : "");
  r.throw_distance = mean_finite(dist);
  const auto cl = sphworks::test::read_csv_table(run / "post/jet_lip_centreline.csv");
  const int s = cl.column("s [m]"), u = cl.column("u [m/s]"), v = cl.column("v [m/s]"),
            w = cl.column("w [m/s]");
  // Per snapshot the first bin past the lip: (s, speed, centroid z).
  std::map<double, std::array<double, 3>> first_bin;
  const int z = cl.column("z [m]");
  for (const auto& row : cl.rows) {
    if (std::find(landed_times.begin(), landed_times.end(), row[1]) == landed_times.end() ||
        row[s] < 0)
      continue;
    auto& b = first_bin.try_emplace(row[1], std::array<double, 3>{1e300, 0, 0}).first->second;
    if (row[s] < b[0])
      b = {row[s], std::sqrt(row[u] * row[u] + row[v] * row[v] + row[w] * row[w]), row[z]};
  }
  std::vector<double> speeds, heights;
  for (const auto& [t, b] : first_bin) {
    speeds.push_back(b[1]);
    heights.push_back(b[2]);
  }
  const double U = mean_finite(speeds), g = 9.81, th = lip_angle * M_PI / 180;
  const auto range = [&](double drop) {
    return U * std::cos(th) *
           (U * std::sin(th) + std::sqrt(U * U * std::sin(th) * std::sin(th) + 2 * g * drop)) / g;
  };
  // The jet is 1.5-2 m thick at the lip: its particles' mean landing point is that of the
  // sheet's centroid, which leaves from the first bin's centroid, not from the lip's edge (the
  // sheet's underside). The drop is the centroid's; the edge's range is printed beside it.
  const double drop = mean_finite(heights) - mean_finite(land_z);
  r.ballistic = range(drop);
  const double edge = range(lip_z - mean_finite(land_z));
  std::cout << "[ spillway ] lip " << lip_angle << " deg: window " << from << "-" << to << " s ("
            << dist.size() << " snapshots with a landing), lip speed " << U << " m/s, drop " << drop
            << " m (centroid), throw " << r.throw_distance << " m against the ballistic "
            << r.ballistic << " m (" << 100 * (r.throw_distance / r.ballistic - 1)
            << " %; from the lip's edge " << edge << " m, "
            << 100 * (r.throw_distance / edge - 1) << " %); C_d " << r.cd << ", head variation "
            << r.head_variation << " %\n";
  return r;
}

}  // namespace

// SPHWORKS_SPILLWAY_SWEEP=DIR measures a sweep already run into DIR (by the same sph-run
// command with --run-dir DIR, e.g. over several sessions with frozen binaries, docs/validation.md)
// instead of running one here.
TEST(SpillwayLong, JetsLandAtTheBallisticRangeInTheBallisticOrder) {
  const char* given = std::getenv("SPHWORKS_SPILLWAY_SWEEP");
  const fs::path dir = given && *given ? fs::path(given) : sphworks::test::scratch_dir();
  const fs::path case_file = sphworks::test::source_dir() / "cases/spillway/case.toml";
  if (!(given && *given)) {
    const auto r = sphworks::test::run(quote(sphworks::test::app("sph-run")) + " " +
                                       quote(case_file) + " --variant flood --run-dir " +
                                       quote(dir) + " --sweep geometry.spillway.lip_angle=20,30,40 -q");
    ASSERT_EQ(r.exit_code, 0) << r.output;
  }
  // The lip's elevation for each angle, from the case's own shape (the landmarks sph-post's
  // jet uses; the unit test Spillway.* checks the profile itself).
  std::vector<JetRun> runs;
  for (const int a : {20, 30, 40}) {
    const auto shape = sphworks::io::CaseConfig::load(
        case_file, "flood", {"geometry.spillway.lip_angle=" + std::to_string(a)});
    runs.push_back(measure(dir / ("lip_angle=" + std::to_string(a)), a,
                           sphworks::geometry::spillway_landmarks(shape, "spillway").lip[0].z()));
  }
  for (const auto& j : runs) {
    EXPECT_NEAR(j.throw_distance, j.ballistic, 0.15 * j.ballistic) << "lip " << j.lip_angle;
    EXPECT_LE(j.head_variation, 2.0) << "lip " << j.lip_angle;
  }
  // The ballistic order of the three (from their own ballistic ranges, which include each
  // run's lip speed and drop).
  for (std::size_t i = 0; i + 1 < runs.size(); ++i)
    EXPECT_EQ(runs[i].throw_distance < runs[i + 1].throw_distance,
              runs[i].ballistic < runs[i + 1].ballistic)
        << "lips " << runs[i].lip_angle << " and " << runs[i + 1].lip_angle;
}
