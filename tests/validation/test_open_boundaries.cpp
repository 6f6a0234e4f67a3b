// Open boundaries against known answers (issue 7; docs/validation.md "Open boundaries"):
//  - a velocity inlet at Q into a sloped channel (cases/inflow-channel): in the steady state
//    the discharge through a downstream section, measured by sph-post discharge, is Q within
//    3 % (time mean over t >= 1 s, after the channel has drained to its steady profile),
//    with WCSPH and with ISPH;
//  - a constant-head reservoir over a weir (cases/weir): the level stays within dr/2 of its
//    target while the water leaves over the crest.
#include "csv_table.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <string>

namespace fs = std::filesystem;
using sphworks::test::quote;
using sphworks::test::run;
using sphworks::test::run_stage;

namespace {

fs::path run_case(const std::string& name, const std::string& args) {
  const fs::path case_file = sphworks::test::source_dir() / "cases" / name / "case.toml";
  const fs::path dir = sphworks::test::scratch_dir();
  run_stage("sph-mesh2particles", case_file, "--out-dir", dir, args);
  run_stage("sph-wall", case_file, "--run-dir", dir, args);
  const std::string log = run_stage("sph-solve", case_file, "--run-dir", dir, args);
  std::cout << log.substr(log.size() > 1500 ? log.size() - 1500 : 0) << "\n";
  return dir;
}

// The discharge through the section x = 0.8 m by sph-post discharge: its `Q particles` column,
// the particles that crossed the section between consecutive snapshots (0.05 s apart) with
// their volumes, is exact at any depth. Its field integral `Q` needs water deeper than the
// kernel support to see the whole depth (docs/post.md "discharge"); this sheet is 3 particles
// deep, so that column is printed for the record only.
[[maybe_unused]] void steady_channel(const std::string& args) {
  const fs::path case_file = sphworks::test::source_dir() / "cases/inflow-channel/case.toml";
  const fs::path dir = run_case("inflow-channel", args);
  const auto r = run(quote(sphworks::test::app("sph-post")) + " discharge " + quote(dir) +
                     " --case " + quote(case_file));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto t = sphworks::test::read_csv_table(dir / "post/discharge_downstream.csv");
  const int time = t.column("time [s]"), qp = t.column("Q particles [m^3/s]"),
            qf = t.column("Q [m^3/s]");
  ASSERT_GE(time, 0);
  ASSERT_GE(qp, 0);
  ASSERT_GE(qf, 0);
  const double Q = 1.0 * 0.06 * 0.12;  // velocity x the inlet's 18 lattice cells of dr^2
  double sum = 0, field = 0;
  int n = 0;
  for (const auto& row : t.rows)
    if (row[time] >= 1.0 - 1e-9) {
      sum += row[qp];
      field += row[qf];
      ++n;
    }
  ASSERT_GE(n, 10);
  const double mean = sum / n;
  std::cout << "[ channel ] " << args << ": mean Q through x = 0.8 m over t >= 1 s (" << n
            << " intervals of 0.05 s) " << mean << " m^3/s against the inflow's " << Q << " ("
            << 100 * (mean / Q - 1) << " %); the field integral " << field / n << " m^3/s\n";
  EXPECT_NEAR(mean, Q, 0.03 * Q);
}

}  // namespace

#ifndef SPHWORKS_OPEN_BOUNDARIES_LONG
TEST(OpenBoundaries, SteadyChannelDischargeIsTheInflowWcsph) { steady_channel(""); }

TEST(OpenBoundaries, SteadyChannelDischargeIsTheInflowIsph) { steady_channel("--variant isph"); }

TEST(OpenBoundaries, ConstantHeadKeepsTheReservoirLevel) {
  const fs::path dir = run_case("weir", "--set solver.t_end=1.5");
  const double target = 0.18, dr = 0.02;
  const auto p = sphworks::test::read_csv_table(dir / "out/probes.csv");
  const int time = p.column("time [s]"), level = p.column("reservoir [m]");
  ASSERT_GE(level, 0);
  double worst = 0, worst_t = 0, worst_late = 0;
  for (const auto& row : p.rows) {
    const double e = std::abs(row[level] - target);
    if (e > worst) {
      worst = e;
      worst_t = row[time];
    }
    if (row[time] >= 0.5) worst_late = std::max(worst_late, e);
  }
  const auto m = sphworks::test::read_csv_table(dir / "out/mass.csv");
  const int left = m.column("left [-]"), q = m.column("reservoir discharge [m^3/s]");
  ASSERT_GE(left, 0);
  ASSERT_GE(q, 0);
  double qmean = 0;
  int n = 0;
  for (const auto& row : m.rows)
    if (row[1] >= 0.8) {
      qmean += row[q];
      ++n;
    }
  qmean /= std::max(n, 1);
  std::cout << "[ weir ] level error: largest " << worst / dr << " dr (t = " << worst_t
            << " s), after 0.5 s " << worst_late / dr << " dr; " << m.rows.back()[left]
            << " particles left over the weir; mean inflow after 0.8 s " << qmean << " m^3/s\n";
  EXPECT_LE(worst, 0.5 * dr);
  EXPECT_GT(m.rows.back()[left], 0);
  EXPECT_GT(qmean, 0);
}

#else
// `long`: the broad-crested weir of cases/weir variant `broad` (crest 0.4 m long, 0.1 m wide,
// head H = 0.06 m kept by the constant-head inlet): the discharge in the quasi-steady window
// t >= 1.5 s (the inflow rate that holds the level equals the flow over the crest when the
// reservoir's volume no longer changes) against the classic Q = C_d sqrt(g) b H^{3/2}, with
// the ideal critical-flow value C_d = (2/3)^{3/2} = 0.544 (no losses, no approach velocity).
// Measured broad-crested weirs with a square upstream edge give 0.85-0.95 of it (Bos 1976);
// the test asks for the simulated C_d within 15 % of the ideal and prints the difference.
TEST(OpenBoundariesLong, BroadCrestedWeirDischarge) {
  const fs::path dir = run_case("weir", "--variant broad");
  const auto m = sphworks::test::read_csv_table(dir / "out/mass.csv");
  const int q = m.column("reservoir discharge [m^3/s]"), level = m.column("reservoir level [m]"),
            fluid = m.column("fluid [-]");
  ASSERT_GE(q, 0);
  ASSERT_GE(level, 0);
  double qs = 0, hs = 0, f0 = -1, f1 = 0;
  int n = 0;
  for (const auto& row : m.rows)
    if (row[1] >= 1.5 - 1e-9) {
      qs += row[q];
      hs += row[level];
      if (f0 < 0) f0 = row[fluid];
      f1 = row[fluid];
      ++n;
    }
  ASSERT_GE(n, 10);
  const double Q = qs / n, H = hs / n - 0.12, b = 0.1, g = 9.81;
  const double cd = Q / (std::sqrt(g) * b * std::pow(H, 1.5)), ideal = std::pow(2.0 / 3.0, 1.5);
  std::cout << "[ broad weir ] t >= 1.5 s (" << n << " rows): Q = " << Q << " m^3/s, H = " << H
            << " m, C_d = " << cd << " against the ideal " << ideal << " ("
            << 100 * (cd / ideal - 1) << " %); fluid particles " << f0 << " -> " << f1 << "\n";
  EXPECT_NEAR(cd, ideal, 0.15 * ideal);
}
#endif
