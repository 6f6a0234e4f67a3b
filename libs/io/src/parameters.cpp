#include "sphworks/io/parameters.hpp"

#include "sphworks/core/error.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <sstream>

namespace sphworks::io {

namespace {

// Shortest text that reads back to the same double ("0.01", not "0.01000000000000000021").
std::string number_text(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

std::string join(const std::vector<std::string>& v, const std::string& sep) {
  std::string out;
  for (std::size_t i = 0; i < v.size(); ++i) out += (i ? sep : "") + v[i];
  return out;
}

std::size_t levenshtein(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

bool valid_segment(const std::string& s) {
  if (s == "*") return true;
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
  });
}

// Word-wraps `text` at `width` columns, each line starting with `indent`.
std::string wrap(const std::string& text, const std::string& indent, std::size_t width) {
  std::istringstream words(text);
  std::string word, line, out;
  while (words >> word) {
    if (!line.empty() && indent.size() + line.size() + 1 + word.size() > width) {
      out += indent + line + "\n";
      line.clear();
    }
    line += (line.empty() ? "" : " ") + word;
  }
  if (!line.empty()) out += indent + line + "\n";
  return out;
}

// Markdown table cells must not contain a bare '|'.
std::string cell(const std::string& s) {
  std::string out;
  for (char c : s) out += (c == '|') ? std::string("\\|") : std::string(1, c);
  return out;
}

}  // namespace

std::string type_name(ParamType t) {
  switch (t) {
    case ParamType::Bool: return "bool";
    case ParamType::Int: return "integer";
    case ParamType::Real: return "real";
    case ParamType::String: return "string";
    case ParamType::Path: return "path";
    case ParamType::Vec3: return "vec3";
    case ParamType::StringList: return "string list";
  }
  return "?";
}

std::string type_phrase(ParamType t) {
  switch (t) {
    case ParamType::Bool: return "a boolean (true or false)";
    case ParamType::Int: return "an integer";
    case ParamType::Real: return "a real number";
    case ParamType::String: return "a string";
    case ParamType::Path: return "a path (string)";
    case ParamType::Vec3: return "a 3-vector [x, y, z]";
    case ParamType::StringList: return "a list of strings";
  }
  return "?";
}

ParamSpec::ParamSpec(std::string key_, ParamType type_, std::string unit_, std::string help_)
    : key(std::move(key_)), type(type_), unit(std::move(unit_)), help(std::move(help_)) {}

ParamSpec& ParamSpec::above(double v) {
  min = v;
  min_exclusive = true;
  return *this;
}
ParamSpec& ParamSpec::at_least(double v) {
  min = v;
  min_exclusive = false;
  return *this;
}
ParamSpec& ParamSpec::below(double v) {
  max = v;
  max_exclusive = true;
  return *this;
}
ParamSpec& ParamSpec::at_most(double v) {
  max = v;
  max_exclusive = false;
  return *this;
}
ParamSpec& ParamSpec::defaults_to(std::string toml_literal) {
  default_text = std::move(toml_literal);
  return *this;
}
ParamSpec& ParamSpec::require() {
  required = true;
  return *this;
}
ParamSpec& ParamSpec::one_of(std::initializer_list<std::string> names) {
  choices.assign(names);
  return *this;
}

std::string ParamSpec::range_text() const {
  if (min && max)
    return std::string(min_exclusive ? "(" : "[") + number_text(*min) + ", " + number_text(*max) +
           (max_exclusive ? ")" : "]");
  if (min) return std::string(min_exclusive ? "> " : ">= ") + number_text(*min);
  if (max) return std::string(max_exclusive ? "< " : "<= ") + number_text(*max);
  return "";
}

std::string ParamSpec::expected_text() const {
  return type_phrase(type) + (unit.empty() ? "" : " (" + unit + ")");
}

std::string format_value(const ParamValue& v) {
  struct Visitor {
    std::string operator()(bool b) const { return b ? "true" : "false"; }
    std::string operator()(std::int64_t i) const { return std::to_string(i); }
    std::string operator()(double d) const { return number_text(d); }
    std::string operator()(const std::string& s) const { return quoted(s); }
    std::string operator()(const Vec3& x) const {
      return "[" + number_text(x.x()) + ", " + number_text(x.y()) + ", " + number_text(x.z()) +
             "]";
    }
    std::string operator()(const std::vector<std::string>& l) const {
      std::vector<std::string> q;
      for (const auto& s : l) q.push_back(quoted(s));
      return "[" + join(q, ", ") + "]";
    }
  };
  return std::visit(Visitor{}, v);
}

std::string check_value(const ParamSpec& spec, const ParamValue& v) {
  const std::string unit = spec.unit.empty() ? "" : " (" + spec.unit + ")";
  auto in_range = [&](double x) {
    if (std::isnan(x)) return false;
    if (spec.min && (spec.min_exclusive ? x <= *spec.min : x < *spec.min)) return false;
    if (spec.max && (spec.max_exclusive ? x >= *spec.max : x > *spec.max)) return false;
    return true;
  };
  auto range_error = [&](const std::string& got) {
    return "out of range: got " + got + ", must be " +
           (spec.min && spec.max ? "in " : "") + spec.range_text() + unit;
  };
  auto choice_error = [&](const std::string& got) {
    return quoted(got) + " is not a valid choice; choose one of: " + join(spec.choices, ", ");
  };
  auto is_choice = [&](const std::string& s) {
    return spec.choices.empty() ||
           std::find(spec.choices.begin(), spec.choices.end(), s) != spec.choices.end();
  };

  if (const auto* d = std::get_if<double>(&v)) {
    if (!std::isfinite(*d)) return "got " + number_text(*d) + ", must be a finite number";
    if (!in_range(*d)) return range_error(number_text(*d));
  } else if (const auto* i = std::get_if<std::int64_t>(&v)) {
    if (!in_range(static_cast<double>(*i))) return range_error(std::to_string(*i));
  } else if (const auto* x = std::get_if<Vec3>(&v)) {
    for (int c = 0; c < 3; ++c) {
      if (!std::isfinite((*x)[c])) return "got " + format_value(v) + ", must be finite";
      if (!in_range((*x)[c])) return range_error(format_value(v)) + " for each component";
    }
  } else if (const auto* s = std::get_if<std::string>(&v)) {
    if (!is_choice(*s)) return choice_error(*s);
  } else if (const auto* l = std::get_if<std::vector<std::string>>(&v)) {
    for (const auto& e : *l)
      if (!is_choice(e)) return choice_error(e);
  }
  return "";
}

std::vector<std::string> split_key(const std::string& key) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = key.find('.', start);
    out.push_back(key.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  return out;
}

void ParameterTable::add(const ParamSpec& spec) {
  const auto seg = split_key(spec.key);
  auto bad = [&](const std::string& why) {
    throw Error("parameter table: key '" + spec.key + "': " + why);
  };
  for (const auto& s : seg)
    if (!valid_segment(s)) bad("malformed key");
  if (seg.front() == "*") bad("a top-level table cannot be a wildcard");
  if (spec.required && !spec.default_text.empty()) bad("a required key cannot have a default");
  const bool numeric = spec.type == ParamType::Int || spec.type == ParamType::Real ||
                       spec.type == ParamType::Vec3;
  if ((spec.min || spec.max) && !numeric) bad("a range needs a numeric type");
  if (!spec.choices.empty() && spec.type != ParamType::String &&
      spec.type != ParamType::StringList)
    bad("choices need a string or string-list type");
  if (spec.help.empty()) bad("every key needs a help text");
  // A key may be neither a duplicate nor a table of another key: a TOML path is either a value
  // or a table, never both.
  for (const auto& other : segments_) {
    const std::size_t n = std::min(other.size(), seg.size());
    bool same_prefix = true;
    for (std::size_t i = 0; i < n && same_prefix; ++i) same_prefix = other[i] == seg[i];
    if (same_prefix) bad(other.size() == seg.size() ? "declared twice" : "clashes with a table");
  }
  specs_.push_back(spec);
  segments_.push_back(seg);
}

void ParameterTable::describe_section(const std::string& name, const std::string& help) {
  sections_.push_back({name, help});
}

const ParamSpec* ParameterTable::find(const std::string& key) const {
  const auto seg = split_key(key);
  const ParamSpec* best = nullptr;
  std::size_t best_wild = 0;
  for (std::size_t i = 0; i < specs_.size(); ++i) {
    const auto& s = segments_[i];
    if (s.size() != seg.size()) continue;
    std::size_t wild = 0;
    bool match = true;
    for (std::size_t j = 0; j < s.size() && match; ++j) {
      if (s[j] == "*")
        ++wild;
      else
        match = s[j] == seg[j];
    }
    if (match && (!best || wild < best_wild)) {
      best = &specs_[i];
      best_wild = wild;
    }
  }
  return best;
}

bool ParameterTable::is_table(const std::string& path) const {
  const auto seg = split_key(path);
  for (const auto& s : segments_) {
    if (s.size() <= seg.size()) continue;
    bool match = true;
    for (std::size_t j = 0; j < seg.size() && match; ++j) match = s[j] == "*" || s[j] == seg[j];
    if (match) return true;
  }
  return false;
}

std::string ParameterTable::suggest(const std::string& key) const {
  const auto seg = split_key(key);
  std::string best;
  std::size_t best_d = std::string::npos;
  for (const auto& s : segments_) {
    if (s.size() < seg.size()) continue;
    // Fill the wildcards from the user's key, so "geometry.tank.fil" is compared with
    // "geometry.tank.file" and instance names never count as typos.
    std::vector<std::string> cand(s.begin(), s.begin() + static_cast<long>(seg.size()));
    for (std::size_t j = 0; j < cand.size(); ++j)
      if (cand[j] == "*") cand[j] = seg[j];
    std::string c = cand[0];
    for (std::size_t j = 1; j < cand.size(); ++j) c += "." + cand[j];
    const std::size_t d = levenshtein(key, c);
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  // Close means a typo, not a different word: one edit per three letters of the last segment
  // (the name the user chose), between 1 and 3.
  const std::size_t limit = std::clamp<std::size_t>(seg.back().size() / 3, 1, 3);
  return (best_d > 0 && best_d <= limit) ? best : "";
}

std::vector<std::string> ParameterTable::section_order() const {
  std::vector<std::string> order;
  for (const auto& s : segments_)
    if (std::find(order.begin(), order.end(), s[0]) == order.end()) order.push_back(s[0]);
  return order;
}

std::string ParameterTable::section_help(const std::string& name) const {
  for (const auto& s : sections_)
    if (s.name == name) return s.help;
  return "";
}

namespace {
// "[lattice]" or "[geometry.NAME]" when the section's keys are named instances.
std::string section_title(const std::string& name, const std::vector<std::string>& first_key) {
  return "[" + name + (first_key.size() > 2 && first_key[1] == "*" ? ".NAME" : "") + "]";
}
// The key as a user writes it: `*` shown as NAME.
std::string display_key(const std::string& key) {
  auto seg = split_key(key);
  for (auto& s : seg)
    if (s == "*") s = "NAME";
  return join(seg, ".");
}
std::string default_cell(const ParamSpec& s) {
  if (s.required) return "required";
  return s.default_text.empty() ? "none" : s.default_text;
}
}  // namespace

std::string ParameterTable::help_text() const {
  std::string out;
  for (const auto& name : section_order()) {
    std::size_t first = 0;
    while (segments_[first][0] != name) ++first;
    out += section_title(name, segments_[first]) + "\n";
    if (const auto h = section_help(name); !h.empty()) out += wrap(h, "  ", 96);
    for (std::size_t i = first; i < specs_.size(); ++i) {
      if (segments_[i][0] != name) continue;
      const auto& s = specs_[i];
      std::string line = "  " + display_key(s.key) + "  (" + type_name(s.type) +
                         (s.unit.empty() ? "" : ", " + s.unit) + ")";
      if (!s.range_text().empty()) line += "  " + s.range_text();
      if (!s.choices.empty()) line += "  one of: " + join(s.choices, ", ");
      line += s.required ? "  required"
                         : (s.default_text.empty() ? "  optional" : "  default " + s.default_text);
      out += line + "\n" + wrap(s.help, "      ", 96);
    }
    out += "\n";
  }
  return out;
}

std::string ParameterTable::markdown() const {
  std::string out;
  for (const auto& name : section_order()) {
    std::size_t first = 0;
    while (segments_[first][0] != name) ++first;
    out += "### `" + section_title(name, segments_[first]) + "`\n\n";
    if (const auto h = section_help(name); !h.empty()) out += h + "\n\n";
    out += "| key | type | unit | range / choices | default | description |\n";
    out += "|---|---|---|---|---|---|\n";
    for (std::size_t i = first; i < specs_.size(); ++i) {
      if (segments_[i][0] != name) continue;
      const auto& s = specs_[i];
      std::string range = s.range_text();
      if (!s.choices.empty()) {
        std::vector<std::string> c;
        for (const auto& x : s.choices) c.push_back("`" + x + "`");
        range = join(c, ", ");
      }
      const std::string def = default_cell(s);
      out += "| `" + display_key(s.key) + "` | " + type_name(s.type) + " | " + cell(s.unit) +
             " | " + cell(range) + " | " +
             (s.required || s.default_text.empty() ? def : "`" + cell(def) + "`") + " | " +
             cell(s.help) + " |\n";
    }
    out += "\n";
  }
  return out;
}

}  // namespace sphworks::io
