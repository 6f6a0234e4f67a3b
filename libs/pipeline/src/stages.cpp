#include "stages.hpp"

#include "sphworks/core/error.hpp"

#include <unistd.h>

#include <sstream>
#include <thread>

namespace fs = std::filesystem;

namespace sphworks::pipeline::detail {
namespace {

std::vector<std::string> case_args(const Request& r) {
  std::vector<std::string> a = {fs::absolute(r.case_file).lexically_normal().string()};
  if (!r.variant.empty()) a.insert(a.end(), {"--variant", r.variant});
  for (const auto& s : r.sets) a.insert(a.end(), {"--set", s});
  return a;
}

std::vector<std::string> post_case_args(const Request& r) {
  auto a = case_args(r);
  a.insert(a.begin(), "--case");
  return a;
}

std::vector<std::string> join(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

std::string number(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

}  // namespace

fs::path stage_executable(const fs::path& bin_dir, const std::string& name) {
  for (const fs::path& p : {bin_dir / name, bin_dir.parent_path() / name / name}) {
    std::error_code ec;
    if (fs::is_regular_file(p, ec) && ::access(p.c_str(), X_OK) == 0) return p.lexically_normal();
  }
  throw InputError("sph-run: cannot find " + name + " next to sph-run (looked in " +
                   bin_dir.string() + " and " + (bin_dir.parent_path() / name).string() +
                   "); build every target (cmake --build build) or install them together");
}

fs::path key_record_file(const std::string& stage, const fs::path& run_dir) {
  if (stage == "post") return {};
  return run_dir / "logs" / (stage + ".keys");
}

std::vector<fs::path> stage_inputs(const std::string& stage, const fs::path& run_dir) {
  if (stage == "walls") return {run_dir / "surfaces.h5", run_dir / "fluid.h5"};
  if (stage == "solve") return {run_dir / "fluid.h5", run_dir / "walls.h5"};
  return {};
}

std::vector<fs::path> stage_outputs(const std::string& stage, const fs::path& run_dir) {
  if (stage == "particles") return {run_dir / "fluid.h5", run_dir / "surfaces.h5"};
  if (stage == "walls") return {run_dir / "walls.h5"};
  if (stage == "solve") return {run_dir / "out" / "checkpoint.h5", run_dir / "out" / "mass.csv"};
  return {};
}

std::vector<std::vector<std::string>> stage_commands(const std::string& stage, const Request& r,
                                                     const io::CaseConfig& config,
                                                     const fs::path& run_dir, Start start) {
  const std::string dir = run_dir.string();
  const std::string record = key_record_file(stage, run_dir).string();
  if (stage == "particles")
    return {join(join({stage_executable(r.bin_dir, "sph-mesh2particles").string()}, case_args(r)),
                 {"--out-dir", dir, "--record", record})};
  if (stage == "walls")
    return {join(join({stage_executable(r.bin_dir, "sph-wall").string()}, case_args(r)),
                 {"--run-dir", dir, "--record", record})};
  if (stage == "solve") {
    std::vector<std::string> cmd;
    if (r.np > 1) {
      cmd = r.mpiexec;
      if (cmd.empty()) throw InputError("sph-run: --np " + std::to_string(r.np) + " needs mpiexec");
      cmd.insert(cmd.end(), {"-n", std::to_string(r.np)});
      // Open MPI refuses root without this flag, and more ranks than cores without the other.
      if (::geteuid() == 0) cmd.push_back("--allow-run-as-root");
      if (static_cast<unsigned>(r.np) > std::thread::hardware_concurrency())
        cmd.push_back("--oversubscribe");
    }
    cmd.push_back(stage_executable(r.bin_dir, "sph-solve").string());
    cmd = join(cmd, case_args(r));
    cmd = join(cmd, {"--run-dir", dir, start == Start::Resume ? "--restart" : "--overwrite",
                     "--record", record});
    return {cmd};
  }
  if (stage == "post") {
    const std::string post = stage_executable(r.bin_dir, "sph-post").string();
    const auto c = post_case_args(r);
    std::vector<std::vector<std::string>> cmds;
    // A quarter of dr: on a curved surface (a terrain, a bucket) the wall constraint holds a
    // particle in front of its wall particles' tangent planes, which the triangles between them
    // can lie a little beyond; leaving through a wall means passing a whole layer.
    cmds.push_back({post, "check-walls", "--run", dir, "--tolerance",
                    number(0.25 * config.real("lattice.dr"))});
    if (!config.instances("probes").empty()) cmds.push_back(join({post, "plot", dir}, c));
    if (!config.instances("post.section").empty()) cmds.push_back(join({post, "discharge", dir}, c));
    for (const auto& lip : config.instances("post.jet"))
      cmds.push_back(join({post, "jet", dir, "--lip", lip}, c));
    cmds.push_back(join({post, "pressure-map", dir}, c));
    // Last: it reads what the commands above wrote.
    cmds.push_back(join({post, "summary", dir}, c));
    return cmds;
  }
  throw Error("stage_commands: unknown stage " + stage);
}

}  // namespace sphworks::pipeline::detail
