#include "sphworks/pipeline/pipeline.hpp"

#include "sphworks/core/error.hpp"
#include "sphworks/core/version.hpp"
#include "sphworks/io/case_file.hpp"
#include "sphworks/pipeline/hashing.hpp"
#include "sphworks/pipeline/manifest.hpp"
#include "sphworks/pipeline/process.hpp"
#include "stages.hpp"

#include <unistd.h>

#include <algorithm>
#include <optional>

namespace fs = std::filesystem;

namespace sphworks::pipeline {

const std::vector<std::string>& stage_names() {
  static const std::vector<std::string> names = {"particles", "walls", "solve", "post"};
  return names;
}

namespace {

using detail::Start;

std::string host_name() {
  char buf[256] = {};
  return ::gethostname(buf, sizeof buf - 1) == 0 ? buf : "";
}

std::string input_hashes(const std::vector<fs::path>& files) {
  std::string out;
  for (const auto& f : files) out += "input " + f.filename().string() + " " + sha256_file(f) + "\n";
  return out;
}

std::vector<std::string> key_names(const KeyRecord& r) {
  std::vector<std::string> keys;
  for (const auto& [k, v] : r) keys.push_back(k);
  return keys;
}

// What a stage depends on, evaluated now: the keys it read last time (post: every key, and the
// solve it post-processes), the files of the earlier stages it reads, the software revision.
std::string fingerprint(const std::string& stage, const KeyRecord& keys,
                        const io::CaseConfig& config, const fs::path& run_dir,
                        const Manifest& manifest) {
  std::string text = "stage " + stage + "\nrevision " + std::string(revision()) + "\n";
  if (stage == "post") {
    text += describe_all_keys(config);
    if (const auto* solve = manifest.stage("solve"))
      text += "solve " + solve->fingerprint + " " + solve->finished + "\n";
  } else {
    text += describe_keys(key_names(keys), config);
  }
  return sha256_text(text + input_hashes(detail::stage_inputs(stage, run_dir)));
}

// Everything a stage could depend on when it starts: an interrupted solve resumes only when
// this is the same.
std::string launch_fingerprint(const std::string& stage, const io::CaseConfig& config,
                               const fs::path& run_dir) {
  return sha256_text("launch " + stage + "\nrevision " + std::string(revision()) + "\n" +
                     describe_all_keys(config) + input_hashes(detail::stage_inputs(stage, run_dir)));
}

bool outputs_exist(const std::string& stage, const fs::path& run_dir) {
  for (const auto& f : detail::stage_outputs(stage, run_dir))
    if (!fs::exists(f)) return false;
  return stage != "post" || fs::is_directory(run_dir / "post");
}

enum class Action { Skip, Fresh, Resume };

const char* action_name(Action a) {
  return a == Action::Skip ? "skipped" : a == Action::Resume ? "resumed" : "ran";
}

Manifest new_manifest(const Request& r, const io::CaseConfig& config) {
  Manifest m;
  m.case_file = fs::absolute(r.case_file).lexically_normal().string();
  m.case_sha256 = sha256_file(r.case_file);
  m.case_name = config.string("case.name");
  m.variant = r.variant;
  m.sets = r.sets;
  m.np = r.np;
  m.command = r.command;
  m.host = host_name();
  m.started = utc_now();
  m.status = "running";
  m.parameters = config.resolved();
  m.inputs[m.case_file] = m.case_sha256;
  for (const auto& [key, value] : m.parameters) {
    const auto* spec = config.table().find(key);
    if (spec && spec->type == io::ParamType::Path && !value.empty()) {
      const fs::path p = config.path(key);
      m.inputs[p.string()] = sha256_file(p);
    }
  }
  m.software["sphworks"] = std::string(version()) + " (" + std::string(revision()) + ")";
  for (const auto& [name, v] : dependency_versions()) m.software[name] = v;
  return m;
}

}  // namespace

Result run_pipeline(const Request& r, Log& log) {
  const auto config = io::CaseConfig::load(r.case_file, r.variant, r.sets);
  const auto& names = stage_names();
  std::size_t force_index = names.size();
  if (!r.force_from.empty()) {
    const auto it = std::find(names.begin(), names.end(), r.force_from);
    if (it == names.end())
      throw InputError("sph-run: --force " + r.force_from +
                       ": not a stage; give particles, walls, solve or post");
    force_index = static_cast<std::size_t>(it - names.begin());
  }
  if (r.np < 1) throw InputError("sph-run: --np must be at least 1");

  Result result;
  result.run_dir = r.run_dir.empty() ? io::default_run_dir(config, r.variant) : r.run_dir;
  const fs::path dir = fs::absolute(result.run_dir).lexically_normal();
  const fs::path manifest_file = dir / "manifest.json";
  std::optional<Manifest> previous;
  // --force particles runs everything: an unreadable manifest is then no obstacle.
  if (fs::exists(manifest_file) && force_index > 0) previous = read_manifest(manifest_file);

  Manifest m = new_manifest(r, config);
  if (!r.dry_run) fs::create_directories(dir / "logs");
  bool upstream_ran = false;
  for (std::size_t i = 0; i < names.size(); ++i) {
    const std::string& stage = names[i];
    const StageRecord* before = previous ? previous->stage(stage) : nullptr;
    Action action = Action::Fresh;
    // Hashes every input file: computed only for a resume check or a stage that runs.
    std::optional<std::string> launch_cache;
    const auto launch = [&]() -> const std::string& {
      if (!launch_cache) launch_cache = launch_fingerprint(stage, config, dir);
      return *launch_cache;
    };
    if (i < force_index && !upstream_ran && before) {
      if (before->status == "ok" && outputs_exist(stage, dir) &&
          fingerprint(stage, before->keys, config, dir, m) == before->fingerprint)
        action = Action::Skip;
      else if (stage == "solve" && before->status != "ok" &&
               fs::exists(dir / "out" / "checkpoint.h5") && before->launch_fingerprint == launch())
        action = Action::Resume;
    }
    const auto start = action == Action::Resume ? Start::Resume : Start::Fresh;
    const auto commands = detail::stage_commands(stage, r, config, dir, start);
    if (r.dry_run) {
      log.info("sph-run: ", stage, ": ", action == Action::Skip ? "up to date, would skip"
                                         : action == Action::Resume ? "would resume"
                                                                    : "would run");
      for (const auto& c : commands) log.info("  ", shell_join(c));
      result.stages.push_back({stage, action_name(action), 0, 0.0});
      upstream_ran = upstream_ran || action != Action::Skip;
      continue;
    }
    if (action == Action::Skip) {
      StageRecord kept = *before;
      kept.action = "skipped";
      m.stages.push_back(kept);
      log.info("sph-run: ", stage, ": up to date (nothing it read changed), skipped");
      result.stages.push_back({stage, "skipped", 0, 0.0});
      continue;
    }

    StageRecord& rec = m.stage_for_update(stage);
    rec.action = action_name(action);
    rec.status = "running";
    rec.started = utc_now();
    rec.launch_fingerprint = launch();
    for (const auto& c : commands) rec.commands.push_back(shell_join(c));
    write_manifest(m, manifest_file);
    log.info("sph-run: ", stage, action == Action::Resume ? ": resuming from the checkpoint" : "",
             " (log: ", (dir / "logs" / (stage + ".log")).string(), ")");
    const fs::path record = detail::key_record_file(stage, dir);
    if (!record.empty()) fs::remove(record);
    ChildOutcome outcome;
    for (const auto& c : commands) {
      outcome = run_child(c, dir / "logs" / (stage + ".log"), r.quiet, [&](pid_t pid) {
        rec.pid = pid;
        write_manifest(m, manifest_file);
      });
      rec.seconds += outcome.seconds;
      if (outcome.exit_code != 0 || interrupted()) break;
    }
    rec.exit_code = outcome.exit_code;
    rec.finished = utc_now();
    rec.pid = 0;
    result.stages.push_back({stage, rec.action, outcome.exit_code, rec.seconds});
    if (interrupted() || outcome.exit_code != 0) {
      rec.status = interrupted() ? "interrupted" : "failed";
      m.status = rec.status;
      m.finished = rec.finished;
      write_manifest(m, manifest_file);
      result.exit_code = interrupted() ? 128 + interrupted() : outcome.exit_code;
      log.error("sph-run: ", stage, " ", rec.status, " (exit ", outcome.exit_code,
                outcome.signal ? ", signal " + std::to_string(outcome.signal) : std::string(),
                "); see ", (dir / "logs" / (stage + ".log")).string(),
                stage == "solve" ? "; the same command resumes it from its last checkpoint"
                                 : "; the same command runs it again (finished stages are skipped)");
      return result;
    }
    rec.keys = record.empty() ? KeyRecord{} : read_key_record(record);
    rec.fingerprint = fingerprint(stage, rec.keys, config, dir, m);
    rec.outputs.clear();
    for (const auto& f : detail::stage_outputs(stage, dir))
      rec.outputs[fs::relative(f, dir).string()] = sha256_file(f);
    rec.status = "ok";
    write_manifest(m, manifest_file);
    log.info("sph-run: ", stage, " done in ", format_duration(rec.seconds));
    upstream_ran = true;
  }
  if (!r.dry_run) {
    m.status = "ok";
    m.finished = utc_now();
    write_manifest(m, manifest_file);
  }
  return result;
}

}  // namespace sphworks::pipeline
