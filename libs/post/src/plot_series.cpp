// Reading the time series that sph-post plot draws (the solver's CSV files and reference
// tables), the reference column mapping and the moving-average filter (docs/post.md "plot").
#include "sphworks/core/error.hpp"
#include "sphworks/post/plot.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>
#include <string_view>

namespace sphworks::post {
namespace fs = std::filesystem;

namespace {

std::string read_whole(const fs::path& file, const std::string& fix) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec))
    throw InputError(input_message(file.string(), "", "file not found", fix));
  std::ifstream in(file, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  if (!in) throw InputError(input_message(file.string(), "", "cannot read the file", fix));
  return s.str();
}

/// A line of a text file with its number (1-based) and whether it ended with a newline.
struct Line {
  std::string_view text;
  std::size_t number = 0;
  bool complete = true;
};

std::vector<Line> lines_of(const std::string& text) {
  std::vector<Line> out;
  std::size_t pos = 0;
  while (pos < text.size()) {
    const std::size_t nl = text.find('\n', pos);
    Line l;
    l.complete = nl != std::string::npos;
    l.text = std::string_view(text.data() + pos, (l.complete ? nl : text.size()) - pos);
    if (!l.text.empty() && l.text.back() == '\r') l.text.remove_suffix(1);
    l.number = out.size() + 1;
    out.push_back(l);
    pos = l.complete ? nl + 1 : text.size();
  }
  return out;
}

/// Parses a whole cell as a double ("nan", "inf" included, as CsvSeries writes them).
bool parse_number(std::string_view s, double& v) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  if (s.empty()) return false;
  const auto [ptr, err] = std::from_chars(s.data(), s.data() + s.size(), v);
  return err == std::errc() && ptr == s.data() + s.size();
}

std::vector<std::string_view> split_commas(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    out.push_back(line.substr(start, comma == std::string_view::npos ? comma : comma - start));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return out;
}

/// Fields separated by whitespace and/or one comma.
std::vector<std::string_view> split_fields(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  const auto sep = [](char c) { return c == ' ' || c == '\t' || c == ','; };
  while (i < line.size()) {
    while (i < line.size() && sep(line[i])) ++i;
    if (i >= line.size()) break;
    std::size_t j = i;
    while (j < line.size() && !sep(line[j])) ++j;
    out.push_back(line.substr(i, j - i));
    i = j;
  }
  return out;
}

bool blank(std::string_view s) { return s.find_first_not_of(" \t") == std::string_view::npos; }

std::string place_of(const Line& l) { return "line " + std::to_string(l.number); }

}  // namespace

std::string ColumnLabel::text() const { return unit.empty() ? name : name + " [" + unit + "]"; }

ColumnLabel split_label(const std::string& heading) {
  const std::size_t open = heading.rfind(" [");
  if (open == std::string::npos || heading.empty() || heading.back() != ']') return {heading, ""};
  return {heading.substr(0, open), heading.substr(open + 2, heading.size() - open - 3)};
}

int Series::column(const std::string& name) const {
  for (std::size_t i = 0; i < columns.size(); ++i)
    if (columns[i].name == name) return static_cast<int>(i);
  return -1;
}

