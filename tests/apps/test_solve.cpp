// End-to-end tests of sph-solve: usage, the output files, each guard (message + a readable
// checkpoint of the last good step), open faces, refusal to overwrite, determinism and restart.
#include "sphworks/io/checkpoint_file.hpp"
#include "sphworks/io/particle_file.hpp"
#include "block_case.hpp"
#include "csv_table.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>
#include <tuple>
#include <vector>

namespace fs = std::filesystem;
using namespace sphworks;
using sphworks::test::block_run;
using sphworks::test::quote;
using sphworks::test::run;

namespace {

std::string solve_exe() { return quote(sphworks::test::app("sph-solve")); }

std::string solve(const fs::path& dir, const fs::path& case_file, const std::string& args = "") {
  return solve_exe() + " " + quote(case_file) + " --run-dir " + quote(dir) + " " + args;
}

}  // namespace

TEST(SphSolve, HelpVersionUsage) {
  EXPECT_EQ(run(solve_exe() + " --help").exit_code, 0);
  const auto v = run(solve_exe() + " --version");
  EXPECT_EQ(v.exit_code, 0);
  EXPECT_NE(v.output.find("sph-solve 0."), std::string::npos) << v.output;
  EXPECT_EQ(run(solve_exe() + " --bogus").exit_code, 2);
  sphworks::test::expect_one_line_input_error(run(solve_exe()), {"no case file given"});
  const auto keys = run(solve_exe() + " --help-case");
  EXPECT_EQ(keys.exit_code, 0);
  EXPECT_NE(keys.output.find("solver.preset"), std::string::npos);
}

TEST(SphSolve, MissingInputsAndTypos) {
  const auto dir = sphworks::test::scratch_dir();
  const auto c = block_run(dir, Vec3::Zero(), "");
  sphworks::test::expect_one_line_input_error(run(solve(dir, c, "-q --set solver.kernal=cubic")),
                                              {"solver.kernal", "solver.kernel"});
  sphworks::test::expect_one_line_input_error(run(solve(dir / "nowhere", c, "-q")),
                                              {"fluid.h5", "not found"});
  sphworks::test::expect_one_line_input_error(run(solve(dir, c, "-q --restart")),
                                              {"checkpoint.h5", "no checkpoint"});
}

TEST(SphSolve, WritesSnapshotsSeriesProbesAndCheckpoint) {
  const auto dir = sphworks::test::scratch_dir();
  const auto c = block_run(dir, Vec3::Zero(),
                           "[probes.V]\ntype = \"velocity\"\nposition = [0.05, 0.05, 0.06]\n");
  const auto r = run(solve(dir, c));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (int k = 0; k <= 5; ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "snap_%06d.h5", k);
    EXPECT_TRUE(fs::exists(dir / "out" / name)) << name;
  }
  const std::string xmf = sphworks::test::read_text(dir / "out/particles.xmf");
  EXPECT_NE(xmf.find("snap_000005.h5:/position"), std::string::npos) << xmf;
  const std::string probes = sphworks::test::read_text(dir / "out/probes.csv");
  EXPECT_EQ(probes.rfind("step,time [s],V_x [m/s],V_y [m/s],V_z [m/s]\n", 0), 0u) << probes;
  const auto ck = io::read_checkpoint(dir / "out/checkpoint.h5");
  EXPECT_GE(ck.state.reals.at("time"), 0.05 - 1e-9);
  EXPECT_EQ(ck.particles.particles.size(), 216u);
  // A second fresh run refuses to overwrite; --overwrite replaces.
  sphworks::test::expect_one_line_input_error(run(solve(dir, c, "-q")),
                                              {"already holds", "--restart"});
  EXPECT_EQ(run(solve(dir, c, "--overwrite -q")).exit_code, 0);
}

TEST(SphSolve, GuardStopFace) {
  const auto dir = sphworks::test::scratch_dir();
  const auto c = block_run(dir, Vec3(0, 0, 2), "stop_faces = [\"+z\"]\n");
  const auto r = run(solve(dir, c));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("through the stop face +z"), std::string::npos) << r.output;
  // The top layer (ids 180..215) leads.
  const auto at = r.output.find("fluid particle ");
  ASSERT_NE(at, std::string::npos) << r.output;
  EXPECT_GE(std::stoi(r.output.substr(at + 15)), 180) << r.output;
  const auto ck = io::read_checkpoint(dir / "out/checkpoint.h5");
  for (const Vec3& x : ck.particles.particles.position) EXPECT_LE(x.z(), 0.1);
  EXPECT_GT(ck.state.integers.at("step"), 0);
}

