#pragma once
// The manifest of a run folder (manifest.json, docs/sph-run.md): what ran, with which
// parameters, inputs and software, how long each stage took and how it ended. sph-run reads
// the previous one to decide which stages to skip and whether to resume the solver.
#include <filesystem>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace sphworks::pipeline {

struct StageRecord {
  std::string name;    ///< particles, walls, solve, post
  std::string action;  ///< ran, resumed, skipped
  std::string status;  ///< running, ok, failed, interrupted
  std::vector<std::string> commands;  ///< the command lines, shell-quoted
  int exit_code = 0;
  std::string started, finished;  ///< ISO 8601, UTC
  double seconds = 0.0;           ///< wall clock of this invocation's work on the stage
  long pid = 0;                   ///< of the running command (a test kills it by this)
  /// SHA-256 of the keys the stage read (its --record) and of its input files, evaluated
  /// when it finished: equal on the next run means nothing it depends on changed.
  std::string fingerprint;
  /// SHA-256 of every key and input file when it started: an interrupted solve resumes from
  /// its checkpoint only when this is unchanged.
  std::string launch_fingerprint;
  std::map<std::string, std::string> keys;     ///< the keys it read and their values
  std::map<std::string, std::string> outputs;  ///< its main output files and their SHA-256
};

struct Manifest {
  std::string case_file, case_sha256, case_name, variant;
  std::vector<std::string> sets;
  int np = 1;
  std::string command, host, started, finished;
  std::string status;  ///< running, ok, failed, interrupted
  std::vector<std::pair<std::string, std::string>> parameters;  ///< every key, its value
  std::map<std::string, std::string> inputs;    ///< input files (the case, geometry) -> SHA-256
  std::map<std::string, std::string> software;  ///< sphworks and library versions
  std::vector<StageRecord> stages;

  /// The record of a stage, nullptr when absent.
  const StageRecord* stage(const std::string& name) const;
  /// The record of a stage, appended when absent.
  StageRecord& stage_for_update(const std::string& name);
};

/// Reads `file`. InputError naming the file and the fault when it is no sph-run manifest.
Manifest read_manifest(const std::filesystem::path& file);
/// Writes `file` through a temporary name, so that a crash leaves the old or the new one.
void write_manifest(const Manifest& manifest, const std::filesystem::path& file);
/// Now as ISO 8601 UTC, "2026-12-20T20:31:07Z".
std::string utc_now();

}  // namespace sphworks::pipeline