Series read_csv_series(const fs::path& file, std::size_t min_rows) {
  const std::string name = file.string();
  const std::string fix_run = "give a run folder that sph-solve has written (RUN/out/)";
  const std::string text = read_whole(file, fix_run);
  const auto lines = lines_of(text);
  if (lines.empty() || lines.front().text.empty())
    throw InputError(input_message(name, "line 1", "empty file, no header", fix_run));
  const auto header = split_commas(lines.front().text);
  if (header.size() < 2 || header[0] != "step" || header[1] != "time [s]")
    throw InputError(input_message(name, "line 1",
                                   "is no solver time series: the header must start with "
                                   "'step,time [s]'",
                                   "give the probes.csv or forces.csv that sph-solve wrote"));
  Series s;
  s.file = file;
  for (std::size_t c = 2; c < header.size(); ++c)
    s.columns.push_back(split_label(std::string(header[c])));
  s.values.resize(s.columns.size());
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const Line& l = lines[i];
    if (!l.complete) {
      // The solver appends rows while it runs: a last line without its newline is being
      // written now. Plot what is complete.
      s.dropped_partial_row = true;
      break;
    }
    if (l.text.empty()) continue;
    const auto cells = split_commas(l.text);
    if (cells.size() != header.size())
      throw InputError(input_message(name, place_of(l),
                                     "has " + std::to_string(cells.size()) +
                                         " columns, the header " + std::to_string(header.size()),
                                     "the file is damaged; rerun sph-solve"));
    double t = 0;
    if (!parse_number(cells[1], t) || !std::isfinite(t))
      throw InputError(input_message(name, place_of(l),
                                     "time '" + std::string(cells[1]) + "' is not a finite number",
                                     "the file is damaged; rerun sph-solve"));
    if (!s.time.empty() && t < s.time.back())
      throw InputError(input_message(name, place_of(l),
                                     "time goes back (" + std::string(cells[1]) + " s after " +
                                         std::to_string(s.time.back()) + " s)",
                                     "the file is damaged; rerun sph-solve"));
    s.time.push_back(t);
    for (std::size_t c = 2; c < cells.size(); ++c) {
      double v = 0;
      if (!parse_number(cells[c], v))
        throw InputError(input_message(name, place_of(l),
                                       "column '" + std::string(header[c]) + "': '" +
                                           std::string(cells[c]) + "' is not a number",
                                       "the file is damaged; rerun sph-solve"));
      s.values[c - 2].push_back(v);
    }
  }
  if (s.rows() < min_rows)
    throw InputError(input_message(
        name, "",
        "holds " + std::to_string(s.rows()) + " complete rows; " +
            (min_rows == 2 ? std::string("a plot over time needs 2 or more")
                           : "at least " + std::to_string(min_rows) + " are needed"),
        "let sph-solve run longer"));
  return s;
}

ReferenceMapping parse_reference_mapping(const std::vector<std::string>& entries,
                                         const std::string& origin) {
  ReferenceMapping m;
  std::set<std::string> names;
  std::set<long> used;
  bool time_given = false;
  const std::string fix = "write each entry as NAME=COLUMN, e.g. \"H1=12\" (columns count from 1)";
  for (const std::string& e : entries) {
    const std::size_t eq = e.find('=');
    if (eq == std::string::npos)
      throw InputError(input_message(origin, "", "reference column '" + e + "' has no '='", fix));
    const std::string key = e.substr(0, eq);
    const std::string value = e.substr(eq + 1);
    long column = 0;
    const auto [ptr, err] = std::from_chars(value.data(), value.data() + value.size(), column);
    if (key.empty())
      throw InputError(input_message(origin, "", "reference column '" + e + "' has no name", fix));
    if (err != std::errc() || ptr != value.data() + value.size() || column < 1 || column > 100000)
      throw InputError(input_message(
          origin, "",
          "reference column '" + e + "': '" + value + "' is no column number (a whole number >= 1)",
          fix));
    if (!names.insert(key).second)
      throw InputError(input_message(origin, "", "reference column '" + key + "' is given twice",
                                     "give each name once"));
    if (!used.insert(column).second)
      throw InputError(input_message(
          origin, "",
          "reference column " + std::to_string(column) + " is mapped twice ('" + e + "')",
          "map each column of the file to one name"));
    if (key == "time") {
      m.time_column = static_cast<int>(column);
      time_given = true;
    } else {
      m.columns.emplace_back(key, static_cast<int>(column));
    }
  }
  if (!time_given && used.count(1))
    throw InputError(input_message(origin, "",
                                   "column 1 is the time unless \"time=COLUMN\" says otherwise",
                                   "add \"time=N\" or map another column"));
  if (m.columns.empty())
    throw InputError(input_message(origin, "", "no reference column is mapped to a signal", fix));
  return m;
}

