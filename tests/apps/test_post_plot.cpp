// End-to-end tests of sph-post plot: a synthetic run folder whose out/probes.csv and
// out/forces.csv are written by io::CsvSeries (the solver's own writer), plotted as a user
// does, the PNGs read back with VTK's PNG reader. The SPHERIC acceptance: PNG plots of H1-H4
// and P1-P8 against the MARIN data (the file the case ships), made by one command.
#include "sphworks/io/csv_series.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGReader.h>
#include <vtkPointData.h>
#include <vtkUnsignedCharArray.h>

#include <cmath>
#include <fstream>
#include <sstream>

namespace fs = std::filesystem;
using namespace sphworks;
using sphworks::test::quote;
using sphworks::test::run;

namespace {

std::string post_exe() { return quote(test::app("sph-post")); }
fs::path spheric_case() { return test::source_dir() / "cases/spheric-test2/case.toml"; }

/// A run folder as sph-solve leaves it (out/probes.csv, out/forces.csv), `rows` samples every
/// 1 ms of dam-break-like signals.
fs::path make_run(const fs::path& dir, const std::vector<std::string>& probes,
                  const std::vector<std::string>& bodies, int rows) {
  fs::create_directories(dir / "out");
  {
    io::CsvSeries csv(dir / "out" / "probes.csv", probes);
    std::vector<double> row(probes.size());
    for (int k = 0; k < rows; ++k) {
      const double t = k * 1e-3;
      for (std::size_t c = 0; c < probes.size(); ++c) {
        const bool height = probes[c].find("[m]") != std::string::npos;
        row[c] =
            height
                ? 0.3 + 0.2 * std::sin(2 * t + static_cast<double>(c))
                : 5000 * std::exp(-std::pow((t - 0.4 - 0.05 * static_cast<double>(c)) / 0.05, 2)) +
                      200 * std::sin(150 * t);
      }
      csv.add_row(k, t, row);
    }
  }
  std::vector<std::string> cols;
  for (const auto& b : bodies)
    for (const char* a : {"_Fx [N]", "_Fy [N]", "_Fz [N]"}) cols.push_back(b + a);
  io::CsvSeries csv(dir / "out" / "forces.csv", cols);
  std::vector<double> row(cols.size());
  for (int k = 0; k < rows; ++k) {
    const double t = k * 1e-3;
    for (std::size_t c = 0; c < cols.size(); ++c)
      row[c] = -100.0 * static_cast<double>(c + 1) * t * t;
    csv.add_row(k, t, row);
  }
  return dir;
}

std::vector<std::string> spheric_probes() {
  std::vector<std::string> p;
  for (int i = 1; i <= 4; ++i) p.push_back("H" + std::to_string(i) + " [m]");
  for (int i = 1; i <= 8; ++i) p.push_back("P" + std::to_string(i) + " [Pa]");
  return p;
}

struct Png {
  int width = 0, height = 0;
  std::size_t blue = 0;  ///< pixels of the simulation's colour (#1f5fbf)
  std::size_t dark = 0;  ///< pixels of the reference's colour (#202020) below the page title
};

/// Checks the PNG signature and size, reads the image with VTK and counts curve pixels.
Png read_png(const fs::path& file) {
  Png png;
  EXPECT_TRUE(fs::is_regular_file(file)) << file;
  if (!fs::is_regular_file(file)) return png;
  EXPECT_GT(fs::file_size(file), 10000u) << file;
  std::ifstream in(file, std::ios::binary);
  char sig[8] = {};
  in.read(sig, 8);
  EXPECT_EQ(std::string(sig, 8), std::string("\x89PNG\r\n\x1a\n", 8)) << file;
  vtkNew<vtkPNGReader> reader;
  EXPECT_NE(reader->CanReadFile(file.c_str()), 0) << file;
  reader->SetFileName(file.c_str());
  reader->Update();
  vtkImageData* image = reader->GetOutput();
  int dims[3];
  image->GetDimensions(dims);
  png.width = dims[0];
  png.height = dims[1];
  auto* px = vtkUnsignedCharArray::SafeDownCast(image->GetPointData()->GetScalars());
  EXPECT_NE(px, nullptr) << file;
  if (!px) return png;
  const int n = px->GetNumberOfComponents();
  EXPECT_GE(n, 3);
  const auto near = [](const unsigned char* p, int r, int g, int b) {
    return std::abs(p[0] - r) <= 12 && std::abs(p[1] - g) <= 12 && std::abs(p[2] - b) <= 12;
  };
  for (vtkIdType i = 0; i < px->GetNumberOfTuples(); ++i) {
    const unsigned char* p = px->GetPointer(i * n);
    const bool title = i / png.width >= png.height - 50;  // VTK's rows go up from the bottom
    png.blue += near(p, 0x1f, 0x5f, 0xbf);
    png.dark += !title && near(p, 0x20, 0x20, 0x20);
  }
  return png;
}

/// Column `name` of a data file the command wrote ("# 1: time [s]  2: H1 [m] ..."): the rows
/// as (time, value).
std::vector<std::pair<double, double>> data_column(const fs::path& file, const std::string& name) {
  std::ifstream in(file);
  std::string line;
  int column = -1;
  std::vector<std::pair<double, double>> out;
  while (std::getline(in, line)) {
    if (line.rfind("# 1: ", 0) == 0) {
      const auto at = line.find(": " + name + " ");
      if (at == std::string::npos) continue;
      const auto start = line.rfind("  ", at);
      column = std::stoi(line.substr(start + 2, at - start - 2));
      continue;
    }
    if (line.empty() || line[0] == '#' || column < 0) continue;
    std::istringstream s(line);
    std::vector<double> v;
    for (std::string w; s >> w;) v.push_back(w == "NaN" ? std::nan("") : std::stod(w));
    out.emplace_back(v[0], v[static_cast<std::size_t>(column - 1)]);
  }
  EXPECT_GE(column, 2) << name << " in " << file;
  return out;
}

std::pair<double, double> maximum(const std::vector<std::pair<double, double>>& v) {
  std::pair<double, double> m{0, -INFINITY};
  for (const auto& p : v)
    if (p.second > m.second) m = p;
  return m;
}

bool has_staging(const fs::path& dir) {
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename().string().rfind(".plot-staging", 0) == 0) return true;
  return false;
}

}  // namespace

