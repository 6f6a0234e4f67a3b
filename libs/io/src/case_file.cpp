// Loading a case: TOML (toml++) -> flat dotted keys -> checked against the parameter table.
// toml++ is private to this file; the rest of sphworks sees only CaseConfig.
#include "sphworks/io/case_file.hpp"

#include "sphworks/core/error.hpp"

#include "froude_scale.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <cctype>
#include <fstream>
#include <optional>
#include <sstream>
#include <tuple>

namespace fs = std::filesystem;

namespace sphworks::io {

namespace {

std::string join_segments(const std::vector<std::string>& seg, std::size_t n) {
  std::string out;
  for (std::size_t i = 0; i < n; ++i) out += (i ? "." : "") + seg[i];
  return out;
}

// Instance and key names become body names and file names downstream: bare TOML keys only.
bool valid_name(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
  });
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  const auto e = s.find_last_not_of(" \t");
  return b == std::string::npos ? "" : s.substr(b, e - b + 1);
}

// "a string \"abc\"", "an integer 3", "a table": what the user wrote, for "expected X, got Y".
std::string got_phrase(const toml::node& n) {
  std::ostringstream os;
  switch (n.type()) {
    case toml::node_type::string: os << "a string \"" << n.as_string()->get() << "\""; break;
    case toml::node_type::integer: os << "an integer " << n.as_integer()->get(); break;
    case toml::node_type::floating_point:
      os << "a real number " << format_value(n.as_floating_point()->get());
      break;
    case toml::node_type::boolean: os << "a boolean"; break;
    case toml::node_type::table: os << "a table"; break;
    case toml::node_type::array: os << "an array of " << n.as_array()->size() << " elements"; break;
    default: os << "a date or time"; break;
  }
  return os.str();
}

// An absolute, normalised directory without a trailing separator.
fs::path normal_dir(const fs::path& dir) {
  fs::path r = fs::absolute(dir).lexically_normal();
  if (r.filename().empty() && r.has_parent_path() && r != r.root_path()) r = r.parent_path();
  return r;
}

bool is_number(const toml::node& n) { return n.is_integer() || n.is_floating_point(); }

// Converts a TOML node to the spec's type; nullopt when the type is wrong (ranges and
// choices are checked afterwards by check_value).
std::optional<ParamValue> convert(const ParamSpec& spec, const toml::node& n) {
  switch (spec.type) {
    case ParamType::Bool:
      if (n.is_boolean()) return ParamValue(n.as_boolean()->get());
      break;
    case ParamType::Int:
      if (n.is_integer()) return ParamValue(n.as_integer()->get());
      break;
    case ParamType::Real:
      // Integers are accepted where a real is expected: `rho0 = 1000` is a density.
      if (is_number(n)) return ParamValue(*n.value<double>());
      break;
    case ParamType::String:
    case ParamType::Path:
      if (n.is_string()) return ParamValue(n.as_string()->get());
      break;
    case ParamType::Vec3:
      if (const auto* a = n.as_array(); a && a->size() == 3 &&
                                        std::all_of(a->begin(), a->end(), is_number)) {
        return ParamValue(Vec3(*(*a)[0].value<double>(), *(*a)[1].value<double>(),
                               *(*a)[2].value<double>()));
      }
      break;
    case ParamType::StringList:
      if (const auto* a = n.as_array();
          a && std::all_of(a->begin(), a->end(), [](const toml::node& e) { return e.is_string(); })) {
        std::vector<std::string> out;
        for (const auto& e : *a) out.push_back(e.as_string()->get());
        return ParamValue(std::move(out));
      }
      break;
  }
  return std::nullopt;
}

// Parses one TOML value written as text (a default, a --set value); nullopt if not TOML.
std::optional<toml::table> parse_value_text(const std::string& text) {
  try {
    toml::table t = toml::parse("v = " + text, std::string_view("value"));
    if (t.size() == 1 && t.contains("v")) return t;
  } catch (const toml::parse_error&) {
  }
  return std::nullopt;
}

ParamValue parse_default(const ParamSpec& spec) {
  const auto t = parse_value_text(spec.default_text);
  std::optional<ParamValue> v;
  if (t) v = convert(spec, *t->get("v"));
  if (!v || !check_value(spec, *v).empty())
    throw Error("parameter table: the default of " + spec.key + " (" + spec.default_text +
                ") is not " + spec.expected_text() + " within its range and choices");
  return *v;
}

}  // namespace