// Verlet forms u_{n+1} over u_{n-1}: a guard that fails in a Verlet step leaves a checkpoint
// of the last good step without the t_{n-1} arrays, from which a restart begins with an Euler
// step and runs on (here into the same stop face).
TEST(SphSolve, GuardInAVerletStepDropsItsHistoryAndTheCheckpointRestarts) {
  const auto dir = sphworks::test::scratch_dir();
  const auto c = block_run(dir, Vec3(0, 0, 2), "stop_faces = [\"+z\"]\n");
  const std::string verlet = "--set solver.time_scheme=verlet --set solver.verlet_euler_every=1000";
  const auto r = run(solve(dir, c, verlet));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("through the stop face +z"), std::string::npos) << r.output;
  const auto ck = io::read_checkpoint(dir / "out/checkpoint.h5");
  const auto step = ck.state.integers.at("step");
  EXPECT_GT(step, 1);  // a Verlet step (not the first, Euler, one) failed
  EXPECT_EQ(ck.state.arrays.count("verlet_velocity"), 0u);
  EXPECT_EQ(ck.state.arrays.count("verlet_density"), 0u);
  for (const Vec3& x : ck.particles.particles.position) EXPECT_LE(x.z(), 0.1);
  const auto again = run(solve(dir, c, verlet + " --restart"));
  EXPECT_EQ(again.exit_code, 1) << again.output;
  EXPECT_NE(again.output.find("through the stop face +z"), std::string::npos) << again.output;
  EXPECT_GE(io::read_checkpoint(dir / "out/checkpoint.h5").state.integers.at("step"), step);
}

TEST(SphSolve, GuardNonFiniteVelocity) {
  const auto dir = sphworks::test::scratch_dir();
  const auto c = block_run(dir, Vec3::Zero(), "", 1);
  const auto r = run(solve(dir, c));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("step 0"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("non-finite"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("checkpoint.h5"), std::string::npos) << r.output;
  const auto ck = io::read_checkpoint(dir / "out/checkpoint.h5");
  EXPECT_EQ(ck.state.integers.at("step"), 0);
}

TEST(SphSolve, GuardTimeStepFloor) {
  const auto dir = sphworks::test::scratch_dir();
  const auto c = block_run(dir, Vec3::Zero(), "");
  const auto r = run(solve(dir, c, "--set solver.dt_min=1"));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("fell below the floor 1 s"), std::string::npos) << r.output;
  EXPECT_EQ(io::read_checkpoint(dir / "out/checkpoint.h5").state.integers.at("step"), 0);
}

TEST(SphSolve, OpenFaceDeletesAndCounts) {
  const auto dir = sphworks::test::scratch_dir();
  const auto c = block_run(dir, Vec3(0, 0, 2), "open_faces = [\"+z\"]\n");
  const auto r = run(solve(dir, c));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("216 fluid particles left through open faces"), std::string::npos)
      << r.output;
  // The series holds snapshots of decreasing size.
  const auto first = io::read_particle_file(dir / "out/snap_000000.h5");
  const auto second = io::read_particle_file(dir / "out/snap_000001.h5");
  EXPECT_EQ(first.particles.size(), 216u);
  EXPECT_LT(second.particles.size(), 216u);
  const std::string xmf = sphworks::test::read_text(dir / "out/particles.xmf");
  EXPECT_NE(xmf.find(std::to_string(second.particles.size())), std::string::npos);
}

namespace {

// Fields of a checkpoint in id order, for bit-for-bit comparison.
struct Fields {
  std::vector<std::uint64_t> id;
  std::vector<double> values;  // position, velocity, density, pressure per particle
};

Fields by_id(const io::CheckpointFile& c) {
  const ParticleSet& p = c.particles.particles;
  std::vector<std::size_t> order(p.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](auto a, auto b) { return p.id[a] < p.id[b]; });
  Fields f;
  for (auto i : order) {
    f.id.push_back(p.id[i]);
    for (int k = 0; k < 3; ++k) f.values.push_back(p.position[i][k]);
    for (int k = 0; k < 3; ++k) f.values.push_back(p.velocity[i][k]);
    f.values.push_back(p.density[i]);
    f.values.push_back(p.pressure[i]);
  }
  return f;
}

void expect_bit_identical(const fs::path& a, const fs::path& b) {
  const auto ca = io::read_checkpoint(a), cb = io::read_checkpoint(b);
  const Fields fa = by_id(ca), fb = by_id(cb);
  ASSERT_EQ(fa.id, fb.id);
  ASSERT_EQ(fa.values.size(), fb.values.size());
  std::size_t differ = 0;
  for (std::size_t i = 0; i < fa.values.size(); ++i)
    differ += std::memcmp(&fa.values[i], &fb.values[i], sizeof(double)) != 0;
  EXPECT_EQ(differ, 0u) << a << " vs " << b;
  EXPECT_EQ(ca.state, cb.state);
}