TEST(SphPostPlot, SphericProbesAgainstMarinInOneCommand) {
  const auto run_dir = make_run(test::scratch_dir(), spheric_probes(), {"tank", "box"}, 2500);
  const auto r = run(post_exe() + " plot " + quote(run_dir) + " --case " + quote(spheric_case()));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const fs::path out = run_dir / "post" / "plots";
  for (const char* png : {"heights.png", "pressures.png", "forces-tank.png", "forces-box.png"})
    EXPECT_NE(r.output.find((out / png).string()), std::string::npos) << png << r.output;
  EXPECT_NE(r.output.find("filter: 5 ms centred moving average on both signals"), std::string::npos)
      << r.output;
  const Png heights = read_png(out / "heights.png");
  EXPECT_EQ(heights.width, 1300);  // 2 x 2 panels
  EXPECT_EQ(heights.height, 740);
  const Png pressures = read_png(out / "pressures.png");
  EXPECT_EQ(pressures.width, 1300);  // 4 x 2 panels
  EXPECT_EQ(pressures.height, 1400);
  const Png box = read_png(out / "forces-box.png");
  EXPECT_EQ(box.width, 1100);  // Fx, Fy, Fz stacked
  EXPECT_EQ(box.height, 1070);
  EXPECT_GT(heights.blue, 1000u);  // measured 1644, 2x2 panels
  EXPECT_GT(pressures.blue, 2000u);
  EXPECT_GT(box.blue, 700u);
  EXPECT_FALSE(has_staging(out));

  // The script states the reference and the filter, and an engineer can rerun it.
  const std::string gp = test::read_text(out / "plots.gp");
  EXPECT_NE(gp.find("against MARIN experiment"), std::string::npos);
  EXPECT_NE(gp.find("# filter: 5 ms centred moving average on both signals"), std::string::npos);
  fs::remove(out / "heights.png");
  const auto again = run("cd " + quote(out) + " && gnuplot plots.gp");
  EXPECT_EQ(again.exit_code, 0) << again.output;
  EXPECT_EQ(read_png(out / "heights.png").width, 1300);

  // The reference behind H1 is the MARIN column of the gauge behind the box (column 12, its
  // label "H3"): maximum 0.403 m at 1.607 s (README §5); H3 is column 10 (0.19 s arrival).
  const auto h1 = maximum(data_column(out / "reference.dat", "H1"));
  EXPECT_NEAR(h1.second, 0.40, 0.01);
  EXPECT_NEAR(h1.first, 1.607, 0.02);
  const auto h3 = data_column(out / "reference.dat", "H3");
  double arrival = NAN;
  for (const auto& [t, v] : h3)
    if (v > 0.005) {
      arrival = t;
      break;
    }
  EXPECT_NEAR(arrival, 0.19, 0.005);
  // The reference is cropped to the run's time range (one row beyond each end).
  const auto p1 = data_column(out / "reference.dat", "P1");
  ASSERT_FALSE(p1.empty());
  EXPECT_LT(p1.back().first, 2.502);
  EXPECT_GT(p1.back().first, 2.499);

  // The same run without the case: no reference, fewer dark pixels (the MARIN curves), the
  // simulation drawn the same.
  const fs::path bare = run_dir / "bare";
  const auto r2 = run(post_exe() + " plot " + quote(run_dir) + " --out " + quote(bare));
  ASSERT_EQ(r2.exit_code, 0) << r2.output;
  const Png bare_heights = read_png(bare / "heights.png");
  EXPECT_GT(heights.dark, bare_heights.dark + 400) << heights.dark << " " << bare_heights.dark;
  EXPECT_FALSE(fs::exists(bare / "reference.dat"));
  EXPECT_NE(test::read_text(bare / "plots.gp").find("# raw signals, no filter"), std::string::npos);
}

