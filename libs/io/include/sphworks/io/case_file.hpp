#pragma once
// A loaded case: every key of a TOML case file, checked against the parameter table, with the
// place each value came from. Layers apply in this order, later ones winning:
//   1. the table's defaults,
//   2. the case file,
//   3. the selected variant ([variants.NAME] tables of the same file, dotted keys inside),
//   4. `--set key=value` overrides from the command line, in the order given.
// Every layer is validated the same way (unknown keys with a "did you mean", types, ranges,
// choices); any problem is a one-line sphworks::InputError naming the file, line and key.
#include "sphworks/io/parameters.hpp"

#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace sphworks::io {

class CaseConfig {
 public:
  /// Reads and validates `file`, applies `variant` (if not empty) and then `overrides`
  /// ("key=value", the value a TOML value; a bare word is accepted for string keys).
  static CaseConfig load(const std::filesystem::path& file, const std::string& variant = "",
                         const std::vector<std::string>& overrides = {},
                         const ParameterTable& table = case_parameters());
  /// A case given on the command line only; relative paths resolve against `base_dir`.
  static CaseConfig from_overrides(const std::vector<std::string>& overrides,
                                   const std::filesystem::path& base_dir,
                                   const ParameterTable& table = case_parameters());

  /// True when the key was set (file, variant, --set) or has a default. Throws sphworks::Error
  /// for a key the table does not declare (a typo in the calling code).
  bool has(const std::string& key) const;

  // Typed access. A key that is neither set nor defaulted throws InputError (so a stage that
  // needs an optional key, e.g. a mesh's file, reports it the same way); asking for the wrong
  // type throws sphworks::Error. real() also reads Int keys.
  double real(const std::string& key) const;
  std::int64_t integer(const std::string& key) const;
  bool boolean(const std::string& key) const;
  std::string string(const std::string& key) const;
  Vec3 vec3(const std::string& key) const;
  std::vector<std::string> strings(const std::string& key) const;
  /// A Path or String key resolved against the case file's directory (absolute result).
  std::filesystem::path path(const std::string& key) const;

  /// Names of the instances under `prefix` in order of first appearance (file order, then the
  /// variant's, then --set's): instances("geometry") -> {"tank", "water", "box"}.
  std::vector<std::string> instances(const std::string& prefix) const;

  /// Where the key's value came from: "case.toml:12", "case.toml:30 (variant fine)", "--set",
  /// "default", or "" when not set.
  std::string where(const std::string& key) const;

  /// The case file as given (empty for from_overrides).
  const std::filesystem::path& file() const { return file_; }
  /// Directory relative paths are resolved against (absolute).
  const std::filesystem::path& base_dir() const { return base_dir_; }
  std::string variant() const { return variant_; }
  const ParameterTable& table() const { return table_; }

  /// Every key with its final value as a TOML literal, in table order (instances in their
  /// order), defaults included: for manifests and logs.
  std::vector<std::pair<std::string, std::string>> resolved() const;

  /// Every key a stage asked for (has, where, the typed getters, path), and for instances() the
  /// prefix with ".*" appended: what sph-run compares to decide whether a stage must run again
  /// (docs/sph-run.md). Copies of a config share the record.
  std::set<std::string> read_keys() const { return *read_; }
  /// The value of `key` as a TOML literal, followed by " # default" when the table's default
  /// (a preset may replace it), "" when neither set nor defaulted; for a "prefix.*" key, the
  /// instance names as a TOML string list. Marks nothing as read.
  std::string value_text(const std::string& key) const;

 private:
  struct Entry {
    ParamValue value;
    std::string where;
  };
  struct Instance {
    std::string path;   // "geometry.tank"
    std::string where;  // where it first appeared
  };
  friend class CaseLoader;

  explicit CaseConfig(const ParameterTable& table) : table_(table) {}
  const Entry& entry(const std::string& key, ParamType wanted) const;
  std::vector<std::string> instance_names(const std::string& prefix) const;  // marks nothing
  void register_instances(const std::string& path, const std::string& where);
  std::vector<std::string> expand(const std::string& spec_key) const;
  void finish();  // fills defaults, checks required keys

  ParameterTable table_;  // a copy: small, and a config must never outlive its table
  std::filesystem::path file_, base_dir_;
  std::string variant_;
  std::map<std::string, Entry> values_;
  std::vector<Instance> instances_;
  std::shared_ptr<std::set<std::string>> read_ = std::make_shared<std::set<std::string>>();
};

/// The run folder of a case when none is given: runs/<case.name, or the case file's folder
/// name>/<variant, or "default">, relative to the working directory.
std::filesystem::path default_run_dir(const CaseConfig& config, const std::string& variant);

/// Writes the keys `config` was asked for, one "key = value" line each (value_text; an unset
/// key has an empty value), to `file` through a temporary name: the record a stage leaves for
/// sph-run (its --record option).
void write_key_record(const CaseConfig& config, const std::filesystem::path& file);

}  // namespace sphworks::io
