#pragma once
// The parameter table: every key a case file may hold is declared here once, with its type,
// unit, range or choices, default and help text. The same table drives TOML parsing and
// validation (CaseConfig), `--set key=value` overrides, the `--help-case` text and the
// reference part of docs/case-file.md, so none of these can disagree with the others.
//
// Keys are dotted paths ("lattice.dr"). A `*` segment matches any single name and declares
// named instances: "geometry.*.type" accepts [geometry.tank] type = "box", [geometry.water]...
#include "sphworks/core/particle_set.hpp"  // sphworks::Vec3

#include <cstdint>
#include <initializer_list>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace sphworks::io {

/// What a key holds. Path is a string that names a file, resolved relative to the case file.
enum class ParamType { Bool, Int, Real, String, Path, Vec3, StringList };

/// Short name of a type for tables ("real", "vec3", ...).
std::string type_name(ParamType t);
/// Phrase for error messages ("a real number", "a 3-vector [x, y, z]", ...).
std::string type_phrase(ParamType t);

/// One declared key. Built with the constructor and the chainable modifiers below, e.g.
///   ParamSpec("lattice.dr", ParamType::Real, "m", "Lattice spacing").above(0).require()
struct ParamSpec {
  std::string key;                   ///< dotted path, `*` segments match any instance name
  ParamType type = ParamType::Real;
  std::string unit;                  ///< "m", "kg/m^3", "dr" (multiples of δr), "deg" or ""
  std::optional<double> min, max;    ///< numeric range (Int, Real; each component of a Vec3)
  bool min_exclusive = false;
  bool max_exclusive = false;
  std::string default_text;          ///< TOML literal of the default, "" for none
  bool required = false;             ///< must be given (per instance for wildcard keys)
  std::vector<std::string> choices;  ///< allowed names (String; each element of a StringList)
  std::string help;

  ParamSpec() = default;
  ParamSpec(std::string key_, ParamType type_, std::string unit_, std::string help_);

  ParamSpec& above(double v);        ///< > v
  ParamSpec& at_least(double v);     ///< >= v
  ParamSpec& below(double v);        ///< < v
  ParamSpec& at_most(double v);      ///< <= v
  ParamSpec& defaults_to(std::string toml_literal);
  ParamSpec& require();
  ParamSpec& one_of(std::initializer_list<std::string> names);

  /// "> 0", ">= 0", "[0, 9]", "(0, 1]" or "" when unbounded.
  std::string range_text() const;
  /// Type with unit, for messages: "a real number (m)".
  std::string expected_text() const;
};

/// A checked value. Int keys hold int64, Real keys double (integers in the file are converted),
/// String and Path keys std::string, Vec3 keys Vec3, StringList keys a vector of strings.
using ParamValue =
    std::variant<bool, std::int64_t, double, std::string, Vec3, std::vector<std::string>>;

/// The value as a TOML literal: true, 42, 0.01, "box", [0, 0, -9.81], ["x", "y"].
std::string format_value(const ParamValue& v);

/// Checks the range and the choices of an already typed value: "" when fine, otherwise what is
/// wrong ("out of range: got 0, must be > 0 (m)").
std::string check_value(const ParamSpec& spec, const ParamValue& v);

/// Splits a dotted key into its segments.
std::vector<std::string> split_key(const std::string& key);

/// An ordered set of ParamSpecs with wildcard-aware look-up.
class ParameterTable {
 public:
  /// Adds a key; throws sphworks::Error on a malformed or duplicate declaration (a bug in the
  /// table, not in the input).
  void add(const ParamSpec& spec);
  /// Describes a top-level table (a section of the reference): "lattice", "geometry".
  void describe_section(const std::string& name, const std::string& help);

  /// The spec whose key matches `key` (exact segments or `*`), an exact match preferred over a
  /// wildcard one; nullptr when none.
  const ParamSpec* find(const std::string& key) const;
  /// True when `path` is a proper prefix of some key (a table such as "geometry.tank").
  bool is_table(const std::string& path) const;
  /// The closest valid key to an unknown `key` (Levenshtein distance over keys with the
  /// wildcards filled in from `key` and truncated to its depth), "" when nothing is close.
  std::string suggest(const std::string& key) const;

  const std::vector<ParamSpec>& specs() const { return specs_; }

  /// Plain-text reference for `--help-case`.
  std::string help_text() const;
  /// Markdown reference: one section per top-level table, one row per key.
  std::string markdown() const;

 private:
  struct Section {
    std::string name, help;
  };
  std::vector<std::string> section_order() const;
  std::string section_help(const std::string& name) const;

  std::vector<ParamSpec> specs_;
  std::vector<std::vector<std::string>> segments_;  // split keys, parallel to specs_
  std::vector<Section> sections_;
};

/// The table of every case-file key of sphworks (defined in case_parameters.cpp).
const ParameterTable& case_parameters();

}  // namespace sphworks::io
