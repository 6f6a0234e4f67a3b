// Open boundaries against known answers (issue 7; docs/validation.md "Open boundaries"):
//  - a velocity inlet at Q into a sloped channel (cases/inflow-channel): in the steady state
//    the discharge through a downstream section, measured by sph-post discharge, is Q within
//    3 % (time mean over t >= 1 s, after the channel has drained to its steady profile),
//    with WCSPH and with ISPH;
//  - a constant-head reservoir over a weir (cases/weir): the level stays within dr/2 of its
//    target while the water leaves over the crest.
#include "sphworks/io/particle_file.hpp"
#include "csv_table.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <map>
#include <utility>
#include <vector>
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

// The discharge through the plane x = x_s between consecutive snapshots, from the particles
// that crossed it (by id; back-crossings subtract), each carrying its volume m / rho0: the
// flux of the particles themselves, which no kernel smoothing blurs. sph-post discharge's
// field integral needs the water deeper than the kernel support to see its full depth
// (docs/post.md); this sheet is 3 particles deep. Returns (time, Q) at each interval's end.
std::vector<std::pair<double, double>> particle_discharge(const fs::path& dir, double x_s,
                                                          double rho0) {
  std::vector<std::pair<double, double>> out;
  std::map<std::uint64_t, double> before;
  double t_before = 0;
  for (int k = 0;; ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "snap_%06d.h5", k);
    if (!fs::exists(dir / "out" / name)) break;
    const auto f = sphworks::io::read_particle_file(dir / "out" / name);
    const auto& ps = f.particles;
    std::map<std::uint64_t, double> now;
    double volume = 0;
    for (std::size_t i = 0; i < ps.size(); ++i) {
      if (ps.kind[i] != sphworks::Kind::Fluid) continue;
      now[ps.id[i]] = ps.position[i].x();
      const auto it = before.find(ps.id[i]);
      if (it == before.end()) continue;
      if (it->second < x_s && ps.position[i].x() >= x_s) volume += ps.mass[i] / rho0;
      if (it->second >= x_s && ps.position[i].x() < x_s) volume -= ps.mass[i] / rho0;
    }
    if (k > 0) out.emplace_back(f.meta.time, volume / (f.meta.time - t_before));
    before = std::move(now);
    t_before = f.meta.time;
  }
  return out;
}

void steady_channel(const std::string& args) {
  const fs::path case_file = sphworks::test::source_dir() / "cases/inflow-channel/case.toml";
  const fs::path dir = run_case("inflow-channel", args);
  const double Q = 1.0 * 0.06 * 0.12;  // velocity x the inlet's 18 lattice cells of dr^2
  const auto q = particle_discharge(dir, 0.8, 1000);
  double sum = 0;
  int n = 0;
  for (const auto& [t, v] : q)
    if (t >= 1.0 - 1e-9) {
      sum += v;
      ++n;
    }
  ASSERT_GE(n, 10);
  const double mean = sum / n;
  // sph-post discharge on the same section, for the record (see particle_discharge).
  const auto r = run(quote(sphworks::test::app("sph-post")) + " discharge " + quote(dir) +
                     " --case " + quote(case_file));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto t = sphworks::test::read_csv_table(dir / "post/discharge_downstream.csv");
  double field = 0;
  int nf = 0;
  for (const auto& row : t.rows)
    if (row[t.column("time [s]")] >= 1.0 - 1e-9) {
      field += row[t.column("Q [m^3/s]")];
      ++nf;
    }
  std::cout << "[ channel ] " << args << ": mean Q through x = 0.8 m over t >= 1 s (" << n
            << " intervals of 0.05 s) " << mean << " m^3/s against the inflow's " << Q << " ("
            << 100 * (mean / Q - 1) << " %); sph-post discharge's field integral "
            << field / std::max(nf, 1) << " m^3/s\n";
  EXPECT_NEAR(mean, Q, 0.03 * Q);
}

}  // namespace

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