// Applies TOML tables and --set overrides to a CaseConfig, validating every key.
class CaseLoader {
 public:
  CaseLoader(CaseConfig& cfg, std::string label) : cfg_(cfg), label_(std::move(label)) {}

  struct Item {
    std::string path;
    const toml::node* node;
    std::size_t line, column;
    bool table;
  };

  // Flattens `tb` into items (leaves and sub-tables); the root's "variants" table is skipped.
  void walk(const toml::table& tb, const std::string& prefix, std::vector<Item>& items,
            const std::string& context) const {
    for (const auto& [k, v] : tb) {
      const std::string name(k.str());
      const std::string path = prefix.empty() ? name : prefix + "." + name;
      const auto line = k.source().begin.line;
      if (prefix.empty() && context.empty() && name == "variants") continue;
      if (!valid_name(name))
        fail(std::to_string(line), label(path, context) + ": invalid name \"" + name + "\"",
             "use letters, digits, '_' and '-' only");
      const bool sub = v.is_table() && !table().find(path) && table().is_table(path);
      items.push_back({path, &v, line, k.source().begin.column, sub});
      if (sub) walk(*v.as_table(), path, items, context);
    }
  }

  // Validates items in file order (so the first error reported is the first in the file) and
  // stores them when `store`.
  void apply(std::vector<Item> items, const std::string& context, bool store) {
    std::stable_sort(items.begin(), items.end(), [](const Item& a, const Item& b) {
      return std::tie(a.line, a.column) < std::tie(b.line, b.column);
    });
    for (const auto& it : items) {
      const std::string place = std::to_string(it.line);
      std::string where = label_ + ":" + place;
      if (!context.empty()) where += " (variant " + context + ")";
      if (it.table) {
        if (store) cfg_.register_instances(it.path, where);
        continue;
      }
      const ParamSpec* spec = find_or_fail(it.path, place, context, got_phrase(*it.node));
      const auto value = convert(*spec, *it.node);
      if (!value)
        fail(place, label(it.path, context) + ": expected " + spec->expected_text() + ", got " +
                        got_phrase(*it.node));
      check(*spec, *value, place, label(it.path, context));
      if (store) set(it.path, *value, where);
    }
  }

  void apply_override(const std::string& arg) {
    const std::string place = "--set " + arg;
    const auto eq = arg.find('=');
    if (eq == std::string::npos)
      fail_set(place, "expected key=value", "e.g. --set lattice.dr=0.01");
    const std::string key = trim(arg.substr(0, eq));
    const std::string text = trim(arg.substr(eq + 1));
    const auto seg = split_key(key);
    if (!std::all_of(seg.begin(), seg.end(), valid_name))
      fail_set(place, "\"" + key + "\" is not a valid key",
               "keys are dotted names such as lattice.dr or geometry.tank.type");
    const ParamSpec* spec = table().find(key);
    if (!spec) unknown(key, place, "", "", true);
    const auto parsed = parse_value_text(text);
    std::optional<ParamValue> value;
    if (parsed) value = convert(*spec, *parsed->get("v"));
    // Bare words are accepted for string keys: --set solver.kernel=wendland.
    if (!value && (spec->type == ParamType::String || spec->type == ParamType::Path))
      value = ParamValue(text);
    if (!value)
      fail_set(place,
               key + ": expected " + spec->expected_text() + ", got " +
                   (parsed ? got_phrase(*parsed->get("v")) : "\"" + text + "\" (not a TOML value)"),
               "");
    if (const auto msg = check_value(*spec, *value); !msg.empty()) fail_set(place, key + ": " + msg, "");
    set(key, *value, "--set");
  }

 private:
  const ParameterTable& table() const { return cfg_.table_; }

  static std::string label(const std::string& path, const std::string& context) {
    return context.empty() ? path : path + " (variant " + context + ")";
  }

  [[noreturn]] void fail(const std::string& place, const std::string& what,
                         const std::string& fix = "") const {
    throw InputError(input_message(label_, place, what, fix));
  }
  [[noreturn]] static void fail_set(const std::string& place, const std::string& what,
                                    const std::string& fix) {
    throw InputError(input_message(place, "", what, fix));
  }

