#include "sphworks/post/run_summary.hpp"

#include "sphworks/core/error.hpp"
#include "sphworks/geometry/spillway.hpp"
#include "sphworks/io/atomic_file.hpp"
#include "sphworks/post/jet.hpp"
#include "sphworks/post/plot.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

namespace fs = std::filesystem;

namespace sphworks::post {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

bool in_window(double t, const std::pair<double, double>& w) {
  return !std::isnan(w.first) && t >= w.first - 1e-12 && t <= w.second + 1e-12;
}

// Mean, maximum and minimum of the finite values of a column inside the window.
struct Stats {
  double mean = kNaN, max = kNaN, min = kNaN;
};
// `only_with`: a column that must be finite too (the jet's take-off over the snapshots with a
// landing, those of its throw distance); -1 for none. A missing column (-1) gives NaN.
Stats stats(const Series& s, int column, const std::pair<double, double>& w, int only_with = -1) {
  Stats r;
  if (column < 0) return r;
  double sum = 0;
  int n = 0;
  for (std::size_t i = 0; i < s.rows(); ++i) {
    const double v = s.values[column][i];
    if (!in_window(s.time[i], w) || !std::isfinite(v)) continue;
    if (only_with >= 0 && !std::isfinite(s.values[only_with][i])) continue;
    sum += v;
    ++n;
    r.max = n == 1 ? v : std::max(r.max, v);
    r.min = n == 1 ? v : std::min(r.min, v);
  }
  if (n) r.mean = sum / n;
  return r;
}

int require_column(const Series& s, const std::string& name, const std::string& key) {
  const int c = s.column(name);
  if (c < 0)
    throw InputError(input_message(s.file.string(), key, "no column '" + name + "'",
                                   "run the stage that writes it again (sph-run --force solve)"));
  return c;
}

std::string number(double v) {
  if (!std::isfinite(v)) return "nan";
  std::ostringstream o;
  o.precision(8);
  o << v;
  return o.str();
}

}  // namespace

SummaryOptions summary_options(const io::CaseConfig& c) {
  SummaryOptions o;
  if (c.has("post.summary.spillway")) o.spillway = c.string("post.summary.spillway");
  if (c.has("post.summary.head_probe")) o.head_probe = c.string("post.summary.head_probe");
  if (c.has("post.summary.section")) o.section = c.string("post.summary.section");
  if (c.has("post.summary.jet")) {
    o.jet = c.string("post.summary.jet");
    const Vec3 g = c.vec3("fluid.gravity");
    if (g.norm() > 0)
      o.launch_angle = elevation(lip_from_case(c, o.jet).direction, -g.normalized());
  }
  o.pressure_probes = c.strings("post.summary.pressure_probes");
  o.variation = c.real("post.summary.head_variation");
  o.min_window = c.real("post.summary.min_window");
  o.gravity = c.vec3("fluid.gravity").norm();
  return o;
}

std::pair<double, double> steady_window(const std::vector<double>& time,
                                        const std::vector<double>& head, double crest,
                                        double variation, double min_window) {
  const std::pair<double, double> none{kNaN, kNaN};
  if (time.empty()) return none;
  std::size_t first = time.size();
  double lo = std::numeric_limits<double>::infinity(), hi = -lo, sum = 0;
  for (std::size_t k = time.size(); k-- > 0;) {
    const double h = head[k] - crest;
    if (!std::isfinite(h) || !(h > 0)) break;
    const double nlo = std::min(lo, h), nhi = std::max(hi, h), nsum = sum + h;
    const double mean = nsum / static_cast<double>(time.size() - k);
    if (nhi - nlo > variation * mean) break;
    lo = nlo;
    hi = nhi;
    sum = nsum;
    first = k;
  }
  if (first >= time.size() || time.back() - time[first] < min_window) return none;
  return {time[first], time.back()};
}

