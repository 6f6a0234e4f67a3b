#include "sphworks/pipeline/summary.hpp"

#include "sphworks/core/error.hpp"
#include "sphworks/io/atomic_file.hpp"
#include "sphworks/pipeline/process.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace sphworks::pipeline {

namespace {

// One CSV line at its commas (no quoted commas: the callers read rows of numbers and plain
// names only).
std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  for (std::string c; std::getline(ss, c, ',');) out.push_back(c);
  return out;
}

// A run's post/summary.csv (sph-post summary): its headings and values; empty when absent.
std::pair<std::vector<std::string>, std::vector<std::string>> run_row(
    const std::filesystem::path& run_dir) {
  std::ifstream in(run_dir / "post" / "summary.csv");
  std::string head, values;
  if (!std::getline(in, head) || !std::getline(in, values)) return {};
  auto h = split_csv(head), v = split_csv(values);
  if (h.size() != v.size()) return {};
  return {h, v};
}

}  // namespace

void write_sweep_summary(const std::filesystem::path& file, const std::vector<SweepPoint>& points,
                         const std::vector<Result>& results) {
  // The runs' own summaries (sph-post summary), their headings in order of first appearance.
  std::vector<std::pair<std::vector<std::string>, std::vector<std::string>>> rows;
  std::vector<std::string> metrics;
  for (std::size_t i = 0; i < points.size() && i < results.size(); ++i) {
    rows.push_back(run_row(results[i].run_dir));
    for (const auto& h : rows.back().first)
      if (std::find(metrics.begin(), metrics.end(), h) == metrics.end()) metrics.push_back(h);
  }
  io::AtomicFile out_file(file);
  {
    std::ofstream out(out_file.temp_path());
    out << "run";
    if (!points.empty())
      for (const auto& [key, value] : points.front().values) out << "," << key;
    out << ",exit code";
    for (const auto& s : stage_names()) out << "," << s << ",seconds " << s;
    for (const auto& m : metrics) out << "," << m;
    out << "\n";
    for (std::size_t i = 0; i < points.size() && i < results.size(); ++i) {
      out << points[i].label;
      for (const auto& [key, value] : points[i].values)
        out << "," << (value.find(',') == std::string::npos ? value : "\"" + value + "\"");
      out << "," << results[i].exit_code;
      for (const auto& s : stage_names()) {
        std::string action = "not run";
        double seconds = 0;
        for (const auto& st : results[i].stages)
          if (st.name == s) {
            action = st.exit_code ? "failed" : st.action;
            seconds = st.seconds;
          }
        out << "," << action << "," << seconds;
      }
      for (const auto& m : metrics) {
        const auto& [h, v] = rows[i];
        const auto it = std::find(h.begin(), h.end(), m);
        out << "," << (it == h.end() ? "" : v[static_cast<std::size_t>(it - h.begin())]);
      }
      out << "\n";
    }
    if (!out) throw InputError(file.string() + ": cannot write the sweep summary");
  }
  out_file.commit();
}

bool plot_sweep_summary(const std::filesystem::path& csv, const std::filesystem::path& png,
                        const std::vector<SweepPoint>& points, std::string& why) {
  if (points.empty() || points.front().values.empty()) {
    why = "no sweep";
    return false;
  }
  std::vector<double> x;
  for (const auto& p : points) {
    char* end = nullptr;
    const std::string& v = p.values.front().second;
    x.push_back(std::strtod(v.c_str(), &end));
    if (end == v.c_str() || *end != '\0') {
      why = "the swept values of " + p.values.front().first + " are not numbers";
      return false;
    }
  }
  // The columns of summary.csv (written just before) that are worth a panel.
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> head = split_csv(line);
  // A column is worth a panel when some run has a number in it (the swept values are numbers
  // here, so no row holds a quoted comma).
  std::vector<bool> has_number(head.size(), false);
  while (std::getline(in, line)) {
    const auto cells = split_csv(line);
    for (std::size_t k = 0; k < cells.size() && k < head.size(); ++k) {
      char* end = nullptr;
      const double v = std::strtod(cells[k].c_str(), &end);
      if (end != cells[k].c_str() && *end == '\0' && std::isfinite(v)) has_number[k] = true;
    }
  }
  std::vector<std::size_t> panels;
  bool pressure = false;
  for (std::size_t i = 0; i < head.size(); ++i) {
    const std::string& h = head[i];
    if (!has_number[i]) continue;
    const bool is_pressure = h.size() > 9 && h.compare(h.size() - 9, 9, " max [Pa]") == 0;
    if (h == "throw distance [m]" || h == "take-off angle [deg]" ||
        h == "discharge coefficient [-]" ||
        h == "head over the crest [m]" || (is_pressure && !pressure)) {
      panels.push_back(i + 1);  // gnuplot counts columns from 1
      pressure = pressure || is_pressure;
    }
  }
  if (panels.empty()) {
    why = "no run has a result to plot yet (throw distance, discharge coefficient, head, "
          "pressure: sph-post summary's columns)";
    return false;
  }
  // gnuplot reads the CSV itself; the swept value is column 2 (quoted: a string column).
  const std::filesystem::path gp = png.parent_path() / (png.stem().string() + ".gp");
  {
    std::ofstream g(gp);
    g << "# Redraw with: gnuplot " << gp.filename().string() << "\n"
      << "set terminal pngcairo size 900," << 300 * panels.size() << " font \"sans,10\"\n"
      << "set termoption noenhanced\n"  // key names hold underscores
      << "set output '" << png.filename().string() << "'\n"
      << "set datafile separator ','\nset datafile missing 'nan'\nset key off\nset grid\n"
      << "set multiplot layout " << panels.size() << ",1 title 'sweep of "
      << points.front().values.front().first << "'\n"
      << "set xlabel '" << points.front().values.front().first << "'\n";
    for (const std::size_t c : panels)
      g << "set ylabel '" << head[c - 1] << "'\nplot '" << csv.filename().string()
        << "' every ::1 using (column(2)):" << c << " with linespoints pt 7\n";
    g << "unset multiplot\n";
  }
  // gnuplot runs in the sweep's folder, where the script names its files.
  const auto dir = std::filesystem::absolute(png.parent_path());
  const auto log = dir / (png.stem().string() + ".gnuplot.log");
  std::filesystem::remove(log);
  ChildOutcome outcome;
  const auto cwd = std::filesystem::current_path();
  try {
    std::filesystem::current_path(dir);
    outcome = run_child({"gnuplot", gp.filename().string()}, log, true, nullptr);
    std::filesystem::current_path(cwd);
  } catch (const std::exception& e) {
    std::filesystem::current_path(cwd);
    why = e.what();
    return false;
  }
  if (outcome.exit_code != 0) {
    why = "gnuplot failed (exit " + std::to_string(outcome.exit_code) + "); see " + log.string() +
          " (install gnuplot-nox)";
    return false;
  }
  return true;
}

}  // namespace sphworks::pipeline