// The stage options of the SPHERIC `ci` case, quiet.
std::string spheric_ci_stages() {
  const fs::path c = sphworks::test::source_dir() / "cases/spheric-test2/case.toml";
  return " -q " + quote(c) + " --variant ci ";
}

// Stages 1 and 2 of the SPHERIC `ci` case in dir/runs[0], their files copied to the other runs.
void prepare_spheric_ci(const fs::path& dir, const std::vector<std::string>& runs) {
  const std::string stages = spheric_ci_stages();
  const fs::path first = dir / runs.front();
  ASSERT_EQ(run(quote(sphworks::test::app("sph-mesh2particles")) + stages + "--out-dir " +
                quote(first))
                .exit_code,
            0);
  ASSERT_EQ(run(quote(sphworks::test::app("sph-wall")) + stages + "--run-dir " + quote(first))
                .exit_code,
            0);
  for (std::size_t k = 1; k < runs.size(); ++k) {
    fs::create_directories(dir / runs[k]);
    for (const char* f : {"fluid.h5", "walls.h5", "surfaces.h5"})
      fs::copy_file(first / f, dir / runs[k] / f);
  }
}

}  // namespace

// The SPHERIC `ci` dam break with variable dt, delta-SPH and Shepard on (issue acceptance):
// two identical runs are bit-identical; 200 steps straight equal 100 + restart + 100.
TEST(SphSolve, DeterministicAndRestartBitForBit) {
  const auto dir = sphworks::test::scratch_dir();
  const std::string stages = spheric_ci_stages();
  ASSERT_NO_FATAL_FAILURE(prepare_spheric_ci(dir, {"a", "b", "c"}));
  const std::string opts = stages +
                           "--set solver.density_diffusion=fourtakas --set solver.shepard_every=30 "
                           "--set solver.dt=0 --set output.interval=0.02 --run-dir ";
  for (const char* d : {"a", "b"}) {
    const auto r = run(solve_exe() + opts + quote(dir / d) + " --until-step 200");
    ASSERT_EQ(r.exit_code, 0) << r.output;
  }
  expect_bit_identical(dir / "a/out/checkpoint.h5", dir / "b/out/checkpoint.h5");

  auto r = run(solve_exe() + opts + quote(dir / "c") + " --until-step 100");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = run(solve_exe() + opts + quote(dir / "c") + " --until-step 200 --restart");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  expect_bit_identical(dir / "a/out/checkpoint.h5", dir / "c/out/checkpoint.h5");
  EXPECT_EQ(sphworks::test::read_text(dir / "a/out/probes.csv"),
            sphworks::test::read_text(dir / "c/out/probes.csv"));
  EXPECT_EQ(sphworks::test::read_text(dir / "a/out/forces.csv"),
            sphworks::test::read_text(dir / "c/out/forces.csv"));
  EXPECT_EQ(sphworks::test::read_text(dir / "a/out/particles.xmf"),
            sphworks::test::read_text(dir / "c/out/particles.xmf"));
}

// Verlet keeps the velocity and density of t_{n-1}: a restart between two Euler steps must
// bring them back (and the Shepard filter, which clears them, must act the same way).
TEST(SphSolve, VerletRestartBitForBit) {
  const auto dir = sphworks::test::scratch_dir();
  const std::string stages = spheric_ci_stages();
  ASSERT_NO_FATAL_FAILURE(prepare_spheric_ci(dir, {"a", "b"}));
  const std::string opts = stages +
                           "--set solver.preset=dualsphysics --set solver.verlet_euler_every=7 "
                           "--set solver.shepard_every=25 --set output.interval=0.005 --run-dir ";
  auto r = run(solve_exe() + opts + quote(dir / "a") + " --until-step 60");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = run(solve_exe() + opts + quote(dir / "b") + " --until-step 33");  // 33 % 7 = 5
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = run(solve_exe() + opts + quote(dir / "b") + " --until-step 60 --restart");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // Step 60 is no Euler step and no Shepard step: the t_{n-1} state is in the checkpoint.
  EXPECT_EQ(io::read_checkpoint(dir / "b/out/checkpoint.h5").state.arrays.count("verlet_density"),
            1u);
  expect_bit_identical(dir / "a/out/checkpoint.h5", dir / "b/out/checkpoint.h5");
  EXPECT_EQ(sphworks::test::read_text(dir / "a/out/probes.csv"),
            sphworks::test::read_text(dir / "b/out/probes.csv"));
}

