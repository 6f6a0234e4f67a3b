#pragma once
// Plots of a run's time series (sph-post plot, docs/post.md "plot"): the solver's probes
// (out/probes.csv) and forces per body (out/forces.csv), read as written and never recomputed
// (design §5b "Probes"), optionally against measured reference data (SPHERIC test 2: the MARIN
// file). Both signals go through the same filter, and every page states it.
//
// The plots are drawn by gnuplot: sph-post writes the filtered data files and a gnuplot script
// (plots.gp) into the plot folder, so that an engineer can edit the script and rerun it there,
// then runs gnuplot on it (pngcairo terminal, Debian package gnuplot-nox).
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace sphworks::post {

/// A column heading as the solver writes it, "NAME [UNIT]": "H1 [m]" -> {"H1", "m"}. A heading
/// without a bracketed unit has unit "".
struct ColumnLabel {
  std::string name;
  std::string unit;
  /// "H1 [m]", or the bare name without a unit.
  std::string text() const;
};
ColumnLabel split_label(const std::string& heading);

/// Time series: one time axis (s, non-decreasing) and one vector of values per column.
struct Series {
  std::filesystem::path file;
  std::vector<ColumnLabel> columns;         ///< without step and time
  std::vector<double> time;                 ///< s
  std::vector<std::vector<double>> values;  ///< values[column][row]; NaN where not a number
  bool dropped_partial_row = false;         ///< a last line cut while the solver wrote it
  std::size_t rows() const { return time.size(); }
  /// Index of the column called `name` (without unit), or -1.
  int column(const std::string& name) const;
};

/// Reads a CSV time series of the solver (io::CsvSeries, docs/file-format.md "CSV time
/// series"): header "step,time [s],NAME [UNIT],...", then one row per sampled step. A last
/// line without its newline (the solver was appending it) is dropped; every other bad row, a
/// wrong header, fewer than `min_rows` rows or time going back is an InputError naming the file
/// and line. A plot needs 2 rows; the fluid-count check and the summary take a run of one.
Series read_csv_series(const std::filesystem::path& file, std::size_t min_rows = 2);

/// Which columns of a reference table hold which signal. Columns count from 1 (as
/// shared/reference/spheric-test2/README.md §4 numbers them).
struct ReferenceMapping {
  int time_column = 1;
  /// signal name (a probe or force column of the run without its unit, e.g. "H1") -> column
  std::vector<std::pair<std::string, int>> columns;
};

/// Parses "NAME=COLUMN" entries; "time=COLUMN" sets the time column (default 1). `origin`
/// names where the entries come from ("case.toml:88", "--reference-columns") in errors:
/// InputError for an entry without '=', an empty name, a column that is no whole number >= 1,
/// a name given twice or a column used twice.
ReferenceMapping parse_reference_mapping(const std::vector<std::string>& entries,
                                         const std::string& origin);

/// Reads a table of numbers (whitespace- or comma-separated columns) and keeps the mapped
/// columns, named by the mapping (units empty: a reference is in the unit of the column it is
/// compared with). Leading lines that do not start with a number are a header and skipped,
/// as are empty lines and lines starting with '#'. Every data row must have the column count
/// of the first one, and the mapping's columns must exist: otherwise an InputError naming the
/// file and line. The time column must not go back.
Series read_reference_table(const std::filesystem::path& file, const ReferenceMapping& mapping);

/// Centred moving average over a time window of `window` seconds: at each sample t_i the
/// mean of the finite samples with |t_j - t_i| <= window/2 (NaN if there is none); near the
/// ends of the series the window holds only the samples there. The mean is over samples, not
/// time-weighted: within a few ms the solver's step hardly changes. window = 0: the values
/// unchanged. `time` must be non-decreasing.
std::vector<double> moving_average(const std::vector<double>& time,
                                   const std::vector<double>& values, double window);

/// The filter as printed on every page: "raw signals, no filter" or "filter: 5 ms centred
/// moving average on both signals" ("on the simulation" without a reference).
std::string filter_text(double window, bool with_reference);

/// What to plot.
struct PlotRequest {
  Series probes;                    ///< out/probes.csv
  std::optional<Series> forces;     ///< out/forces.csv
  std::optional<Series> reference;  ///< mapped reference columns, named like the run's columns
  std::string reference_label = "reference";
  /// Where the reference mapping comes from, for errors ("case.toml:90", "--reference-columns").
  std::string reference_origin;
  double filter = 0;      ///< moving-average window, s; 0 = raw
  std::string run_label;  ///< shown in each page's title (case and variant, or folder)
};

/// One curve: a column of a data file written into the plot folder.
struct Curve {
  std::string data_file;  ///< "simulation.dat", "forces.dat", "reference.dat"
  int column = 0;         ///< gnuplot column (1 is time)
  std::string title;      ///< legend entry
  bool reference = false;
};

struct Panel {
  std::string title;   ///< "H1", "box: Fx"
  std::string ylabel;  ///< with unit: "H1 [m]"
  std::vector<Curve> curves;
  std::vector<std::string> empty_curves;  ///< curves left out: no finite sample in the time range
  /// y range of the panel when the data cannot set it (constant or no data); otherwise empty.
  std::optional<std::pair<double, double>> fixed_yrange;
};

/// One PNG: a multiplot of up to 8 panels.
struct Page {
  std::string image;  ///< "heights.png"
  std::string title;
  int rows = 1, cols = 1;
  bool columns_first = false;  ///< panels fill the columns top to bottom (tall 4x2 pages)
  std::vector<Panel> panels;
};

/// A file the plot folder gets.
struct PlotFile {
  std::string name;
  std::string text;
};

struct PlotSet {
  std::vector<Page> pages;
  std::vector<PlotFile> files;  ///< the data files, then plots.gp
  double t_begin = 0, t_end = 0;
};

/// Maximum panels on one page; a group with more gets pages NAME-1.png, NAME-2.png, ...
inline constexpr std::size_t kMaxPanelsPerPage = 8;
/// Name of the script in the plot folder.
inline constexpr const char* kPlotScript = "plots.gp";

/// The pages and the files for `request`: probe columns grouped by unit (m: heights.png,
/// Pa: pressures.png, NAME_x/_y/_z in m/s: velocities.png, one panel per probe, others
/// probes-UNIT.png), one page per body of forces.csv (forces-BODY.png: Fx, Fy, Fz). A
/// reference column joins the panel of the run column with its name. The x range is the run's.
/// InputError (naming request.reference_origin) when a reference name matches no run column.
PlotSet make_plot_set(const PlotRequest& request);

/// Writes `set` into `out_dir` (created if missing) and runs gnuplot there. Everything is
/// first written into a staging folder inside out_dir and moved into place only when gnuplot
/// succeeded, so earlier plots survive a failure. Error (exit 1) when gnuplot is not installed
/// (naming the Debian package gnuplot-nox) or fails (its first error line). Returns the PNGs.
std::vector<std::filesystem::path> render_plot_set(const PlotSet& set,
                                                   const std::filesystem::path& out_dir);

}  // namespace sphworks::post