  [[noreturn]] void unknown(const std::string& path, const std::string& place,
                            const std::string& context, const std::string& got,
                            bool from_set) const {
    std::string what, fix;
    if (table().is_table(path)) {
      what = label(path, context) + ": expected a table" + (got.empty() ? "" : ", got " + got);
      fix = "give keys inside it, e.g. [" + path + "] with one key per line";
    } else {
      const std::string s = table().suggest(path);
      what = label(path, context) + ": unknown key" + (s.empty() ? "" : ", did you mean " + s + "?");
      if (s.empty()) fix = "the valid keys are listed by --help-case and in docs/case-file.md";
    }
    if (from_set) fail_set(place, what, fix);
    fail(place, what, fix);
  }

  const ParamSpec* find_or_fail(const std::string& path, const std::string& place,
                                const std::string& context, const std::string& got) const {
    if (const ParamSpec* spec = table().find(path)) return spec;
    unknown(path, place, context, got, false);
  }

  void check(const ParamSpec& spec, const ParamValue& v, const std::string& place,
             const std::string& what_key) const {
    if (const auto msg = check_value(spec, v); !msg.empty()) fail(place, what_key + ": " + msg);
  }

  void set(const std::string& key, const ParamValue& v, const std::string& where) {
    cfg_.values_[key] = CaseConfig::Entry{v, where};
    cfg_.register_instances(key, where);
  }

  CaseConfig& cfg_;
  std::string label_;
};

