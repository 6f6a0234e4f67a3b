#pragma once
// SHA-256 (OpenSSL) of files and texts, and the key records the stages leave (--record): what
// sph-run compares to decide whether a stage's inputs changed.
#include "sphworks/io/case_file.hpp"

#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace sphworks::pipeline {

/// Hex SHA-256 of a file's bytes; "missing" when it does not exist. InputError when it exists
/// but cannot be read.
std::string sha256_file(const std::filesystem::path& file);
/// Hex SHA-256 of a text.
std::string sha256_text(const std::string& text);

/// A stage's key record: key -> value text, as io::write_key_record wrote it.
using KeyRecord = std::map<std::string, std::string>;
/// Reads a record; InputError naming the file and line when a line is not "key = value".
KeyRecord read_key_record(const std::filesystem::path& file);

/// The keys of `keys` evaluated against `config` now, one "key = value" line each; a Path key
/// is followed by the SHA-256 of the file it names, so a changed mesh or DEM counts as a
/// changed input although its name did not change.
std::string describe_keys(const std::vector<std::string>& keys, const io::CaseConfig& config);

/// Every key of `config` (CaseConfig::resolved, with the instance lists), described as above.
std::string describe_all_keys(const io::CaseConfig& config);

}  // namespace sphworks::pipeline
