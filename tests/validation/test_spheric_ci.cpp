// SPHERIC test 2 at the `ci` spacing (dr = 0.55/12) against the MARIN measurements (issue
// acceptance): the first time P1 exceeds 500 Pa within 0.03 s of the measured 0.393 s; H2 and
// H4 as 50 ms window means at t = 0.5, 1.0, 1.5 s within max(3 cm, 0.75 dr) of the measured
// ones; no fluid particle leaves the tank (the solver's guards, and sph-post check-walls on
// every snapshot). The whole pipeline runs as a user runs it, with the recommended preset.
// Built twice (tests/validation/CMakeLists.txt): WCSPH, and with SPHWORKS_SPHERIC_ISPH the
// ISPH scheme (solver.scheme = isph, label `open` until it meets the same numbers).
#include "sphworks/io/checkpoint_file.hpp"
#include "csv_table.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <sstream>

namespace fs = std::filesystem;
using sphworks::test::quote;
using sphworks::test::run;

namespace {

using Series = sphworks::test::CsvTable;
const auto read_csv = sphworks::test::read_csv_table;

// The MARIN file: time, P1..P8, then the columns labelled H1..H4 (H1 and H3 swapped, README §4:
// the gauge at x = 0.992 (H2) is column 11, the reservoir gauge H4 column 13).
Series read_marin(const fs::path& p) {
  Series s;
  s.header = {"t", "P1", "P2", "P3", "P4", "P5", "P6", "P7", "P8", "H3", "H2", "H1", "H4"};
  std::ifstream f(p);
  std::string line;
  std::getline(f, line);
  while (std::getline(f, line)) {
    std::stringstream ls(line);
    std::vector<double> r;
    for (double v; ls >> v;) r.push_back(v);
    if (r.size() == 13) s.rows.push_back(r);
  }
  return s;
}

double window_mean(const Series& s, int tcol, int col, double t, double half = 0.025) {
  double sum = 0;
  int n = 0;
  for (const auto& r : s.rows)
    if (std::abs(r[tcol] - t) <= half) {
      sum += r[col];
      ++n;
    }
  return n ? sum / n : std::nan("");
}

double first_above(const Series& s, int tcol, int col, double v) {
  for (const auto& r : s.rows)
    if (r[col] > v) return r[tcol];
  return std::nan("");
}

}  // namespace

#ifdef SPHWORKS_SPHERIC_ISPH
#define SPHERIC_TEST_NAME IsphCiVariantAgainstMarin
#define SPHERIC_SOLVE_ARGS " --set solver.scheme=isph"
#else
#define SPHERIC_TEST_NAME CiVariantAgainstMarin
#define SPHERIC_SOLVE_ARGS ""
#endif

TEST(SphericTest2, SPHERIC_TEST_NAME) {
  const auto dir = sphworks::test::scratch_dir();
  const fs::path src = sphworks::test::source_dir();
  const fs::path c = src / "cases/spheric-test2/case.toml";
  const std::string args = " -q " + quote(c) + " --variant ci ";
  ASSERT_EQ(run(quote(sphworks::test::app("sph-mesh2particles")) + args + "--out-dir " + quote(dir))
                .exit_code,
            0);
  ASSERT_EQ(run(quote(sphworks::test::app("sph-wall")) + args + "--run-dir " + quote(dir)).exit_code,
            0);
  const auto solve = run(quote(sphworks::test::app("sph-solve")) + " " + quote(c) +
                         " --variant ci --run-dir " + quote(dir) + SPHERIC_SOLVE_ARGS);
  std::cout << solve.output;
  ASSERT_EQ(solve.exit_code, 0) << solve.output;
  EXPECT_NE(solve.output.find(" 0 fluid particles left through open faces"), std::string::npos);

  const Series sim = read_csv(dir / "out/probes.csv");
  const Series marin = read_marin(src / "cases/spheric-test2/reference/test_case_2_exp_data.dat");
  ASSERT_GT(sim.rows.size(), 100u);
  ASSERT_GT(marin.rows.size(), 6000u);
  const int st = sim.column("time [s]");
  const double p1_sim = first_above(sim, st, sim.column("P1 [Pa]"), 500);
  const double p1_exp = first_above(marin, 0, marin.column("P1"), 500);
  std::cout << "P1 > 500 Pa first at " << p1_sim << " s (measured " << p1_exp << " s)\n";
  EXPECT_NEAR(p1_exp, 0.393, 0.001);
  EXPECT_NEAR(p1_sim, p1_exp, 0.03);

  const double dr = 0.55 / 12, tol = std::max(0.03, 0.75 * dr);
  for (const double t : {0.5, 1.0, 1.5})
    for (const char* g : {"H2", "H4"}) {
      const double s = window_mean(sim, st, sim.column(std::string(g) + " [m]"), t);
      const double m = window_mean(marin, 0, marin.column(g), t);
      std::cout << g << " at " << t << " s: " << s << " m (measured " << m << " m)\n";
      EXPECT_NEAR(s, m, tol) << g << " at t = " << t << " s";
    }

  // No fluid particle through any wall: the independent check on every snapshot, with no
  // tolerance (the solver's wall constraint keeps particles 0.1 dr in front of each wall; the
  // points equidistant from a corner's faces that check-walls once misjudged are in its unit
  // tests, WallCrossing.TiesAtConcaveCornersAndEdgesAreInside).
  std::string snaps;
  for (const auto& e : fs::directory_iterator(dir / "out"))
    if (e.path().filename().string().rfind("snap_", 0) == 0) snaps += " " + quote(e.path());
  const auto check = run(quote(sphworks::test::app("sph-post")) + " check-walls -q --surfaces " +
                         quote(dir / "surfaces.h5") + snaps);
  EXPECT_EQ(check.exit_code, 0) << check.output;
}
