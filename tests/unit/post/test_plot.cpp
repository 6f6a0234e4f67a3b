// sph-post plot's library part: reading the solver's CSV series (written here by io::CsvSeries,
// so the format is the real one), the reference mapping and table (the real MARIN file with the
// case's mapping), the moving average (against a brute-force oracle), and the pages and
// gnuplot script of a plot set. Rendering with gnuplot is tested end to end in
// tests/apps/test_post_plot.cpp.
#include "sphworks/core/error.hpp"
#include "sphworks/io/case_file.hpp"
#include "sphworks/io/csv_series.hpp"
#include "sphworks/post/plot.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace sphworks;
namespace fs = std::filesystem;

namespace {

const double kNaN = std::nan("");

/// The InputError message of `f`, or "" when it did not throw one.
template <class F>
std::string input_error(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

/// probes.csv as sph-solve writes it: `columns` sampled at t = k dt by `value(column, t)`.
template <class F>
fs::path write_series(const fs::path& file, const std::vector<std::string>& columns, int rows,
                      double dt, F value) {
  io::CsvSeries csv(file, columns);
  std::vector<double> row(columns.size());
  for (int k = 0; k < rows; ++k) {
    const double t = k * dt;
    for (std::size_t c = 0; c < columns.size(); ++c) row[c] = value(c, t);
    csv.add_row(k, t, row);
  }
  csv.flush();
  return file;
}

/// Mean of the finite samples with |t_j - t_i| <= w/2: the definition, in O(N^2).
std::vector<double> brute_average(const std::vector<double>& t, const std::vector<double>& v,
                                  double w) {
  std::vector<double> out(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) {
    double s = 0;
    int n = 0;
    for (std::size_t j = 0; j < t.size(); ++j)
      if (std::abs(t[j] - t[i]) <= w / 2 && std::isfinite(v[j])) {
        s += v[j];
        ++n;
      }
    out[i] = n ? s / n : kNaN;
  }
  return out;
}

const fs::path kMarin =
    test::source_dir() / "cases/spheric-test2/reference/test_case_2_exp_data.dat";

/// The mapping the shipped SPHERIC case gives (so the test checks the case file too).
post::ReferenceMapping spheric_mapping() {
  const auto config = io::CaseConfig::load(test::source_dir() / "cases/spheric-test2/case.toml");
  EXPECT_TRUE(fs::equivalent(config.path("post.reference.file"), kMarin));
  return post::parse_reference_mapping(config.strings("post.reference.columns"), "case.toml");
}

std::size_t first_above(const post::Series& s, int column, double v) {
  for (std::size_t r = 0; r < s.rows(); ++r)
    if (s.values[static_cast<std::size_t>(column)][r] > v) return r;
  return s.rows();
}

}  // namespace

TEST(PlotSeries, SplitsColumnLabels) {
  EXPECT_EQ(post::split_label("H1 [m]").name, "H1");
  EXPECT_EQ(post::split_label("H1 [m]").unit, "m");
  EXPECT_EQ(post::split_label("box_Fx [N]").unit, "N");
  EXPECT_EQ(post::split_label("u_x [m/s]").text(), "u_x [m/s]");
  EXPECT_EQ(post::split_label("level").name, "level");
  EXPECT_EQ(post::split_label("level").unit, "");
  EXPECT_EQ(post::split_label("level").text(), "level");
}

TEST(PlotSeries, ReadsWhatCsvSeriesWrites) {
  const auto dir = test::scratch_dir();
  const auto file = write_series(dir / "probes.csv", {"H1 [m]", "P1 [Pa]", "u_x [m/s]"}, 50, 1.2e-3,
                                 [](std::size_t c, double t) {
                                   if (c == 2 && t > 0.03) return kNaN;  // a probe without water
                                   return (c + 1) * std::sin(7 * t) + 1.0 / 3;
                                 });
  const auto s = post::read_csv_series(file);
  ASSERT_EQ(s.columns.size(), 3u);
  EXPECT_EQ(s.columns[0].name, "H1");
  EXPECT_EQ(s.columns[1].unit, "Pa");
  EXPECT_EQ(s.column("u_x"), 2);
  EXPECT_EQ(s.column("nope"), -1);
  ASSERT_EQ(s.rows(), 50u);
  EXPECT_FALSE(s.dropped_partial_row);
  for (std::size_t r = 0; r < s.rows(); ++r) {
    const double t = r * 1.2e-3;
    EXPECT_NEAR(s.time[r], t, 1e-15);
    EXPECT_NEAR(s.values[1][r], 2 * std::sin(7 * t) + 1.0 / 3, 1e-9);  // %.10g
    EXPECT_EQ(std::isnan(s.values[2][r]), t > 0.03);
  }
}

TEST(PlotSeries, DropsTheRowTheSolverIsWriting) {
  const auto dir = test::scratch_dir();
  const auto file =
      write_series(dir / "probes.csv", {"H1 [m]"}, 5, 0.1, [](std::size_t, double t) { return t; });
  std::ofstream(file, std::ios::app) << "5,0.5,0.4";  // no newline yet
  const auto s = post::read_csv_series(file);
  EXPECT_EQ(s.rows(), 5u);
  EXPECT_TRUE(s.dropped_partial_row);
}

TEST(PlotSeries, RefusesBadCsvWithFileAndLine) {
  const auto dir = test::scratch_dir();
  const auto f = dir / "probes.csv";
  const auto refused = [&](const std::string& text, const std::string& needle) {
    test::write_text(f, text);
    const std::string m = input_error([&] { post::read_csv_series(f); });
    EXPECT_NE(m.find(needle), std::string::npos) << "got '" << m << "' for:\n" << text;
    EXPECT_NE(m.find(f.string()), std::string::npos) << m;
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
  };
  refused("time,H1 [m]\n0,1\n1,2\n", "line 1: is no solver time series");
  refused("step,time [s],H1 [m]\n0,0,1\n1,0.1\n2,0.2,3\n", "line 3: has 2 columns, the header 3");
  refused("step,time [s],H1 [m]\n0,0,1\n1,0.1,x\n", "line 3: column 'H1 [m]': 'x' is not a number");
  refused("step,time [s],H1 [m]\n0,0.2,1\n1,0.1,1\n", "line 3: time goes back");
  refused("step,time [s],H1 [m]\n0,0,1\n", "holds 1 complete rows");
  refused("", "empty file");
  const std::string m = input_error([&] { post::read_csv_series(dir / "missing.csv"); });
  EXPECT_NE(m.find("missing.csv: file not found"), std::string::npos) << m;
}

TEST(PlotReference, ParsesTheMapping) {
  const auto m = post::parse_reference_mapping({"time=1", "H3=10", "H1=12", "P1=2"}, "x");
  EXPECT_EQ(m.time_column, 1);
  ASSERT_EQ(m.columns.size(), 3u);
  EXPECT_EQ(m.columns[0], (std::pair<std::string, int>{"H3", 10}));
  EXPECT_EQ(m.columns[1], (std::pair<std::string, int>{"H1", 12}));
  EXPECT_EQ(post::parse_reference_mapping({"t=3", "time=2"}, "x").time_column, 2);
  EXPECT_EQ(post::parse_reference_mapping({"H1=2"}, "x").time_column, 1);
  const auto refused = [](const std::vector<std::string>& e, const std::string& needle) {
    const std::string msg = input_error([&] { post::parse_reference_mapping(e, "case.toml:9"); });
    EXPECT_NE(msg.find(needle), std::string::npos) << msg;
    EXPECT_EQ(msg.rfind("case.toml:9", 0), 0u) << msg;
  };
  refused({"H1"}, "'H1' has no '='");
  refused({"=3"}, "has no name");
  refused({"H1=0"}, "is no column number");
  refused({"H1=x"}, "is no column number");
  refused({"H1=2.5"}, "is no column number");
  refused({"H1=2", "H1=3"}, "'H1' is given twice");
  refused({"H1=2", "H2=2"}, "column 2 is mapped twice");
  refused({"H1=1"}, "column 1 is the time");
  refused({"time=1"}, "no reference column is mapped");
  refused({}, "no reference column is mapped");
}

// The MARIN file with the shipped case's mapping: the README's key figures (§4, §5) come out
// under the SPHERIC names, which checks the H1/H3 swap.
TEST(PlotReference, ReadsTheMarinFileWithTheCaseMapping) {
  const auto s = post::read_reference_table(kMarin, spheric_mapping());
  ASSERT_EQ(s.rows(), 7395u);
  EXPECT_NEAR(s.time.front(), 2.193e-5, 1e-12);
  EXPECT_NEAR(s.time.back(), 7.3941, 1e-4);
  ASSERT_EQ(s.columns.size(), 12u);
  const int h1 = s.column("H1"), h3 = s.column("H3"), h2 = s.column("H2"), p1 = s.column("P1");
  ASSERT_GE(h1, 0);
  ASSERT_GE(h3, 0);
  // Arrival (> 5 mm): the gauge at x = 1.488 (H3) at 0.190 s, the one behind the box (H1) at
  // 0.912 s, H2 at 0.354 s.
  EXPECT_NEAR(s.time[first_above(s, h3, 0.005)], 0.190, 0.002);
  EXPECT_NEAR(s.time[first_above(s, h2, 0.005)], 0.354, 0.002);
  EXPECT_NEAR(s.time[first_above(s, h1, 0.005)], 0.912, 0.002);
  EXPECT_NEAR(s.time[first_above(s, p1, 500)], 0.393, 0.001);
  const auto& v1 = s.values[static_cast<std::size_t>(h1)];
  const auto max_at = std::max_element(v1.begin(), v1.end()) - v1.begin();
  EXPECT_NEAR(v1[static_cast<std::size_t>(max_at)], 0.403, 0.001);
  EXPECT_NEAR(s.time[static_cast<std::size_t>(max_at)], 1.607, 0.002);
  EXPECT_NEAR(s.values[static_cast<std::size_t>(s.column("H4"))].front(), 0.5467, 1e-4);
}

TEST(PlotReference, ReadsCommaSeparatedTablesWithHeaderAndComments) {
  const auto dir = test::scratch_dir();
  test::write_text(
      dir / "ref.csv",
      "# a measured gauge\nt,gauge a,gauge b\n\n0, 1, 10\n0.5,2,20\r\n1.0,+3,3e1\n \n");
  const auto s = post::read_reference_table(dir / "ref.csv",
                                            post::parse_reference_mapping({"B=3", "A=2"}, "x"));
  ASSERT_EQ(s.rows(), 3u);
  EXPECT_EQ(s.columns[0].name, "B");
  EXPECT_EQ(s.values[0], (std::vector<double>{10, 20, 30}));
  EXPECT_EQ(s.values[1], (std::vector<double>{1, 2, 3}));
  EXPECT_EQ(s.time, (std::vector<double>{0, 0.5, 1.0}));
}

TEST(PlotReference, RefusesWrongColumnCounts) {
  const auto dir = test::scratch_dir();
  const auto f = dir / "ref.dat";
  const auto mapping = post::parse_reference_mapping({"H1=3"}, "x");
  const auto refused = [&](const std::string& text, const post::ReferenceMapping& m,
                           const std::string& needle) {
    test::write_text(f, text);
    const std::string e = input_error([&] { post::read_reference_table(f, m); });
    EXPECT_NE(e.find(f.string() + ":" + needle), std::string::npos) << e;
    EXPECT_EQ(e.find('\n'), std::string::npos) << e;
  };
  refused("Time H1 H2\n0 1 2\n1 1\n2 1 2\n", mapping,
          "line 3: has 2 columns, the first data row (line 2) has 3");
  refused("0 1\n1 1\n", mapping, "line 1: has 2 columns, the mapping needs column 3 (H1)");
  refused("0 1 2\n1 1 x\n", mapping, "line 2: column 3: 'x' is not a number");
  refused("0 1 2\n-1 1 2\n", mapping, "line 2: time (column 1) is not finite or goes back");
  // The MARIN file has 13 columns: a mapping asking for a 14th names the file and the column.
  const std::string e = input_error(
      [&] { post::read_reference_table(kMarin, post::parse_reference_mapping({"H5=14"}, "x")); });
  EXPECT_NE(e.find("line 2: has 13 columns, the mapping needs column 14 (H5)"), std::string::npos)
      << e;
}

TEST(PlotFilter, MovingAverageMatchesTheDefinition) {
  // Irregular times (a variable time step), NaN holes, 6000 samples: more than the 4096
  // removals after which the running sum is rebuilt.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> step(1e-4, 6e-4), noise(-1, 1);
  std::vector<double> t{0}, v{noise(rng)};
  for (int i = 1; i < 6000; ++i) {
    t.push_back(t.back() + (i % 500 == 0 ? 0.0 : step(rng)));  // a repeated time, too
    v.push_back(i % 97 == 0 ? kNaN : 1e4 + 5e3 * noise(rng));
  }
  for (const double w : {0.5e-3, 5e-3, 0.05}) {
    const auto got = post::moving_average(t, v, w);
    const auto want = brute_average(t, v, w);
    std::size_t empty = 0;
    for (std::size_t i = 0; i < t.size(); ++i) {
      if (std::isnan(want[i])) {  // a NaN sample alone in its window
        ++empty;
        ASSERT_TRUE(std::isnan(got[i])) << "w = " << w << " at sample " << i;
        continue;
      }
      ASSERT_NEAR(got[i], want[i], 1e-9 * 1e4) << "w = " << w << " at sample " << i;
    }
    EXPECT_LT(empty, t.size() / 50);
  }
}

TEST(PlotFilter, MovingAverageOfSimpleSignals) {
  std::vector<double> t, lin, con, step, holes;
  for (int i = 0; i <= 1000; ++i) {  // 1 kHz, 1 s
    t.push_back(i * 1e-3);
    lin.push_back(2 + 3 * t.back());
    con.push_back(1234.5);
    step.push_back(i >= 500 ? 1.0 : 0.0);
    holes.push_back(i >= 100 && i < 200 ? kNaN : 1.0);
  }
  EXPECT_EQ(post::moving_average(t, lin, 0), lin);  // raw: unchanged
  const double w = 5.0001e-3;                       // 5 ms: the sample and 2 on each side
  const auto a = post::moving_average(t, lin, w);
  for (std::size_t i = 2; i + 2 < t.size(); ++i) EXPECT_NEAR(a[i], lin[i], 1e-12);
  EXPECT_NEAR(a[0], 2 + 3 * 1e-3, 1e-12);  // the window cut at the start: samples 0, 1, 2
  for (double c : post::moving_average(t, con, 0.02)) EXPECT_NEAR(c, 1234.5, 1e-9);
  const auto s = post::moving_average(t, step, w);
  EXPECT_EQ(s[497], 0.0);
  EXPECT_NEAR(s[498], 0.2, 1e-12);
  EXPECT_NEAR(s[500], 0.6, 1e-12);
  EXPECT_EQ(s[502], 1.0);
  const auto h = post::moving_average(t, holes, w);
  EXPECT_EQ(h[99], 1.0);            // the NaN neighbours do not count
  EXPECT_TRUE(std::isnan(h[150]));  // no finite sample in the window
  EXPECT_EQ(h[200], 1.0);
  EXPECT_THROW(post::moving_average(t, con, -1), Error);
  EXPECT_THROW(post::moving_average(t, {1.0}, 1), Error);
}

TEST(PlotFilter, StatesTheFilter) {
  EXPECT_EQ(post::filter_text(0, true), "raw signals, no filter");
  EXPECT_EQ(post::filter_text(0.005, true), "filter: 5 ms centred moving average on both signals");
  EXPECT_EQ(post::filter_text(0.0125, false),
            "filter: 12.5 ms centred moving average on the simulation");
}

namespace {

/// A SPHERIC-like request: H1-H4, P1-P8 (P8 all NaN, P7 constant), tank and box forces, and
/// the reference of `ref` (time, H1, P1 as columns 1, 2, 3).
post::PlotRequest spheric_request(const fs::path& dir, double filter) {
  std::vector<std::string> cols;
  for (int i = 1; i <= 4; ++i) cols.push_back("H" + std::to_string(i) + " [m]");
  for (int i = 1; i <= 8; ++i) cols.push_back("P" + std::to_string(i) + " [Pa]");
  post::PlotRequest rq;
  rq.probes = post::read_csv_series(
      write_series(dir / "probes.csv", cols, 200, 0.01, [](std::size_t c, double t) {
        return c == 11 ? kNaN : c == 10 ? 0.0 : c + t;
      }));
  rq.forces = post::read_csv_series(write_series(
      dir / "forces.csv",
      {"tank_Fx [N]", "tank_Fy [N]", "tank_Fz [N]", "box_Fx [N]", "box_Fy [N]", "box_Fz [N]"}, 200,
      0.01, [](std::size_t c, double t) { return -1.0 * c * t; }));
  test::write_text(dir / "ref.dat",
                   "Time (s) H1 (m) P1 (Pa)\n-1 0 0\n0.5 0.1 100\n1.2 0.2 200\n3 0.3 300\n");
  rq.reference = post::read_reference_table(
      dir / "ref.dat", post::parse_reference_mapping({"H1=2", "P1=3"}, "case.toml:3"));
  rq.reference_label = "MARIN experiment";
  rq.reference_origin = "case.toml:3";
  rq.filter = filter;
  rq.run_label = "spheric-test2";
  return rq;
}

const post::Page* page(const post::PlotSet& set, const std::string& image) {
  for (const auto& p : set.pages)
    if (p.image == image) return &p;
  return nullptr;
}

const std::string& file_text(const post::PlotSet& set, const std::string& name) {
  for (const auto& f : set.files)
    if (f.name == name) return f.text;
  static const std::string none;
  ADD_FAILURE() << "no file " << name;
  return none;
}

}  // namespace

TEST(PlotSet, SphericPagesPanelsAndReference) {
  const auto set = post::make_plot_set(spheric_request(test::scratch_dir(), 0.025));
  EXPECT_EQ(set.t_begin, 0.0);
  EXPECT_NEAR(set.t_end, 1.99, 1e-12);
  ASSERT_EQ(set.pages.size(), 4u);
  const auto* h = page(set, "heights.png");
  const auto* p = page(set, "pressures.png");
  ASSERT_TRUE(h && p && page(set, "forces-tank.png") && page(set, "forces-box.png"));
  EXPECT_EQ(h->rows, 2);
  EXPECT_EQ(h->cols, 2);
  EXPECT_FALSE(h->columns_first);
  EXPECT_EQ(p->rows, 4);
  EXPECT_EQ(p->cols, 2);
  EXPECT_TRUE(p->columns_first);  // P1-P4 down the left column, P5-P8 down the right
  EXPECT_EQ(h->title,
            "spheric-test2: water heights against MARIN experiment — filter: 25 ms centred "
            "moving average on both signals");
  // H1: the reference (simulation.dat has time then H1..P8; reference.dat time, H1, P1).
  const auto& h1 = h->panels[0];
  EXPECT_EQ(h1.title, "H1");
  EXPECT_EQ(h1.ylabel, "H1 [m]");
  ASSERT_EQ(h1.curves.size(), 2u);
  EXPECT_TRUE(h1.curves[0].reference);
  EXPECT_EQ(h1.curves[0].data_file, "reference.dat");
  EXPECT_EQ(h1.curves[0].column, 2);
  EXPECT_EQ(h1.curves[0].title, "MARIN experiment");
  EXPECT_EQ(h1.curves[1].data_file, "simulation.dat");
  EXPECT_EQ(h1.curves[1].column, 2);
  EXPECT_EQ(h->panels[1].curves.size(), 1u);    // H2: no reference
  EXPECT_EQ(p->panels[0].curves[0].column, 3);  // P1 in reference.dat
  EXPECT_EQ(p->panels[0].curves[1].column, 6);  // P1 in simulation.dat
  // P7 constant: a fixed y range; P8 all NaN: no curve, said in the title.
  ASSERT_TRUE(p->panels[6].fixed_yrange.has_value());
  EXPECT_LT(p->panels[6].fixed_yrange->first, 0.0);
  EXPECT_TRUE(p->panels[7].curves.empty());
  EXPECT_EQ(p->panels[7].empty_curves, (std::vector<std::string>{"sph-solve"}));
  const auto* box = page(set, "forces-box.png");
  ASSERT_EQ(box->panels.size(), 3u);
  EXPECT_EQ(box->panels[2].title, "box: Fz");
  EXPECT_EQ(box->panels[2].ylabel, "box_Fz [N]");
  EXPECT_EQ(box->panels[2].curves[0].data_file, "forces.dat");
  EXPECT_EQ(box->panels[2].curves[0].column, 7);
  EXPECT_EQ(box->title,
            "spheric-test2: force on body 'box' — filter: 25 ms centred moving average on the "
            "simulation");

  // The script draws every page, says the filter and names the data.
  const auto& gp = file_text(set, "plots.gp");
  for (const auto* img : {"heights.png", "pressures.png", "forces-tank.png", "forces-box.png"})
    EXPECT_NE(gp.find(std::string("set output \"") + img + "\""), std::string::npos) << img;
  EXPECT_NE(gp.find("set multiplot layout 4,2 columnsfirst"), std::string::npos);
  EXPECT_NE(gp.find("\"reference.dat\" using 1:2 with @ref_style title \"MARIN experiment\""),
            std::string::npos)
      << gp;
  EXPECT_NE(gp.find("# filter: 25 ms centred moving average on both signals"), std::string::npos);
  EXPECT_NE(gp.find("P8 (no valid samples: sph-solve)"), std::string::npos);
  EXPECT_NE(gp.find("set xrange [0:1.99]"), std::string::npos);

  // The data files hold the filtered signals (25 ms: a sample and its two neighbours): H1 = t,
  // H2 = 1 + t are linear, so their centred average is themselves inside the series; at the
  // first row the cut window gives the mean of t = 0 and 0.01.
  const auto& sim = file_text(set, "simulation.dat");
  EXPECT_NE(sim.find("# 1: time [s]  2: H1 [m]  3: H2 [m]"), std::string::npos)
      << sim.substr(0, 300);
  EXPECT_NE(sim.find("\n0.5 0.5 1.5 2.5 "), std::string::npos);
  EXPECT_NE(sim.find("\n0 0.005 1.005 2.005 "), std::string::npos);
  EXPECT_NE(sim.find(" NaN\n"), std::string::npos);
  // reference.dat: the rows in the run's time range and one beyond each end.
  const auto& ref = file_text(set, "reference.dat");
  EXPECT_NE(ref.find("\n-1 0 0\n0.5 0.1 100\n1.2 0.2 200\n3 0.3 300\n"), std::string::npos) << ref;
}

TEST(PlotSet, RawWithoutReferenceAndVelocityPanels) {
  const auto dir = test::scratch_dir();
  post::PlotRequest rq;
  std::vector<std::string> cols{"gauge [m]", "u_x [m/s]", "u_y [m/s]", "u_z [m/s]", "T [K]"};
  for (int i = 0; i < 10; ++i) cols.push_back("p" + std::to_string(i) + " [Pa]");
  rq.probes = post::read_csv_series(write_series(dir / "probes.csv", cols, 20, 0.1,
                                                 [](std::size_t c, double t) { return c * t; }));
  const auto set = post::make_plot_set(rq);
  std::vector<std::string> images;
  for (const auto& p : set.pages) images.push_back(p.image);
  EXPECT_EQ(images, (std::vector<std::string>{"heights.png", "velocities.png", "probes-K.png",
                                              "pressures-1.png", "pressures-2.png"}));
  const auto* v = page(set, "velocities.png");
  ASSERT_EQ(v->panels.size(), 1u);
  EXPECT_EQ(v->panels[0].title, "u");
  ASSERT_EQ(v->panels[0].curves.size(), 3u);
  EXPECT_EQ(v->panels[0].curves[2].title, "u_z");
  EXPECT_EQ(page(set, "pressures-1.png")->panels.size(), 8u);
  EXPECT_EQ(page(set, "pressures-2.png")->panels.size(), 2u);
  EXPECT_EQ(page(set, "pressures-2.png")->title, "pressures (2/2) — raw signals, no filter");
  for (const auto& f : set.files) EXPECT_NE(f.name, "reference.dat");
  EXPECT_EQ(file_text(set, "plots.gp").find("reference.dat"), std::string::npos);
}

TEST(PlotSet, RefusesAReferenceNamingNoRunColumn) {
  auto rq = spheric_request(test::scratch_dir(), 0);
  rq.reference->columns[1].name = "P9";
  const std::string m = input_error([&] { post::make_plot_set(rq); });
  EXPECT_EQ(m.rfind("case.toml:3: reference signal 'P9' is no column of probes.csv", 0), 0u) << m;
  EXPECT_NE(m.find("map the reference columns"), std::string::npos) << m;
}
