// sph-run end to end (issue 9; docs/sph-run.md): the stages in their run folder, a changed key
// reruns exactly the stages downstream of it, an unchanged run skips everything, a solve of the
// spillway's `ci` variant killed with SIGKILL resumes from its checkpoint and ends where an
// uninterrupted run ends (bitwise on one rank with fixed threads, within 1e-9 m on two), and
// so does one stopped by SIGTERM to sph-run (the solver stops with a checkpoint); sweeps,
// refusals.
#include "test_support.hpp"

#include "sphworks/io/particle_file.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <map>
#include <thread>

namespace fs = std::filesystem;
using sphworks::test::quote;
using sphworks::test::run;

namespace {

const fs::path kCase = sphworks::test::source_dir() / "cases/hydrostatic-tank/case.toml";
// A short still tank: 2,880 fluid particles, about 150 steps.
const std::string kShort =
    "--set solver.t_end=0.1 --set output.interval=0.05 --set solver.threads=1";

std::string sph_run(const fs::path& dir, const std::string& args, const fs::path& case_file = kCase) {
  return quote(sphworks::test::app("sph-run")) + " " + quote(case_file) + " --run-dir " +
         quote(dir) + " " + args;
}

// The spillway's `ci` variant (cases/spillway): 0.2 s, about 100 steps, checkpoints every 40.
const fs::path kSpillway = sphworks::test::source_dir() / "cases/spillway/case.toml";

nlohmann::json manifest(const fs::path& dir) {
  std::ifstream in(dir / "manifest.json");
  return nlohmann::json::parse(in);
}

std::map<std::string, std::string> actions(const fs::path& dir) {
  std::map<std::string, std::string> a;
  const auto m = manifest(dir);  // a range over a temporary's member would dangle
  for (const auto& s : m["stages"]) a[s["name"]] = s["action"];
  return a;
}

using Actions = std::map<std::string, std::string>;

fs::path last_snapshot(const fs::path& dir) {
  fs::path last;
  for (const auto& e : fs::directory_iterator(dir / "out"))
    if (e.path().filename().string().rfind("snap_", 0) == 0 && e.path().extension() == ".h5" &&
        e.path() > last)
      last = e.path();
  return last;
}

// Starts sph-run and, once the first periodic checkpoint is there, either kills its sph-solve
// with SIGKILL or sends SIGTERM to sph-run itself (which passes it on: the solver stops after
// its step with a checkpoint); returns sph-run's exit status.
enum class Stop { KillSolve, TermRun };
int run_and_stop(const std::string& command, const fs::path& dir, Stop how = Stop::KillSolve) {
  const pid_t pid = ::fork();
  if (pid == 0) {  // exec: the shell becomes sph-run, so pid is sph-run's
    ::execl("/bin/sh", "sh", "-c", ("exec " + command + " -q >/dev/null 2>&1").c_str(), nullptr);
    ::_exit(127);
  }
  bool sent = false;
  for (int i = 0; i < 6000 && !sent; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    if (!fs::exists(dir / "out/checkpoint.h5") || !fs::exists(dir / "manifest.json")) continue;
    try {
      const auto m = manifest(dir);
      for (const auto& s : m["stages"])
        if (s["name"] == "solve" && s["status"] == "running" && s["pid"].get<long>() > 0) {
          sent = how == Stop::KillSolve
                     ? ::kill(static_cast<pid_t>(s["pid"].get<long>()), SIGKILL) == 0
                     : ::kill(pid, SIGTERM) == 0;
        }
    } catch (const std::exception&) {
      // the manifest is replaced by rename: a read never sees half of it, but be safe
    }
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  EXPECT_TRUE(sent) << "the solve ended before it could be stopped";
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

void expect_same_final_state(const fs::path& a_dir, const fs::path& b_dir, double tolerance) {
  const auto fa = last_snapshot(a_dir), fb = last_snapshot(b_dir);
  ASSERT_FALSE(fa.empty());
  ASSERT_EQ(fa.filename(), fb.filename());
  const auto a = sphworks::io::read_particle_file(fa), b = sphworks::io::read_particle_file(fb);
  ASSERT_EQ(a.particles.size(), b.particles.size());
  EXPECT_EQ(a.meta.step, b.meta.step);
  std::map<std::uint64_t, std::size_t> ia;
  for (std::size_t i = 0; i < a.particles.size(); ++i) ia[a.particles.id[i]] = i;
  double worst = 0;
  for (std::size_t i = 0; i < b.particles.size(); ++i) {
    const auto it = ia.find(b.particles.id[i]);
    ASSERT_NE(it, ia.end());
    const double d = (a.particles.position[it->second] - b.particles.position[i]).norm();
    worst = std::max(worst, d);
    if (tolerance == 0) {
      ASSERT_EQ(a.particles.position[it->second], b.particles.position[i]) << "id " << it->first;
      ASSERT_EQ(a.particles.velocity[it->second], b.particles.velocity[i]) << "id " << it->first;
      ASSERT_EQ(a.particles.pressure[it->second], b.particles.pressure[i]) << "id " << it->first;
    }
  }
  EXPECT_LE(worst, tolerance);
}

}  // namespace

TEST(SphRun, RunsTheStagesAndRerunsExactlyWhatAChangedKeyFeeds) {
  const fs::path dir = sphworks::test::scratch_dir() / "run";
  auto r = run(sph_run(dir, kShort));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(actions(dir), (Actions{{"particles", "ran"}, {"walls", "ran"}, {"solve", "ran"},
                                   {"post", "ran"}}));
  const auto m = manifest(dir);
  EXPECT_EQ(m["status"], "ok");
  EXPECT_EQ(m["parameters"]["solver.t_end"], "0.1");
  EXPECT_EQ(m["inputs"].size(), 1u);  // the case file: a box tank reads no geometry file
  EXPECT_FALSE(m["software"]["sphworks"].get<std::string>().empty());
  for (const auto& s : m["stages"]) {
    EXPECT_EQ(s["status"], "ok");
    EXPECT_EQ(s["exit_code"], 0);
    EXPECT_GT(s["seconds"].get<double>(), 0.0);
    EXPECT_EQ(s["fingerprint"].get<std::string>().size(), 64u);
  }
  EXPECT_TRUE(fs::exists(dir / "logs/solve.log"));
  EXPECT_TRUE(fs::exists(dir / "post"));

  r = run(sph_run(dir, kShort));  // nothing changed
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(actions(dir), (Actions{{"particles", "skipped"}, {"walls", "skipped"},
                                   {"solve", "skipped"}, {"post", "skipped"}}));

  // Each change reruns its stage and the later ones only.
  const std::vector<std::pair<std::string, Actions>> changes = {
      {"--set post.plot.moving_average=0",
       {{"particles", "skipped"}, {"walls", "skipped"}, {"solve", "skipped"}, {"post", "ran"}}},
      {"--set post.plot.moving_average=0 --set solver.t_end=0.06",
       {{"particles", "skipped"}, {"walls", "skipped"}, {"solve", "ran"}, {"post", "ran"}}},
      {"--set post.plot.moving_average=0 --set solver.t_end=0.06 --set geometry.tank.layers=2",
       {{"particles", "skipped"}, {"walls", "ran"}, {"solve", "ran"}, {"post", "ran"}}},
      {"--set post.plot.moving_average=0 --set solver.t_end=0.06 --set geometry.tank.layers=2 "
       "--set geometry.water.max=[0.3,0.3,0.45]",
       {{"particles", "ran"}, {"walls", "ran"}, {"solve", "ran"}, {"post", "ran"}}},
  };
  for (const auto& [sets, expected] : changes) {
    r = run(sph_run(dir, kShort + " " + sets));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_EQ(actions(dir), expected) << sets;
  }
  // --force runs a stage that is up to date, and the later ones.
  r = run(sph_run(dir, kShort + " --set post.plot.moving_average=0 --set solver.t_end=0.06 "
                                "--set geometry.tank.layers=2 --set geometry.water.max=[0.3,0.3,0.45] "
                                "--force solve"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(actions(dir), (Actions{{"particles", "skipped"}, {"walls", "skipped"},
                                   {"solve", "ran"}, {"post", "ran"}}));
}

TEST(SphRun, KilledSolveResumesBitForBitOnOneRank) {
  const fs::path base = sphworks::test::scratch_dir();
  const std::string args = "--variant ci --set solver.threads=2";  // a fixed thread count
  auto r = run(sph_run(base / "whole", args + " -q", kSpillway));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // The spillway case end to end: its generated geometry, the jet, pressure maps, the summary.
  for (const char* f : {"geometry/spillway.step", "geometry/spillway.stl", "post/jet_lip.csv",
                        "post/discharge_crest.csv", "post/pressure_spillway.pvd", "post/summary.csv"})
    EXPECT_TRUE(fs::exists(base / "whole" / f)) << f;
  EXPECT_EQ(manifest(base / "whole")["inputs"].size(), 2u);  // the case file and the valley DEM
  EXPECT_EQ(run_and_stop(sph_run(base / "killed", args, kSpillway), base / "killed"), 137);
  EXPECT_EQ(manifest(base / "killed")["stages"][2]["status"], "failed");
  r = run(sph_run(base / "killed", args, kSpillway));  // the same command
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(actions(base / "killed"), (Actions{{"particles", "skipped"}, {"walls", "skipped"},
                                               {"solve", "resumed"}, {"post", "ran"}}));
  EXPECT_NE(r.output.find("restart from"), std::string::npos) << r.output;
  expect_same_final_state(base / "whole", base / "killed", 0.0);

  // SIGTERM to sph-run: passed on, the solve stops after its step with a checkpoint.
  EXPECT_EQ(run_and_stop(sph_run(base / "termed", args, kSpillway), base / "termed", Stop::TermRun),
            143);
  EXPECT_EQ(manifest(base / "termed")["status"], "interrupted");
  r = run(sph_run(base / "termed", args, kSpillway));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(actions(base / "termed")["solve"], "resumed");
  expect_same_final_state(base / "whole", base / "termed", 0.0);
}

TEST(SphRun, KilledSolveResumesOnTwoRanksWithin1e9m) {
  const fs::path base = sphworks::test::scratch_dir();
  // 0.12 s: about 60 steps, the kill after the checkpoint at step 40.
  const std::string args = "--variant ci --set solver.t_end=0.12 --set solver.threads=1 --np 2";
  auto r = run(sph_run(base / "whole", args + " -q", kSpillway));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto steps = sphworks::io::read_particle_metadata(last_snapshot(base / "whole")).step;
  EXPECT_LE(steps, 200);  // the issue: within 1e-9 m over at most 200 steps
  EXPECT_EQ(run_and_stop(sph_run(base / "killed", args, kSpillway), base / "killed"), 137);
  r = run(sph_run(base / "killed", args, kSpillway));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(actions(base / "killed")["solve"], "resumed");
  expect_same_final_state(base / "whole", base / "killed", 1e-9);
}

TEST(SphRun, SweepRunsEveryValueInItsFolderAndTabulatesThem) {
  const fs::path dir = sphworks::test::scratch_dir() / "sweep";
  const auto r = run(sph_run(dir, kShort + " --set solver.t_end=0.05 "
                                           "--sweep geometry.water.max=[0.3,0.3,0.4],[0.3,0.3,0.45] -q"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* p : {"max=_0.3_0.3_0.4_", "max=_0.3_0.3_0.45_"}) {
    ASSERT_TRUE(fs::exists(dir / p / "manifest.json")) << p;
    EXPECT_EQ(manifest(dir / p)["status"], "ok");
  }
  const std::string table = sphworks::test::read_text(dir / "summary.csv");
  EXPECT_EQ(sphworks::test::count_lines(table), 3) << table;
  EXPECT_NE(table.find("geometry.water.max"), std::string::npos) << table;
  EXPECT_NE(table.find("\"[0.3,0.3,0.45]\""), std::string::npos) << table;
}

// SIGTERM during a sweep's first point stops the sweep there: the later points are not run,
// and the table has the interrupted point only (with its exit status).
TEST(SphRun, InterruptedSweepStopsAndTabulatesOnlyWhatRan) {
  const fs::path dir = sphworks::test::scratch_dir() / "sweep";
  EXPECT_EQ(run_and_stop(sph_run(dir, "--variant ci --set solver.threads=1 "
                                       "--sweep solver.t_end=0.2,0.15",
                                 kSpillway),
                         dir / "t_end=0.2", Stop::TermRun),
            143);
  EXPECT_EQ(manifest(dir / "t_end=0.2")["status"], "interrupted");
  EXPECT_FALSE(fs::exists(dir / "t_end=0.15"));
  const std::string table = sphworks::test::read_text(dir / "summary.csv");
  EXPECT_EQ(sphworks::test::count_lines(table), 2) << table;
  EXPECT_NE(table.find("t_end=0.2,0.2,143,"), std::string::npos) << table;
}

TEST(SphRun, RefusesBadInputInOneLineAndKeepsTheManifest) {
  const fs::path dir = sphworks::test::scratch_dir() / "run";
  fs::create_directories(dir);
  sphworks::test::write_text(dir / "manifest.json", "{ not json");
  auto r = run(sph_run(dir, kShort));
  sphworks::test::expect_one_line_input_error(r, {"manifest.json", "--force"});
  EXPECT_EQ(sphworks::test::read_text(dir / "manifest.json"), "{ not json");
  EXPECT_FALSE(fs::exists(dir / "fluid.h5"));

  r = run(sph_run(dir, "--set lattice.drr=0.1"));
  sphworks::test::expect_one_line_input_error(r, {"lattice.drr", "lattice.dr"});
  r = run(sph_run(dir, "--sweep solver.t_end"));
  sphworks::test::expect_one_line_input_error(r, {"--sweep", "KEY=V1,V2"});
  r = run(sph_run(dir, "--force solver"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
}

TEST(SphRun, DryRunSaysWhatWouldRunAndRunsNothing) {
  const fs::path dir = sphworks::test::scratch_dir() / "run";
  const auto r = run(sph_run(dir, kShort + " --np 2 --dry-run"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("solve: would run"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("-n 2"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir));
}

TEST(SphRun, VersionAnswersWithoutACaseFile) {
  // --version answers before the required case argument is checked.
  const auto v = run(quote(sphworks::test::app("sph-run")) + " --version");
  EXPECT_EQ(v.exit_code, 0) << v.output;
  EXPECT_NE(v.output.find("sph-run 0."), std::string::npos) << v.output;
  const auto h = run(quote(sphworks::test::app("sph-run")) + " --help");
  EXPECT_EQ(h.exit_code, 0) << h.output;
  EXPECT_EQ(run(quote(sphworks::test::app("sph-run"))).exit_code, 2);  // no case: bad usage
}