// solver.skip_dry_cells (spatial/active_cells.hpp) leaves out only pair calls that do nothing:
// with it and without, the same steps give bit-identical states, for the `recommended` preset
// (Adami walls, shifting, symplectic) and for `dualsphysics` (dynamic walls, Verlet).
TEST(SphSolve, SkippingDryCellsChangesNoBit) {
  const auto dir = sphworks::test::scratch_dir();
  const std::string stages = spheric_ci_stages();
  ASSERT_NO_FATAL_FAILURE(prepare_spheric_ci(dir, {"a", "b", "c", "d", "e", "f"}));
  // ISPH (20 steps: its steps are longer) skips the dry cells in its fluid passes, the
  // corrector's wall forces and the extrapolated wall rows of its pressure equation.
  const std::tuple<const char*, const char*, int> runs[] = {
      {"a", "recommended --set solver.skip_dry_cells=true", 60},
      {"b", "recommended --set solver.skip_dry_cells=false", 60},
      {"c", "dualsphysics --set solver.skip_dry_cells=true", 60},
      {"d", "dualsphysics --set solver.skip_dry_cells=false", 60},
      {"e", "recommended --set solver.scheme=isph --set solver.skip_dry_cells=true", 20},
      {"f", "recommended --set solver.scheme=isph --set solver.skip_dry_cells=false", 20}};
  for (const auto& [d, preset, steps] : runs) {
    const auto r = run(solve_exe() + stages + "--set output.interval=0.01 --set solver.preset=" +
                       preset + " --run-dir " + quote(dir / d) +
                       " --until-step " + std::to_string(steps));
    ASSERT_EQ(r.exit_code, 0) << r.output;
  }
  expect_bit_identical(dir / "a/out/checkpoint.h5", dir / "b/out/checkpoint.h5");
  expect_bit_identical(dir / "c/out/checkpoint.h5", dir / "d/out/checkpoint.h5");
  expect_bit_identical(dir / "e/out/checkpoint.h5", dir / "f/out/checkpoint.h5");
  EXPECT_EQ(sphworks::test::read_text(dir / "a/out/probes.csv"),
            sphworks::test::read_text(dir / "b/out/probes.csv"));
}

// case.scale (Froude similarity): the SPHERIC `ci` case at half scale, all four stages, gives
// the same 60 steps as at full scale with times x sqrt(0.5) (to 1e-5: measured 3.5e-6), water
// heights x 0.5 (to 1e-6 m: measured 1.2e-7 m) and pressures x 0.5 (the same water; only its
// tiny viscosity does not scale).
TEST(SphSolve, FroudeScaledCaseIsSimilar) {
  const auto dir = sphworks::test::scratch_dir();
  const fs::path c = sphworks::test::source_dir() / "cases/spheric-test2/case.toml";
  const double l = 0.5;
  for (const auto& [d, scale] : {std::pair<const char*, double>{"full", 1.0}, {"half", l}}) {
    const std::string set = " -q " + quote(c) + " --variant ci --set case.scale=" +
                            std::to_string(scale) + " ";
    ASSERT_EQ(run(quote(sphworks::test::app("sph-mesh2particles")) + set + "--out-dir " +
                  quote(dir / d)).exit_code, 0);
    ASSERT_EQ(run(quote(sphworks::test::app("sph-wall")) + set + "--run-dir " + quote(dir / d))
                  .exit_code, 0);
    const auto r = run(solve_exe() + set + "--run-dir " + quote(dir / d) + " --until-step 60");
    ASSERT_EQ(r.exit_code, 0) << r.output;
  }
  const auto full = sphworks::test::read_csv_table(dir / "full/out/probes.csv");
  const auto half = sphworks::test::read_csv_table(dir / "half/out/probes.csv");
  ASSERT_EQ(full.rows.size(), half.rows.size());
  ASSERT_GT(full.rows.size(), 50u);
  const int t = full.column("time [s]"), h2 = full.column("H2 [m]"), p1 = full.column("P1 [Pa]");
  for (std::size_t k = 0; k < full.rows.size(); ++k) {
    const auto &a = full.rows[k], &b = half.rows[k];
    // The same water's viscosity does not scale: the steps differ by a few parts in 1e6.
    EXPECT_NEAR(b[t], std::sqrt(l) * a[t], 1e-5 * a[t] + 1e-12) << "row " << k;
    EXPECT_NEAR(b[h2], l * a[h2], 1e-6) << "row " << k;
    EXPECT_NEAR(b[p1], l * a[p1], 1e-3 * std::abs(a[p1]) + 1.0) << "row " << k;
  }
}
