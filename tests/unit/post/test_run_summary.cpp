// sph-post summary's arithmetic (issue 9): the quasi-steady window of the head, and a run's
// row from hand-written solver and sph-post files: the discharge coefficient is
// Q / (b sqrt(g) H^1.5) with the spillway's crest and width.
#include "sphworks/core/error.hpp"
#include "sphworks/post/run_summary.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

namespace fs = std::filesystem;
using namespace sphworks;

TEST(SteadyWindow, IsTheTrailingStretchWithinTheBound) {
  std::vector<double> t, h;
  for (int i = 0; i <= 100; ++i) {  // 10 s: filling for 4 s, then steady 1 m over a 5 m crest
    t.push_back(0.1 * i);
    h.push_back(5.0 + (t.back() < 4 ? 0.25 * t.back() : 1.0 + 0.005 * std::sin(3 * t.back())));
  }
  const auto w = post::steady_window(t, h, 5.0, 0.02, 1.0);
  EXPECT_NEAR(w.first, 4.0, 0.15);
  EXPECT_DOUBLE_EQ(w.second, 10.0);
  // A bound tighter than the wobble leaves less than the minimum window: none.
  const auto none = post::steady_window(t, h, 5.0, 0.001, 1.0);
  EXPECT_TRUE(std::isnan(none.first));
  // A head below the crest is no flow over it.
  EXPECT_TRUE(std::isnan(post::steady_window(t, h, 7.0, 0.02, 1.0).first));
}

TEST(RunSummary, DischargeCoefficientFromTheSectionTheHeadAndTheSpillway) {
  const fs::path dir = test::scratch_dir();
  fs::create_directories(dir / "out");
  fs::create_directories(dir / "post");
  test::write_text(dir / "case.toml",
                   "[lattice]\ndr = 0.5\n[geometry.spillway]\ntype = \"spillway\"\nrole = \"solid\"\n"
                   "reservoir_length = 12\ncrest_height = 4\ncrest_length = 3\nchute_slope = 35\n"
                   "chute_length = 12\nbucket_radius = 5\nlip_angle = 30\nwidth = 6\n"
                   "wall_height = 3\ntranslate = [0, 0, 100]\n"
                   "[probes.head]\ntype = \"height\"\nposition = [-4, 3, 100]\n"
                   "[probes.bucket]\ntype = \"pressure\"\nposition = [15, 3, 96]\nnormal = [0, 0, 1]\n"
                   "[post.summary]\nspillway = \"spillway\"\nhead_probe = \"head\"\n"
                   "section = \"crest\"\njet = \"lip\"\npressure_probes = [\"bucket\"]\n"
                   "[post.section.crest]\npolygon = \"1,0,104; 1,6,104; 1,6,106\"\n"
                   "[post.jet.lip]\nspillway = \"spillway\"\n");
  // The crest at 104 m; the head steady at 105.5 m (H = 1.5 m) from t = 2 s.
  std::ostringstream probes, discharge, jet;
  probes << "step,time [s],head [m],bucket [Pa]\n";
  discharge << "step,time [s],Q [m^3/s],Q particles [m^3/s]\n";
  jet << "step,time [s],landing x [m],landing y [m],landing z [m],throw distance [m],"
         "take-off speed [m/s],take-off angle [deg],take-off z [m]\n";
  for (int i = 0; i <= 60; ++i) {
    const double t = 0.1 * i;
    probes << i << "," << t << "," << (t < 2 ? 104 + 0.75 * t : 105.5) << "," << 1000 * t << "\n";
    discharge << i << "," << t << ",0," << (t < 2 ? 0.0 : 17.0) << "\n";
    // Before it lands (t < 3 s) the jet leaves slower and level: not the throw's take-off.
    jet << i << "," << t << "," << (t < 3 ? "nan,nan,nan,nan,5,0,100" : "40,3,90,22,10,25,101")
        << "\n";
  }
  test::write_text(dir / "out/probes.csv", probes.str());
  test::write_text(dir / "post/discharge_crest.csv", discharge.str());
  test::write_text(dir / "post/jet_lip.csv", jet.str());
  const auto config = io::CaseConfig::load(dir / "case.toml");
  std::ostringstream sink;
  Log log(sink, LogLevel::Warn);
  const auto row = post::summarize_run(dir, post::summary_options(config), config, log);
  const auto value = [&](const std::string& name) {
    for (const auto& [k, v] : row)
      if (k == name) return v;
    ADD_FAILURE() << "no column " << name;
    return 0.0;
  };
  EXPECT_NEAR(value("window from [s]"), 2.0, 1e-9);
  EXPECT_NEAR(value("head over the crest [m]"), 1.5, 1e-9);
  EXPECT_NEAR(value("discharge [m^3/s]"), 17.0, 1e-9);
  EXPECT_NEAR(value("discharge coefficient [-]"), 17.0 / (6 * std::sqrt(9.81) * std::pow(1.5, 1.5)),
              1e-9);
  EXPECT_NEAR(value("throw distance [m]"), 22.0, 1e-9);
  EXPECT_NEAR(value("take-off speed [m/s]"), 10.0, 1e-9);
  EXPECT_NEAR(value("take-off angle [deg]"), 25.0, 1e-9);
  // At the lip's 30° (not the measured 25°), 10 m/s, falling 101 - 90 m.
  const double th = 30 * M_PI / 180;
  EXPECT_NEAR(value("ballistic range [m]"),
              10 * std::cos(th) * (10 * std::sin(th) + std::sqrt(100 * std::pow(std::sin(th), 2) +
                                                                 2 * 9.81 * 11)) / 9.81,
              1e-9);
  EXPECT_NEAR(value("bucket max [Pa]"), 6000.0, 1e-6);  // in the window: t up to 6 s
  EXPECT_NEAR(value("bucket min [Pa]"), 2000.0, 1e-6);
  const std::string csv = test::read_text(dir / "post/summary.csv");
  EXPECT_EQ(test::count_lines(csv), 2) << csv;
  EXPECT_NE(csv.find("discharge coefficient [-]"), std::string::npos);

  // A probe the case does not have is named.
  auto o = post::summary_options(config);
  o.head_probe = "nope";
  EXPECT_THROW(post::summarize_run(dir, o, config, log), InputError);
}