Series read_reference_table(const fs::path& file, const ReferenceMapping& mapping) {
  const std::string name = file.string();
  const std::string fix = "give the reference file the case names (post.reference.file)";
  const std::string text = read_whole(file, fix);
  int needed = mapping.time_column;
  std::string needed_by = "time";
  for (const auto& [signal, col] : mapping.columns)
    if (col > needed) {
      needed = col;
      needed_by = signal;
    }
  Series s;
  s.file = file;
  for (const auto& [signal, col] : mapping.columns) s.columns.push_back({signal, ""});
  s.values.resize(s.columns.size());
  std::size_t width = 0, first_line = 0;
  for (const Line& l : lines_of(text)) {
    if (blank(l.text) || l.text.front() == '#') continue;
    const auto fields = split_fields(l.text);
    double v = 0;
    if (width == 0) {
      if (!parse_number(fields.front(), v)) continue;  // a header line before the data
      width = fields.size();
      first_line = l.number;
      if (static_cast<int>(width) < needed)
        throw InputError(input_message(
            name, place_of(l),
            "has " + std::to_string(width) + " columns, the mapping needs column " +
                std::to_string(needed) + " (" + needed_by + ")",
            "check the reference file, or fix the column mapping (post.reference.columns)"));
    }
    if (fields.size() != width)
      throw InputError(input_message(
          name, place_of(l),
          "has " + std::to_string(fields.size()) + " columns, the first data row (line " +
              std::to_string(first_line) + ") has " + std::to_string(width),
          "repair the reference file (one row per time)"));
    std::vector<double> row(width);
    for (std::size_t c = 0; c < width; ++c)
      if (!parse_number(fields[c], row[c]))
        throw InputError(input_message(name, place_of(l),
                                       "column " + std::to_string(c + 1) + ": '" +
                                           std::string(fields[c]) + "' is not a number",
                                       "repair the reference file"));
    const double t = row[static_cast<std::size_t>(mapping.time_column - 1)];
    if (!std::isfinite(t) || (!s.time.empty() && t < s.time.back()))
      throw InputError(input_message(
          name, place_of(l),
          "time (column " + std::to_string(mapping.time_column) + ") is not finite or goes back",
          "check the time column of the mapping (\"time=N\")"));
    s.time.push_back(t);
    for (std::size_t k = 0; k < mapping.columns.size(); ++k)
      s.values[k].push_back(row[static_cast<std::size_t>(mapping.columns[k].second - 1)]);
  }
  if (s.rows() < 2)
    throw InputError(input_message(name, "", "holds fewer than 2 rows of numbers",
                                   "give a table of numbers, one row per time"));
  return s;
}

std::vector<double> moving_average(const std::vector<double>& time,
                                   const std::vector<double>& values, double window) {
  if (time.size() != values.size())
    throw Error("moving_average: " + std::to_string(time.size()) + " times but " +
                std::to_string(values.size()) + " values");
  if (!(window >= 0) || !std::isfinite(window))
    throw Error("moving_average: the window must be finite and >= 0");
  if (window == 0) return values;
  const std::size_t n = time.size();
  const double half = window / 2;
  std::vector<double> out(n);
  // Two pointers over the sorted times: [lo, hi) is the window of sample i. The sum of the
  // finite values in it is kept as a running sum, rebuilt exactly every 4096 removals so that
  // rounding cannot accumulate over a long series.
  std::size_t lo = 0, hi = 0, count = 0, removals = 0;
  double sum = 0;
  const auto rebuild = [&] {
    sum = 0;
    count = 0;
    for (std::size_t j = lo; j < hi; ++j)
      if (std::isfinite(values[j])) {
        sum += values[j];
        ++count;
      }
  };
  for (std::size_t i = 0; i < n; ++i) {
    while (hi < n && time[hi] - time[i] <= half) {
      if (std::isfinite(values[hi])) {
        sum += values[hi];
        ++count;
      }
      ++hi;
    }
    bool removed = false;
    while (time[i] - time[lo] > half) {
      if (std::isfinite(values[lo])) {
        sum -= values[lo];
        --count;
      }
      ++lo;
      removed = true;
    }
    if (removed && ++removals % 4096 == 0) rebuild();
    out[i] = count ? sum / static_cast<double>(count) : std::nan("");
  }
  return out;
}

std::string filter_text(double window, bool with_reference) {
  if (!(window > 0)) return "raw signals, no filter";
  char ms[32];
  std::snprintf(ms, sizeof ms, "%g", window * 1000);
  return std::string("filter: ") + ms + " ms centred moving average on " +
         (with_reference ? "both signals" : "the simulation");
}

}  // namespace sphworks::post