TEST(SphPostPlot, FilterOptionAndOutFolder) {
  const auto run_dir = make_run(test::scratch_dir(), spheric_probes(), {"box"}, 2000);
  const fs::path out = run_dir / "elsewhere";
  const auto r = run(post_exe() + " plot -q " + quote(run_dir) + " --case " +
                     quote(spheric_case()) + " --filter-ms 0 --out " + quote(out));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_FALSE(fs::exists(run_dir / "post"));
  const std::string gp = test::read_text(out / "plots.gp");
  EXPECT_NE(gp.find("against MARIN experiment — raw signals, no filter"), std::string::npos);
  EXPECT_EQ(gp.find("moving average"), std::string::npos);
  // Raw: the MARIN sample itself, 11,239 Pa at 0.415 s (README §5).
  const auto p1 = maximum(data_column(out / "reference.dat", "P1"));
  EXPECT_NEAR(p1.second, 11239, 1);
  EXPECT_NEAR(p1.first, 0.415, 0.001);
  const auto r50 = run(post_exe() + " plot -q " + quote(run_dir) + " --case " +
                       quote(spheric_case()) + " --filter-ms 50 --out " + quote(out));
  ASSERT_EQ(r50.exit_code, 0) << r50.output;
  // 50 ms: the peak of the MARIN P1 averaged over 0.39-0.44 s (computed from the file).
  EXPECT_NEAR(maximum(data_column(out / "reference.dat", "P1")).second, 9144.9, 1);
  EXPECT_NE(test::read_text(out / "plots.gp").find("filter: 50 ms centred moving average"),
            std::string::npos);
}

