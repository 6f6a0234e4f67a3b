#pragma once
// The stages' command lines and files (internal to sphworks::pipeline).
#include "sphworks/io/case_file.hpp"
#include "sphworks/pipeline/pipeline.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace sphworks::pipeline::detail {

enum class Start { Fresh, Resume };

/// The executable `name` (sph-solve, ...) for `bin_dir`; InputError when it is not there.
std::filesystem::path stage_executable(const std::filesystem::path& bin_dir,
                                       const std::string& name);

/// The commands of a stage, in order (post runs several sph-post commands).
std::vector<std::vector<std::string>> stage_commands(const std::string& stage,
                                                     const Request& request,
                                                     const io::CaseConfig& config,
                                                     const std::filesystem::path& run_dir,
                                                     Start start);

/// Where a stage leaves its key record (its --record FILE); empty for post, which has none.
std::filesystem::path key_record_file(const std::string& stage, const std::filesystem::path& run_dir);

/// The files of the earlier stages a stage reads (their hashes are part of its fingerprint).
std::vector<std::filesystem::path> stage_inputs(const std::string& stage,
                                                const std::filesystem::path& run_dir);

/// The files a stage must have left for it to be skipped; their hashes go to the manifest.
std::vector<std::filesystem::path> stage_outputs(const std::string& stage,
                                                 const std::filesystem::path& run_dir);

}  // namespace sphworks::pipeline::detail