CaseConfig CaseConfig::load(const fs::path& file, const std::string& variant,
                            const std::vector<std::string>& overrides,
                            const ParameterTable& table) {
  CaseConfig cfg(table);
  cfg.file_ = file;
  cfg.base_dir_ = normal_dir(fs::absolute(file).parent_path());
  cfg.variant_ = variant;
  const std::string label = file.string();

  std::error_code ec;
  if (!fs::exists(file, ec))
    throw InputError(input_message(label, "", "case file not found", "check the path"));
  if (fs::is_directory(file, ec))
    throw InputError(input_message(label, "", "is a directory, not a case file",
                                   "give the path of the .toml case file"));
  std::ifstream in(file, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  if (!in)
    throw InputError(input_message(label, "", "cannot read the case file", "check permissions"));

  toml::table root;
  try {
    root = toml::parse(text.str(), std::string_view(label));
  } catch (const toml::parse_error& e) {
    const auto& b = e.source().begin;
    throw InputError(input_message(label, std::to_string(b.line) + ":" + std::to_string(b.column),
                                   "TOML syntax error: " + std::string(e.description())));
  }

  CaseLoader loader(cfg, label);
  std::vector<CaseLoader::Item> items;
  loader.walk(root, "", items, "");
  loader.apply(std::move(items), "", true);

  // Every variant is validated, so a typo in one not chosen today is still caught now; only
  // the chosen one is applied.
  std::vector<std::pair<std::size_t, std::string>> names;  // (line, name): file order
  if (const toml::node* vars = root.get("variants")) {
    const auto line = vars->source().begin.line;
    if (!vars->is_table())
      throw InputError(input_message(label, std::to_string(line), "variants: expected a table",
                                     "write each variant as [variants.NAME]"));
    for (const auto& [k, v] : *vars->as_table()) {
      const std::string name(k.str());
      const std::string place = std::to_string(k.source().begin.line);
      if (!valid_name(name))
        throw InputError(input_message(label, place, "variants." + name + ": invalid name",
                                       "use letters, digits, '_' and '-' only"));
      if (!v.is_table())
        throw InputError(input_message(label, place, "variants." + name + ": expected a table",
                                       "write it as [variants." + name + "] with dotted keys"));
      std::vector<CaseLoader::Item> vitems;
      loader.walk(*v.as_table(), "", vitems, name);
      loader.apply(std::move(vitems), name, name == variant);
      names.emplace_back(k.source().begin.line, name);
    }
  }
  std::sort(names.begin(), names.end());
  if (!variant.empty() &&
      std::none_of(names.begin(), names.end(), [&](const auto& n) { return n.second == variant; })) {
    std::string list;
    for (const auto& n : names) list += (list.empty() ? "" : ", ") + n.second;
    throw InputError(input_message(label, "", "unknown variant \"" + variant + "\"",
                                   list.empty() ? "the file defines no [variants.NAME] tables"
                                                : "available variants: " + list));
  }

  for (const auto& o : overrides) loader.apply_override(o);
  cfg.finish();
  return cfg;
}

CaseConfig CaseConfig::from_overrides(const std::vector<std::string>& overrides,
                                      const fs::path& base_dir, const ParameterTable& table) {
  CaseConfig cfg(table);
  cfg.base_dir_ = normal_dir(base_dir);
  CaseLoader loader(cfg, "");
  for (const auto& o : overrides) loader.apply_override(o);
  cfg.finish();
  return cfg;
}

void CaseConfig::register_instances(const std::string& path, const std::string& where) {
  const auto seg = split_key(path);
  for (const auto& spec : table_.specs()) {
    const auto s = split_key(spec.key);
    if (s.size() < seg.size()) continue;
    bool match = true;
    for (std::size_t j = 0; j < seg.size() && match; ++j) match = s[j] == "*" || s[j] == seg[j];
    if (!match) continue;
    for (std::size_t j = 0; j < seg.size(); ++j) {
      if (s[j] != "*") continue;
      const std::string inst = join_segments(seg, j + 1);
      if (std::none_of(instances_.begin(), instances_.end(),
                       [&](const Instance& i) { return i.path == inst; }))
        instances_.push_back({inst, where});
    }
  }
}

std::vector<std::string> CaseConfig::expand(const std::string& spec_key) const {
  std::vector<std::string> partial{""};
  for (const auto& s : split_key(spec_key)) {
    std::vector<std::string> next;
    for (const auto& p : partial) {
      if (s != "*") {
        next.push_back(p.empty() ? s : p + "." + s);
        continue;
      }
      for (const auto& name : instance_names(p)) next.push_back(p + "." + name);
    }
    partial = std::move(next);
  }
  return partial;
}

void CaseConfig::finish() {
  const std::string label = file_.string();
  for (const auto& spec : table_.specs()) {
    const bool wild = spec.key.find('*') != std::string::npos;
    for (const auto& key : expand(spec.key)) {
      if (values_.count(key)) continue;
      if (!spec.default_text.empty()) {
        values_[key] = Entry{parse_default(spec), "default"};
      } else if (spec.required) {
        const auto seg = split_key(key);
        const std::string parent = join_segments(seg, seg.size() - 1);
        std::string where = label;
        if (wild) {
          for (const auto& i : instances_)
            if (i.path == parent) where = i.where;
        }
        std::string need = spec.expected_text();
        if (!spec.range_text().empty()) need += ", " + spec.range_text();
        if (!spec.choices.empty()) {
          need = "one of";
          for (const auto& c : spec.choices) need += " " + c;
        }
        const std::string fix =
            label.empty() ? "give it with --set " + key + "=VALUE (" + need + ")"
                          : "add " + seg.back() + " = VALUE" +
                                (parent.empty() ? "" : " under [" + parent + "]") + " (" + need + ")";
        throw InputError(input_message(where, "", key + ": required key missing", fix));
      }
    }
  }
  // case.scale: the whole case at another Froude scale, applied to the resolved values (set or
  // defaulted) so that every stage reads the same scaled case (froude_scale.hpp).
  const double lambda = real("case.scale");  // the read is forgotten just below
  if (lambda != 1)
    for (auto& [key, e] : values_)
      if (const ParamSpec* spec = table_.find(key)) detail::froude_scale(key, *spec, lambda, e.value);
  read_->clear();  // what loading looked at is no stage's reading
}

const CaseConfig::Entry& CaseConfig::entry(const std::string& key, ParamType wanted) const {
  const ParamSpec* spec = table_.find(key);
  if (!spec) throw Error("case parameter '" + key + "' is not declared in the parameter table");
  const bool textual = [](ParamType t) { return t == ParamType::String || t == ParamType::Path; }(
      spec->type);
  const bool ok = spec->type == wanted || (wanted == ParamType::Real && spec->type == ParamType::Int) ||
                  (textual && (wanted == ParamType::String || wanted == ParamType::Path));
  if (!ok)
    throw Error("case parameter '" + key + "' is " + type_name(spec->type) + ", read as " +
                type_name(wanted));
  read_->insert(key);
  const auto it = values_.find(key);
  if (it == values_.end()) {
    const auto seg = split_key(key);
    const std::string parent = join_segments(seg, seg.size() - 1);
    throw InputError(input_message(
        file_.string(), "", key + ": not set, but this case needs it",
        "add " + seg.back() + " = VALUE" + (parent.empty() ? "" : " under [" + parent + "]") +
            " (" + spec->expected_text() + ") or give --set " + key + "=VALUE"));
  }
  return it->second;
}

bool CaseConfig::has(const std::string& key) const {
  if (!table_.find(key))
    throw Error("case parameter '" + key + "' is not declared in the parameter table");
  read_->insert(key);
  return values_.count(key) > 0;
}

double CaseConfig::real(const std::string& key) const {
  const auto& v = entry(key, ParamType::Real).value;
  if (const auto* i = std::get_if<std::int64_t>(&v)) return static_cast<double>(*i);
  return std::get<double>(v);
}
std::int64_t CaseConfig::integer(const std::string& key) const {
  return std::get<std::int64_t>(entry(key, ParamType::Int).value);
}
bool CaseConfig::boolean(const std::string& key) const {
  return std::get<bool>(entry(key, ParamType::Bool).value);
}
std::string CaseConfig::string(const std::string& key) const {
  return std::get<std::string>(entry(key, ParamType::String).value);
}
Vec3 CaseConfig::vec3(const std::string& key) const {
  return std::get<Vec3>(entry(key, ParamType::Vec3).value);
}
std::vector<std::string> CaseConfig::strings(const std::string& key) const {
  return std::get<std::vector<std::string>>(entry(key, ParamType::StringList).value);
}
fs::path CaseConfig::path(const std::string& key) const {
  const fs::path p = std::get<std::string>(entry(key, ParamType::Path).value);
  fs::path r = (p.is_absolute() ? p : base_dir_ / p).lexically_normal();
  // "dir/." normalises to "dir/": drop the trailing separator so the path names the folder.
  if (r.filename().empty() && r.has_parent_path() && r != r.root_path()) r = r.parent_path();
  return r;
}

std::vector<std::string> CaseConfig::instances(const std::string& prefix) const {
  read_->insert(prefix + ".*");
  return instance_names(prefix);
}

std::vector<std::string> CaseConfig::instance_names(const std::string& prefix) const {
  std::vector<std::string> out;
  const std::size_t n = prefix.empty() ? 0 : prefix.size() + 1;
  for (const auto& i : instances_) {
    if (i.path.size() <= n || (n && i.path.compare(0, n, prefix + ".") != 0)) continue;
    const std::string rest = i.path.substr(n);
    if (rest.find('.') == std::string::npos) out.push_back(rest);
  }
  return out;
}

std::string CaseConfig::where(const std::string& key) const {
  read_->insert(key);
  const auto it = values_.find(key);
  return it == values_.end() ? "" : it->second.where;
}

std::vector<std::pair<std::string, std::string>> CaseConfig::resolved() const {
  // Sort key: (group, instance, spec): the keys of one instance stay together, groups and
  // keys in table order, instances in their order of appearance.
  const auto& specs = table_.specs();
  std::vector<std::tuple<std::size_t, std::size_t, std::size_t, std::string>> rows;
  for (std::size_t i = 0; i < specs.size(); ++i) {
    const auto seg = split_key(specs[i].key);
    std::size_t last_wild = 0;
    for (std::size_t j = 0; j < seg.size(); ++j)
      if (seg[j] == "*") last_wild = j + 1;
    std::size_t group = i;
    if (last_wild) {
      const std::string pattern = join_segments(seg, last_wild);
      for (std::size_t g = 0; g < i && group == i; ++g) {
        const auto gseg = split_key(specs[g].key);
        if (gseg.size() >= last_wild && join_segments(gseg, last_wild) == pattern) group = g;
      }
    }
    for (const auto& key : expand(specs[i].key)) {
      if (!values_.count(key)) continue;
      std::size_t inst = 0;
      if (last_wild) {
        const std::string ipath = join_segments(split_key(key), last_wild);
        while (inst < instances_.size() && instances_[inst].path != ipath) ++inst;
      }
      rows.emplace_back(group, inst, i, key);
    }
  }
  std::sort(rows.begin(), rows.end());
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& r : rows) out.emplace_back(std::get<3>(r), format_value(values_.at(std::get<3>(r)).value));
  return out;
}

}  // namespace sphworks::io
