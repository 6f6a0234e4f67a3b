#include "sphworks/pipeline/manifest.hpp"

#include "sphworks/core/error.hpp"
#include "sphworks/io/atomic_file.hpp"

#include <nlohmann/json.hpp>

#include <ctime>
#include <fstream>

namespace sphworks::pipeline {
namespace {

using json = nlohmann::ordered_json;  // the parameters keep the case's order
constexpr const char* kFormat = "sphworks-run-manifest";
constexpr int kVersion = 1;

json to_json(const StageRecord& s) {
  return json{{"name", s.name},
              {"action", s.action},
              {"status", s.status},
              {"commands", s.commands},
              {"exit_code", s.exit_code},
              {"started", s.started},
              {"finished", s.finished},
              {"seconds", s.seconds},
              {"pid", s.pid},
              {"fingerprint", s.fingerprint},
              {"launch_fingerprint", s.launch_fingerprint},
              {"keys", s.keys},
              {"outputs", s.outputs}};
}

StageRecord stage_from_json(const json& j) {
  StageRecord s;
  s.name = j.at("name").get<std::string>();
  s.action = j.value("action", "");
  s.status = j.at("status").get<std::string>();
  s.commands = j.value("commands", std::vector<std::string>{});
  s.exit_code = j.value("exit_code", 0);
  s.started = j.value("started", "");
  s.finished = j.value("finished", "");
  s.seconds = j.value("seconds", 0.0);
  s.pid = j.value("pid", 0L);
  s.fingerprint = j.value("fingerprint", "");
  s.launch_fingerprint = j.value("launch_fingerprint", "");
  s.keys = j.value("keys", std::map<std::string, std::string>{});
  s.outputs = j.value("outputs", std::map<std::string, std::string>{});
  return s;
}

}  // namespace

const StageRecord* Manifest::stage(const std::string& name) const {
  for (const auto& s : stages)
    if (s.name == name) return &s;
  return nullptr;
}

StageRecord& Manifest::stage_for_update(const std::string& name) {
  for (auto& s : stages)
    if (s.name == name) return s;
  stages.push_back({});
  stages.back().name = name;
  return stages.back();
}

Manifest read_manifest(const std::filesystem::path& file) {
  const std::string fix = "; move it away, or give --force to run every stage again";
  std::ifstream in(file);
  if (!in) throw InputError(file.string() + ": cannot be read" + fix);
  Manifest m;
  try {
    const json j = json::parse(in);
    if (j.value("format", "") != kFormat)
      throw InputError(file.string() + ": not a sph-run manifest (no \"format\": \"" + kFormat +
                       "\")" + fix);
    if (j.value("version", 0) > kVersion)
      throw InputError(file.string() + ": manifest version " + std::to_string(j.value("version", 0)) +
                       " is newer than this sph-run's " + std::to_string(kVersion) + fix);
    const json& c = j.at("case");
    m.case_file = c.value("file", "");
    m.case_sha256 = c.value("sha256", "");
    m.case_name = c.value("name", "");
    m.variant = c.value("variant", "");
    m.sets = c.value("sets", std::vector<std::string>{});
    m.np = j.value("np", 1);
    m.command = j.value("command", "");
    m.host = j.value("host", "");
    m.started = j.value("started", "");
    m.finished = j.value("finished", "");
    m.status = j.value("status", "");
    const json params = j.value("parameters", json::object());  // items() must not dangle
    for (const auto& [k, v] : params.items()) m.parameters.emplace_back(k, v.get<std::string>());
    m.inputs = j.value("inputs", std::map<std::string, std::string>{});
    m.software = j.value("software", std::map<std::string, std::string>{});
    const json stages = j.value("stages", json::array());
    for (const auto& s : stages) m.stages.push_back(stage_from_json(s));
  } catch (const json::exception& e) {
    throw InputError(file.string() + ": not a readable sph-run manifest (" + e.what() + ")" + fix);
  }
  return m;
}

void write_manifest(const Manifest& m, const std::filesystem::path& file) {
  // Parameters keep the case's order: an array of pairs would be exact, but an object reads
  // better; nlohmann's ordered_json keeps insertion order.
  nlohmann::ordered_json params = nlohmann::ordered_json::object();
  for (const auto& [k, v] : m.parameters) params[k] = v;
  nlohmann::ordered_json j;
  j["format"] = kFormat;
  j["version"] = kVersion;
  j["status"] = m.status;
  j["command"] = m.command;
  j["host"] = m.host;
  j["started"] = m.started;
  j["finished"] = m.finished;
  j["np"] = m.np;
  j["case"] = {{"file", m.case_file}, {"sha256", m.case_sha256}, {"name", m.case_name},
               {"variant", m.variant}, {"sets", m.sets}};
  j["software"] = m.software;
  j["inputs"] = m.inputs;
  nlohmann::ordered_json stages = nlohmann::ordered_json::array();
  for (const auto& s : m.stages) stages.push_back(to_json(s));
  j["stages"] = stages;
  j["parameters"] = params;
  io::AtomicFile out_file(file);
  {
    std::ofstream out(out_file.temp_path());
    out << j.dump(2) << "\n";
    if (!out) throw InputError(file.string() + ": cannot write the manifest; check the folder");
  }
  out_file.commit();
}

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

}  // namespace sphworks::pipeline
