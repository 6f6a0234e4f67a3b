// The pages of sph-post plot, their data files and the gnuplot script that draws them
// (docs/post.md "plot"). Pure text: nothing here runs gnuplot (plot_render.cpp does).
#include "sphworks/core/error.hpp"
#include "sphworks/core/version.hpp"
#include "sphworks/post/plot.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>

namespace sphworks::post {
namespace {

constexpr const char* kSimulationData = "simulation.dat";
constexpr const char* kForcesData = "forces.dat";
constexpr const char* kReferenceData = "reference.dat";
constexpr const char* kSimulationTitle = "sph-solve";

/// A series after filtering, as written into one data file.
struct DataFile {
  std::string name;
  const Series* series = nullptr;
  std::vector<std::vector<double>> filtered;
  std::size_t first = 0, last = 0;  ///< rows written: [first, last)
};

DataFile filtered(const char* name, const Series& s, double window, double t0, double t1) {
  DataFile d;
  d.name = name;
  d.series = &s;
  for (const auto& v : s.values) d.filtered.push_back(moving_average(s.time, v, window));
  // Keep the rows in [t0, t1] and one beyond each end, so that lines reach the frame.
  d.first = 0;
  while (d.first + 1 < s.rows() && s.time[d.first + 1] <= t0) ++d.first;
  d.last = d.first;
  while (d.last < s.rows() && s.time[d.last] <= t1) ++d.last;
  if (d.last < s.rows()) ++d.last;
  return d;
}

std::string number(double v, const char* format) {
  if (std::isnan(v)) return "NaN";
  if (std::isinf(v)) return v > 0 ? "Inf" : "-Inf";
  char buf[40];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

std::string data_text(const DataFile& d) {
  const Series& s = *d.series;
  std::string t = "# written by sph-post plot from " + s.file.string() + "; " +
                  std::to_string(s.columns.size() + 1) + " columns\n# 1: time [s]";
  for (std::size_t c = 0; c < s.columns.size(); ++c)
    t += "  " + std::to_string(c + 2) + ": " + s.columns[c].text();
  t += "\n";
  for (std::size_t r = d.first; r < d.last; ++r) {
    t += number(s.time[r], "%.15g");
    for (const auto& col : d.filtered) t += " " + number(col[r], "%.10g");
    t += "\n";
  }
  return t;
}

/// Finite samples of a filtered column within [t0, t1], and their range.
struct Stats {
  std::size_t count = 0;
  double lo = INFINITY, hi = -INFINITY;
};
Stats stats(const DataFile& d, std::size_t column, double t0, double t1) {
  Stats st;
  const auto& v = d.filtered[column];
  for (std::size_t r = d.first; r < d.last; ++r) {
    const double t = d.series->time[r];
    if (t < t0 || t > t1 || !std::isfinite(v[r])) continue;
    ++st.count;
    st.lo = std::min(st.lo, v[r]);
    st.hi = std::max(st.hi, v[r]);
  }
  return st;
}

/// Collects the curves of a panel and whether the data set its y range.
struct PanelBuilder {
  Panel panel;
  Stats all;
  void add(const DataFile& d, std::size_t column, const std::string& title, bool reference,
           double t0, double t1) {
    const Stats st = stats(d, column, t0, t1);
    if (st.count == 0) {
      panel.empty_curves.push_back(title);
      return;
    }
    all.count += st.count;
    all.lo = std::min(all.lo, st.lo);
    all.hi = std::max(all.hi, st.hi);
    panel.curves.push_back({d.name, static_cast<int>(column) + 2, title, reference});
  }
  Panel finish() {
    if (all.count == 0) {
      panel.fixed_yrange = std::make_pair(-1.0, 1.0);
    } else if (all.hi - all.lo <= 1e-12 * std::max(1.0, std::abs(all.hi))) {
      // A constant signal (a dry sensor, a body the water never reached): gnuplot cannot
      // autoscale a zero-height range.
      const double d = all.hi != 0 ? 0.05 * std::abs(all.hi) : 1.0;
      panel.fixed_yrange = std::make_pair(all.lo - d, all.hi + d);
    }
    return panel;
  }
};

void layout(Page& p) {
  const std::size_t n = p.panels.size();
  if (n <= 3) {
    p.rows = static_cast<int>(std::max<std::size_t>(n, 1));
    p.cols = 1;
  } else {
    p.cols = 2;
    p.rows = static_cast<int>((n + 1) / 2);
  }
  // A tall page (the SPHERIC pressures: P1-P4 on the front face, P5-P8 on the top) reads
  // down its columns; a 2x2 page reads in rows (H1 H2 / H3 H4).
  p.columns_first = p.rows > 2;
}

/// Splits a group's panels into pages of at most kMaxPanelsPerPage. Each page's title ends
/// with the reference it shows (if any of its curves is one) and the filter.
void add_pages(std::vector<Page>& pages, const std::string& stem, const std::string& title,
               std::vector<Panel> panels, const PlotRequest& rq, const std::string& ref_title) {
  if (panels.empty()) return;
  const std::size_t count = (panels.size() + kMaxPanelsPerPage - 1) / kMaxPanelsPerPage;
  for (std::size_t k = 0; k < count; ++k) {
    Page p;
    p.image = stem + (count > 1 ? "-" + std::to_string(k + 1) : "") + ".png";
    p.title =
        title + (count > 1 ? " (" + std::to_string(k + 1) + "/" + std::to_string(count) + ")" : "");
    const auto b = panels.begin() + static_cast<long>(k * kMaxPanelsPerPage);
    const auto e =
        panels.begin() + static_cast<long>(std::min(panels.size(), (k + 1) * kMaxPanelsPerPage));
    p.panels.assign(b, e);
    bool with_reference = false;
    for (const Panel& panel : p.panels)
      for (const Curve& c : panel.curves) with_reference = with_reference || c.reference;
    p.title += (with_reference ? " against " + ref_title : std::string()) + " — " +
               filter_text(rq.filter, with_reference);
    layout(p);
    pages.push_back(std::move(p));
  }
}

std::string file_safe(const std::string& s) {
  std::string out;
  for (char c : s)
    out += (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_') ? c : '_';
  return out.empty() ? "unnamed" : out;
}

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::string group_title(const std::string& unit) {
  if (unit == "m") return "water heights";
  if (unit == "Pa") return "pressures";
  if (unit == "m/s") return "velocities";
  return unit.empty() ? "probes" : "probes [" + unit + "]";
}
std::string group_stem(const std::string& unit) {
  if (unit == "m") return "heights";
  if (unit == "Pa") return "pressures";
  if (unit == "m/s") return "velocities";
  return unit.empty() ? "probes" : "probes-" + file_safe(unit);
}

/// gnuplot double-quoted string.
std::string gp_string(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

std::string script_text(const PlotSet& set, const PlotRequest& rq, const std::string& sources) {
  char range[96];
  std::snprintf(range, sizeof range, "[%.15g:%.15g]", set.t_begin, set.t_end);
  std::string g;
  g += "# Plots of a sphworks run, written by sph-post plot (sphworks " + std::string(version()) +
       ").\n# Data: " + sources +
       "\n# The data files hold the plotted (filtered) signals. Edit this script and rerun it in "
       "this folder:\n#   gnuplot " +
       kPlotScript + "\n";
  g += "# " + filter_text(rq.filter, rq.reference.has_value()) + "\n\n";
  g += "set encoding utf8\nset datafile missing \"NaN\"\nset grid\nset key outside top right "
       "horizontal samplen 2\n";
  g += "set xrange " + std::string(range) + "\nset xlabel \"time [s]\"\n";
  g += "sim_style = \"lines lw 1.5 lc rgb '#1f5fbf'\"\n";
  g += "ref_style = \"lines lw 1 lc rgb '#202020'\"\n";
  const char* component_colours[] = {"#1f5fbf", "#c0392b", "#27864a"};
  for (const Page& p : set.pages) {
    const int width = p.cols == 1 ? 1100 : 1300;
    const int height = p.rows == 1 ? 500 : 80 + 330 * p.rows;
    g += "\n# --- " + p.image + " ---\n";
    g += "set terminal pngcairo size " + std::to_string(width) + "," + std::to_string(height) +
         " font \"Sans,10\" noenhanced\n";
    g += "set output " + gp_string(p.image) + "\n";
    // The page title ends with an empty line: room between it and the first row's legends.
    std::string page_title = gp_string(p.title);
    page_title.insert(page_title.size() - 1, "\\n");
    g += "set multiplot layout " + std::to_string(p.rows) + "," + std::to_string(p.cols) +
         (p.columns_first ? " columnsfirst" : " rowsfirst") + " title " + page_title +
         " font \"Sans,12\"\n";
    for (const Panel& panel : p.panels) {
      std::string title = panel.title;
      if (!panel.empty_curves.empty()) {
        title += " (no valid samples:";
        for (const auto& e : panel.empty_curves) title += " " + e;
        title += ")";
      }
      g += "set title " + gp_string(title) + "\nset ylabel " + gp_string(panel.ylabel) + "\n";
      if (panel.fixed_yrange) {
        char yr[96];
        std::snprintf(yr, sizeof yr, "[%.10g:%.10g]", panel.fixed_yrange->first,
                      panel.fixed_yrange->second);
        g += "set yrange " + std::string(yr) + "\n";
      } else {
        g += "set yrange [*:*]\n";
      }
      if (panel.curves.empty()) {
        g += "plot NaN notitle\n";
        continue;
      }
      std::string plot = "plot ";
      std::size_t sim_index = 0;
      // Reference first, so the simulation is drawn on top of it.
      std::vector<const Curve*> ordered;
      for (const Curve& c : panel.curves)
        if (c.reference) ordered.push_back(&c);
      for (const Curve& c : panel.curves)
        if (!c.reference) ordered.push_back(&c);
      const std::size_t sims = static_cast<std::size_t>(std::count_if(
          panel.curves.begin(), panel.curves.end(), [](const Curve& c) { return !c.reference; }));
      for (std::size_t i = 0; i < ordered.size(); ++i) {
        const Curve& c = *ordered[i];
        plot += (i ? ", \\\n     " : "") + gp_string(c.data_file) +
                " using 1:" + std::to_string(c.column) + " with ";
        if (c.reference) {
          plot += "@ref_style";
        } else if (sims == 1) {
          plot += "@sim_style";
        } else {
          plot += std::string("lines lw 1.5 lc rgb '") + component_colours[sim_index++ % 3] + "'";
        }
        plot += " title " + gp_string(c.title);
      }
      g += plot + "\n";
    }
    g += "unset multiplot\nset output\n";
  }
  return g;
}

}  // namespace

PlotSet make_plot_set(const PlotRequest& rq) {
  const Series& probes = rq.probes;
  if (probes.rows() < 2) throw Error("make_plot_set: the probes series needs 2 rows or more");
  PlotSet set;
  set.t_begin = probes.time.front();
  set.t_end = probes.time.back();
  if (rq.forces && rq.forces->rows() >= 2) {
    set.t_begin = std::min(set.t_begin, rq.forces->time.front());
    set.t_end = std::max(set.t_end, rq.forces->time.back());
  }
  if (!(set.t_end > set.t_begin))
    throw InputError(input_message(probes.file.string(), "",
                                   "all rows are at one time; nothing to plot over time",
                                   "let sph-solve run longer"));
  const double t0 = set.t_begin, t1 = set.t_end;

  std::vector<DataFile> data;
  data.push_back(filtered(kSimulationData, probes, rq.filter, t0, t1));
  const DataFile* forces = nullptr;
  const DataFile* reference = nullptr;
  if (rq.forces) data.push_back(filtered(kForcesData, *rq.forces, rq.filter, t0, t1));
  if (rq.reference) data.push_back(filtered(kReferenceData, *rq.reference, rq.filter, t0, t1));
  // Pointers after the vector stopped growing.
  for (const DataFile& d : data) {
    if (d.name == kForcesData) forces = &d;
    if (d.name == kReferenceData) reference = &d;
  }
  const DataFile& sim = data.front();

  // Every reference signal must name a column of the run: a typo in the mapping would
  // otherwise silently drop the comparison.
  std::set<std::string> run_names;
  for (const auto& c : probes.columns) run_names.insert(c.name);
  if (rq.forces)
    for (const auto& c : rq.forces->columns) run_names.insert(c.name);
  if (rq.reference) {
    std::vector<std::string> unmatched;
    for (const auto& c : rq.reference->columns)
      if (!run_names.count(c.name)) unmatched.push_back(c.name);
    if (!unmatched.empty()) {
      std::string known;
      for (const auto& c : probes.columns) known += (known.empty() ? "" : ", ") + c.name;
      throw InputError(input_message(rq.reference_origin, "",
                                     "reference signal '" + unmatched.front() +
                                         "' is no column of " + probes.file.filename().string() +
                                         (rq.forces ? " or forces.csv" : "") +
                                         " (probes: " + known + ")",
                                     "map the reference columns to the run's probe names"));
    }
  }
  const std::string ref_title = rq.reference_label.empty() ? "reference" : rq.reference_label;
  const auto add_with_reference = [&](PanelBuilder& b, const DataFile& d, std::size_t c,
                                      const std::string& sim_title) {
    if (reference) {
      const int rc = reference->series->column(d.series->columns[c].name);
      if (rc >= 0)
        b.add(
            *reference, static_cast<std::size_t>(rc),
            sim_title == kSimulationTitle ? ref_title : ref_title + " " + d.series->columns[c].name,
            true, t0, t1);
    }
    b.add(d, c, sim_title, false, t0, t1);
  };

  // Probes: grouped by unit in order of first appearance; velocity components in one panel.
  std::vector<std::string> units;
  std::map<std::string, std::vector<Panel>> groups;
  const auto& cols = probes.columns;
  for (std::size_t c = 0; c < cols.size(); ++c) {
    const std::string& unit = cols[c].unit;
    if (std::find(units.begin(), units.end(), unit) == units.end()) units.push_back(unit);
    const std::string& n = cols[c].name;
    if (unit == "m/s" && ends_with(n, "_x") && c + 2 < cols.size() &&
        cols[c + 1].name == n.substr(0, n.size() - 2) + "_y" &&
        cols[c + 2].name == n.substr(0, n.size() - 2) + "_z" && cols[c + 1].unit == unit &&
        cols[c + 2].unit == unit) {
      const std::string base = n.substr(0, n.size() - 2);
      PanelBuilder b;
      b.panel.title = base;
      b.panel.ylabel = base + " [m/s]";
      for (std::size_t k = 0; k < 3; ++k) add_with_reference(b, sim, c + k, cols[c + k].name);
      groups[unit].push_back(b.finish());
      c += 2;
      continue;
    }
    PanelBuilder b;
    b.panel.title = n;
    b.panel.ylabel = cols[c].text();
    add_with_reference(b, sim, c, kSimulationTitle);
    groups[unit].push_back(b.finish());
  }
  const std::string run = rq.run_label.empty() ? "" : rq.run_label + ": ";
  for (const std::string& u : units)
    add_pages(set.pages, group_stem(u), run + group_title(u), std::move(groups[u]), rq, ref_title);

  // Forces: one page per body, "<body>_Fx/_Fy/_Fz [N]" (solver::body_force_columns).
  if (forces) {
    const auto& fc = forces->series->columns;
    std::vector<std::string> bodies;
    std::map<std::string, std::vector<Panel>> per_body;
    for (std::size_t c = 0; c < fc.size(); ++c) {
      const std::string& n = fc[c].name;
      const std::size_t us = n.rfind("_F");
      const bool component = us != std::string::npos && us > 0 && n.size() == us + 3;
      const std::string body = component ? n.substr(0, us) : "other";
      if (std::find(bodies.begin(), bodies.end(), body) == bodies.end()) bodies.push_back(body);
      PanelBuilder b;
      b.panel.title = component ? body + ": " + n.substr(us + 1) : n;
      b.panel.ylabel = fc[c].text();
      add_with_reference(b, *forces, c, kSimulationTitle);
      per_body[body].push_back(b.finish());
    }
    for (const std::string& body : bodies)
      add_pages(set.pages, "forces-" + file_safe(body), run + "force on body '" + body + "'",
                std::move(per_body[body]), rq, ref_title);
  }
  if (set.pages.empty())
    throw InputError(input_message(probes.file.string(), "",
                                   "has no probe column, and there is no force to plot",
                                   "add [probes.NAME] tables to the case and rerun sph-solve"));

  std::string sources = probes.file.string() + " -> " + kSimulationData;
  if (forces) sources += ", " + forces->series->file.string() + " -> " + kForcesData;
  if (reference) sources += ", " + reference->series->file.string() + " -> " + kReferenceData;
  for (const DataFile& d : data) set.files.push_back({d.name, data_text(d)});
  set.files.push_back({kPlotScript, script_text(set, rq, sources)});
  return set;
}

}  // namespace sphworks::post