SummaryRow summarize_run(const fs::path& run_dir, const SummaryOptions& o,
                         const io::CaseConfig& config, Log& log) {
  SummaryRow row;
  const fs::path out = run_dir / "out", post = run_dir / "post";
  std::pair<double, double> window{kNaN, kNaN};
  double crest = kNaN, width = kNaN, head = kNaN;
  if (!o.spillway.empty()) {
    const auto marks = geometry::spillway_landmarks(config, o.spillway);
    crest = marks.crest.z();
    width = (marks.lip[1] - marks.lip[0]).norm();
  }
  const bool probes = fs::exists(out / "probes.csv");
  Series probe_series;
  if (probes) probe_series = read_csv_series(out / "probes.csv", 1);
  row.emplace_back("end time [s]", probes && probe_series.rows() ? probe_series.time.back() : kNaN);
  if (!o.head_probe.empty() && std::isfinite(crest) && probes) {
    const int c = require_column(probe_series, o.head_probe, "post.summary.head_probe");
    window = steady_window(probe_series.time, probe_series.values[c], crest, o.variation,
                           o.min_window);
    const Stats s = stats(probe_series, c, window);
    head = s.mean - crest;
    row.emplace_back("window from [s]", window.first);
    row.emplace_back("window to [s]", window.second);
    row.emplace_back("head over the crest [m]", head);
    row.emplace_back("head variation [%]", 100 * (s.max - s.min) / head);
  }
  // Outside a quasi-steady window the values below are over the whole run.
  const std::pair<double, double> all{-std::numeric_limits<double>::infinity(),
                                      std::numeric_limits<double>::infinity()};
  const auto span = std::isfinite(window.first) ? window : all;
  if (!o.section.empty()) {
    const fs::path f = post / ("discharge_" + o.section + ".csv");
    double q = kNaN;
    if (fs::exists(f)) {
      const Series s = read_csv_series(f, 1);
      q = stats(s, require_column(s, "Q particles", "post.summary.section"), window).mean;
    } else {
      log.warn("summary: ", f.string(), " is missing: run sph-post discharge first");
    }
    row.emplace_back("discharge [m^3/s]", q);
    row.emplace_back("discharge coefficient [-]",
                     q / (width * std::sqrt(o.gravity) * std::pow(head, 1.5)));
  }
  if (!o.jet.empty()) {
    const fs::path f = post / ("jet_" + o.jet + ".csv");
    Stats d, x, y, z, speed, angle, height;
    if (fs::exists(f)) {
      const Series s = read_csv_series(f, 1);
      const int dc = require_column(s, "throw distance", "post.summary.jet");
      d = stats(s, dc, span);
      x = stats(s, require_column(s, "landing x", "post.summary.jet"), span);
      y = stats(s, require_column(s, "landing y", "post.summary.jet"), span);
      z = stats(s, require_column(s, "landing z", "post.summary.jet"), span);
      // The take-off of the snapshots that landed: the throw's own.
      speed = stats(s, s.column("take-off speed"), span, dc);
      angle = stats(s, s.column("take-off angle"), span, dc);
      height = stats(s, s.column("take-off z"), span, dc);
    } else {
      log.warn("summary: ", f.string(), " is missing: run sph-post jet first");
    }
    row.emplace_back("throw distance [m]", d.mean);
    row.emplace_back("landing x [m]", x.mean);
    row.emplace_back("landing y [m]", y.mean);
    row.emplace_back("landing z [m]", z.mean);
    row.emplace_back("take-off speed [m/s]", speed.mean);
    row.emplace_back("take-off angle [deg]", angle.mean);
    // From the means, at the lip's angle: what the throw is compared with (issue 9).
    row.emplace_back("ballistic range [m]", ballistic_range(speed.mean, o.launch_angle,
                                                            height.mean - z.mean, o.gravity));
  }
  for (const auto& p : o.pressure_probes) {
    if (!probes)
      throw InputError(input_message((out / "probes.csv").string(), "post.summary.pressure_probes",
                                     "not found", "run sph-solve first"));
    const Stats s = stats(probe_series, require_column(probe_series, p, "post.summary.pressure_probes"), span);
    row.emplace_back(p + " max [Pa]", s.max);
    row.emplace_back(p + " min [Pa]", s.min);
  }

  io::AtomicFile file(post / "summary.csv");
  {
    std::ofstream f(file.temp_path());
    for (std::size_t i = 0; i < row.size(); ++i) f << (i ? "," : "") << row[i].first;
    f << "\n";
    for (std::size_t i = 0; i < row.size(); ++i) f << (i ? "," : "") << number(row[i].second);
    f << "\n";
    if (!f) throw InputError((post / "summary.csv").string() + ": cannot be written");
  }
  file.commit();
  log.info("summary: ", std::isfinite(window.first)
                            ? "quasi-steady from t = " + number(window.first) + " s to " +
                                  number(window.second) + " s"
                            : std::string("no quasi-steady window (values over the whole run)"),
           " -> ", (post / "summary.csv").string());
  return row;
}

}  // namespace sphworks::post