TEST(SphPostPlot, RunWithoutReference) {
  const auto run_dir =
      make_run(test::scratch_dir(),
               {"level [m]", "centre_x [m/s]", "centre_y [m/s]", "centre_z [m/s]"}, {"tank"}, 600);
  // A shipped case without reference data.
  const auto r = run(post_exe() + " plot " + quote(run_dir) + " --case " +
                     quote(test::source_dir() / "cases/hydrostatic-tank/case.toml"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const fs::path out = run_dir / "post" / "plots";
  const Png level = read_png(out / "heights.png");
  EXPECT_EQ(level.width, 1100);  // one panel
  EXPECT_EQ(level.height, 500);
  EXPECT_GT(read_png(out / "velocities.png").blue, 300u);
  EXPECT_EQ(read_png(out / "forces-tank.png").height, 1070);
  EXPECT_FALSE(fs::exists(out / "reference.dat"));
  EXPECT_NE(test::read_text(out / "plots.gp").find("raw signals, no filter"), std::string::npos);
}

TEST(SphPostPlot, BadInputIsOneLineAndKeepsEarlierPlots) {
  const auto dir = test::scratch_dir();
  const auto run_dir = make_run(dir / "run", spheric_probes(), {"box"}, 1000);
  const std::string cmd = post_exe() + " plot " + quote(run_dir) + " ";
  ASSERT_EQ(run(cmd + "--case " + quote(spheric_case())).exit_code, 0);
  const fs::path heights = run_dir / "post" / "plots" / "heights.png";
  const std::string before = test::read_text(heights);
  ASSERT_GT(before.size(), 10000u);

  const fs::path empty = dir / "empty";
  fs::create_directories(empty / "out");
  test::expect_one_line_input_error(run(post_exe() + " plot " + quote(empty)),
                                    {(empty / "out" / "probes.csv").string(), "file not found"});
  test::expect_one_line_input_error(run(post_exe() + " plot " + quote(dir / "nowhere")),
                                    {"nowhere", "is no folder"});

  // A reference file with 12 columns where the case maps 13; then a ragged one.
  std::string twelve = "Time P1 P2 P3 P4 P5 P6 P7 P8 H1 H2 H3\n";
  for (int k = 0; k < 5; ++k) twelve += std::to_string(k * 0.1) + " 1 2 3 4 5 6 7 8 9 10 11\n";
  test::write_text(dir / "twelve.dat", twelve);
  test::expect_one_line_input_error(
      run(cmd + "--case " + quote(spheric_case()) + " --reference " + quote(dir / "twelve.dat")),
      {(dir / "twelve.dat").string() + ":line 2",
       "has 12 columns, the mapping needs column 13 (H4)"});
  test::write_text(dir / "ragged.dat", "0 1 2\n0.1 1 2\n0.2 1\n");
  test::expect_one_line_input_error(
      run(cmd + "--reference " + quote(dir / "ragged.dat") + " --reference-columns H1=2,H2=3"),
      {"ragged.dat:line 3", "has 2 columns, the first data row (line 1) has 3"});
  test::write_text(dir / "good.dat", "0 1 2\n0.1 1 2\n0.2 1 2\n");
  test::expect_one_line_input_error(
      run(cmd + "--reference " + quote(dir / "good.dat") + " --reference-columns H9=2"),
      {"--reference-columns", "reference signal 'H9' is no column of probes.csv"});
  test::expect_one_line_input_error(run(cmd + "--reference " + quote(dir / "ragged.dat")),
                                    {"ragged.dat", "no column mapping"});
  test::expect_one_line_input_error(
      run(cmd + "--case " + quote(spheric_case()) + " --reference-columns H1=x"),
      {"--reference-columns", "'x' is no column number"});
  test::expect_one_line_input_error(run(cmd + "--filter-ms -1"), {"--filter-ms"});
  test::expect_one_line_input_error(
      run(cmd + "--case " + quote(spheric_case()) + " --set post.plot.moving_average=-1"),
      {"post.plot.moving_average"});
  // A damaged probes.csv: a row with a missing column before the last one.
  std::string probes = test::read_text(run_dir / "out" / "probes.csv");
  const auto third = probes.find('\n', probes.find('\n', probes.find('\n') + 1) + 1);
  const fs::path damaged = dir / "damaged";
  fs::create_directories(damaged / "out");
  test::write_text(damaged / "out" / "probes.csv",
                   probes.substr(0, third) + "\n5,0.005\n" + probes.substr(third + 1));
  test::expect_one_line_input_error(run(post_exe() + " plot " + quote(damaged)),
                                    {"probes.csv:line 4", "has 2 columns, the header 14"});
  EXPECT_EQ(test::read_text(heights), before);
}

TEST(SphPostPlot, MissingGnuplotNamesThePackage) {
  const auto run_dir = make_run(test::scratch_dir(), spheric_probes(), {"box"}, 500);
  ASSERT_EQ(run(post_exe() + " plot -q " + quote(run_dir)).exit_code, 0);
  const fs::path out = run_dir / "post" / "plots";
  const std::string before = test::read_text(out / "pressures.png");
  // Absolute path to sph-post, a PATH without gnuplot.
  const auto r = run("env PATH=" + quote(run_dir / "no-bin") + " " + post_exe() + " plot " +
                     quote(run_dir) + " --filter-ms 3");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  const auto at = r.output.find("error: ");
  ASSERT_NE(at, std::string::npos) << r.output;
  EXPECT_EQ(test::count_lines(r.output.substr(at)), 1) << r.output;
  EXPECT_NE(r.output.find("gnuplot not found"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("gnuplot-nox"), std::string::npos) << r.output;
  // Nothing replaced: the plots and the script of the earlier run stay.
  EXPECT_EQ(test::read_text(out / "pressures.png"), before);
  EXPECT_NE(test::read_text(out / "plots.gp").find("raw signals"), std::string::npos);
  EXPECT_FALSE(has_staging(out));
}
