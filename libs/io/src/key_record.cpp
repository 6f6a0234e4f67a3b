// The record of the case keys a stage read (CaseConfig::read_keys), for sph-run's decision
// whether a stage's inputs changed (docs/sph-run.md).
#include "sphworks/core/error.hpp"
#include "sphworks/io/atomic_file.hpp"
#include "sphworks/io/case_file.hpp"

#include <fstream>

namespace sphworks::io {

std::string CaseConfig::value_text(const std::string& key) const {
  const std::string wild = ".*";
  if (key.size() > wild.size() && key.compare(key.size() - wild.size(), wild.size(), wild) == 0)
    return format_value(instance_names(key.substr(0, key.size() - wild.size())));
  const auto it = values_.find(key);
  if (it == values_.end()) return "";
  // A default and the same value set in the file differ where a preset fills the defaults
  // (the solver's Resolver), so the origin is part of the text. A file's name is not its
  // content: sph-run hashes the files of Path keys itself.
  return format_value(it->second.value) + (it->second.where == "default" ? " # default" : "");
}

std::filesystem::path default_run_dir(const CaseConfig& config, const std::string& variant) {
  std::string name = config.string("case.name");
  if (name.empty()) name = config.file().parent_path().filename().string();
  return std::filesystem::path("runs") / name / (variant.empty() ? "default" : variant);
}

void write_key_record(const CaseConfig& config, const std::filesystem::path& file) {
  AtomicFile out_file(file);
  {
    std::ofstream out(out_file.temp_path());
    for (const auto& key : config.read_keys()) out << key << " = " << config.value_text(key) << "\n";
    if (!out) throw InputError(file.string() + ": cannot write the key record; check the folder");
  }
  out_file.commit();
}

}  // namespace sphworks::io
