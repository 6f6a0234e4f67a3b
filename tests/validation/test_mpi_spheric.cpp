// sph-solve across MPI ranks on SPHERIC test 2 (`ci` spacing), issue 5's acceptance: the same
// run on 1, 2 and 4 ranks gives the same particles (matched by id) after 200 steps, within
// 1e-9 m (the windows keep the global grid's pair order: in practice bit for bit); a checkpoint
// written on 2 ranks and resumed on 3 matches the uninterrupted 2-rank run; the runs really
// exercised the machinery (migrations, fluid ghosts, fluid on every rank) and the load balance
// (at least one rebalance, modelled max/mean work <= 1.15 after each). One OpenMP thread per
// rank: on 2 cores, 4 oversubscribed ranks already run several times slower.
// ISPH across ranks (issue 6): the particles of 2 and 4 ranks within 1e-8 m of 1 rank's after
// 50 steps, and the pressure that 2 and 4 ranks solve put into the 1-rank matrix of the first
// step (assembled here, in this process) leaves a relative residual <= 10x the tolerance 1e-12.
// Built twice (tests/validation/CMakeLists.txt): the 200-step comparisons (CI, ~2.5 min here),
// and with SPHWORKS_MPI_LONG the probes to t = 1.0 s on 1, 2, 4 ranks (label `long`: ~13 min
// on 2 cores).
#include "sphworks/core/log.hpp"
#include "sphworks/io/case_file.hpp"
#include "sphworks/io/checkpoint_file.hpp"
#include "sphworks/io/particle_file.hpp"
#include "sphworks/io/surface_file.hpp"
#include "sphworks/solver/isph.hpp"
#include "sphworks/solver/mpi_session.hpp"
#include "sphworks/solver/settings.hpp"
#include "sphworks/sph/csr_matrix.hpp"
#include "csv_table.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using sphworks::test::quote;
using sphworks::test::run;

namespace {

const fs::path kCase = sphworks::test::source_dir() / "cases/spheric-test2/case.toml";

// The run folder of one solver run, with the inputs of the pipeline copied in.
fs::path run_folder(const fs::path& base, const std::string& name) {
  const fs::path d = base / name;
  fs::create_directories(d);
  for (const char* f : {"fluid.h5", "walls.h5", "surfaces.h5"})
    fs::copy_file(base / "inputs" / f, d / f, fs::copy_options::overwrite_existing);
  return d;
}

// sph-solve on `ranks` ranks (mpiexec; as root needs --allow-run-as-root, more ranks than
// cores --oversubscribe).
sphworks::test::RunResult solve(int ranks, const fs::path& dir, const std::string& extra,
                                int threads = 1) {
  const std::string cmd = "OMP_NUM_THREADS=" + std::to_string(threads) + " " +
                          std::string(SPHWORKS_MPIEXEC) +
                          " --allow-run-as-root --oversubscribe --bind-to none -n " + std::to_string(ranks) + " " +
                          quote(sphworks::test::app("sph-solve")) + " " + quote(kCase) +
                          " --variant ci --run-dir " + quote(dir) + " " + extra;
  auto r = run(cmd);
  std::cout << "--- " << ranks << " ranks: " << extra << "\n" << r.output;
  return r;
}

std::map<std::uint64_t, sphworks::Vec3> positions(const fs::path& dir) {
  const auto c = sphworks::io::read_checkpoint(dir / "out/checkpoint.h5");
  std::map<std::uint64_t, sphworks::Vec3> m;
  const auto& ps = c.particles.particles;
  for (std::size_t i = 0; i < ps.size(); ++i) m[ps.id[i]] = ps.position[i];
  return m;
}

// Largest distance between the same particle in two runs; every id must be in both.
[[maybe_unused]] double max_distance(const fs::path& a, const fs::path& b) {
  const auto pa = positions(a), pb = positions(b);
  EXPECT_EQ(pa.size(), pb.size());
  double worst = 0;
  for (const auto& [id, x] : pa) {
    const auto it = pb.find(id);
    if (it == pb.end()) {
      ADD_FAILURE() << "particle " << id << " is missing in " << b;
      return INFINITY;
    }
    worst = std::max(worst, (x - it->second).norm());
  }
  return worst;
}

// The solver's closing line across ranks (run.cpp).
struct Machinery {
  long migrations = -1, fluid_ghosts = -1, min_fluid = -1, rebalances = -1;
  double worst_after = -1;
};

[[maybe_unused]] Machinery machinery(const std::string& log, int ranks) {
  Machinery m;
  const std::string key = "across " + std::to_string(ranks) + " ranks: ";
  const auto at = log.find(key);
  if (at == std::string::npos) return m;
  std::sscanf(log.c_str() + at + key.size(),
              "%ld migrations, %ld fluid ghosts (most per rank, summed), at least %ld fluid "
              "particles per rank, %ld rebalances (worst modelled max/mean after one %lf)",
              &m.migrations, &m.fluid_ghosts, &m.min_fluid, &m.rebalances, &m.worst_after);
  return m;
}

using Csv = sphworks::test::CsvTable;
const auto read_csv = sphworks::test::read_csv_table;

// The inputs of the `ci` variant (sph-mesh2particles, sph-wall) in base/inputs.
void prepare_inputs(const fs::path& base) {
  const std::string args = " -q " + quote(kCase) + " --variant ci ";
  ASSERT_EQ(run(quote(sphworks::test::app("sph-mesh2particles")) + args + "--out-dir " +
                quote(base / "inputs"))
                .exit_code,
            0);
  ASSERT_EQ(run(quote(sphworks::test::app("sph-wall")) + args + "--run-dir " +
                quote(base / "inputs"))
                .exit_code,
            0);
}

// The probe series of two runs, row by row: the largest difference of each column.
[[maybe_unused]] double largest_probe_difference(const fs::path& a, const fs::path& b) {
  const Csv x = read_csv(a / "out/probes.csv"), y = read_csv(b / "out/probes.csv");
  EXPECT_EQ(x.rows.size(), y.rows.size());
  EXPECT_GT(x.rows.size(), 100u);
  double d = 0;
  for (std::size_t i = 0; i < std::min(x.rows.size(), y.rows.size()); ++i)
    for (std::size_t k = 0; k < x.header.size(); ++k)
      d = std::max(d, std::abs(x.rows[i][k] - y.rows[i][k]));
  return d;
}

#ifndef SPHWORKS_MPI_LONG
TEST(MpiSpheric, SameParticlesOnOneTwoFourRanksAndARestartOnThree) {
  const fs::path base = sphworks::test::scratch_dir();
  ASSERT_NO_FATAL_FAILURE(prepare_inputs(base));

  // The reference: one rank (its two threads give the same sums as one, pair_loop.hpp).
  const fs::path r1 = run_folder(base, "r1");
  ASSERT_EQ(solve(1, r1, "--until-step 200", 2).exit_code, 0);

  for (int n : {2, 4}) {
    SCOPED_TRACE(std::to_string(n) + " ranks");
    const fs::path rn = run_folder(base, "r" + std::to_string(n));
    const auto r = solve(n, rn, "--until-step 200");
    ASSERT_EQ(r.exit_code, 0);
    const double d = max_distance(r1, rn);
    std::cout << n << " ranks: largest distance to the 1-rank run after 200 steps " << d
              << " m\n";
    EXPECT_LE(d, 1e-9);
    // The probes of those steps (each point evaluated by its owner: the same values).
    const double dp = largest_probe_difference(r1, rn);
    std::cout << n << " ranks: largest probe difference over 200 steps " << dp << "\n";
    EXPECT_LE(dp, 1e-9);
    const Machinery m = machinery(r.output, n);
    EXPECT_GE(m.migrations, 1);
    EXPECT_GE(m.fluid_ghosts, 1);
    EXPECT_GE(m.min_fluid, 1) << "a rank without fluid";
    if (n == 4) {
      EXPECT_GE(m.rebalances, 1);
      EXPECT_GT(m.worst_after, 0.99);
      EXPECT_LE(m.worst_after, 1.15);
    }
  }

  // A checkpoint of 2 ranks at step 100, resumed on 3 to step 200.
  const fs::path r23 = run_folder(base, "r2to3");
  ASSERT_EQ(solve(2, r23, "--until-step 100").exit_code, 0);
  const auto resumed = solve(3, r23, "--restart --until-step 200");
  ASSERT_EQ(resumed.exit_code, 0);
  const double d = max_distance(base / "r2", r23);
  std::cout << "2 ranks to step 100, then 3: largest distance to the 2-rank run " << d << " m\n";
  EXPECT_LE(d, 1e-9);
}
// ISPH: 50 steps of the dam break (dt ~ 0.01 s: the water front is well under way) on 1, 2 and
// 4 ranks. The pressure solves differ by the solver's tolerance (other partitions, other AMG
// hierarchies), so the positions agree to round-off of that order, not bit for bit.
TEST(MpiSpheric, IsphSameParticlesOnOneTwoFourRanks) {
  const fs::path base = sphworks::test::scratch_dir();
  ASSERT_NO_FATAL_FAILURE(prepare_inputs(base));
  const std::string isph = "--set solver.scheme=isph --until-step 50";
  const fs::path r1 = run_folder(base, "r1");
  ASSERT_EQ(solve(1, r1, isph, 2).exit_code, 0);
  for (int n : {2, 4}) {
    SCOPED_TRACE(std::to_string(n) + " ranks");
    const fs::path rn = run_folder(base, "r" + std::to_string(n));
    const auto r = solve(n, rn, isph);
    ASSERT_EQ(r.exit_code, 0);
    const double d = max_distance(r1, rn);
    std::cout << "ISPH, " << n << " ranks: largest distance to the 1-rank run after 50 steps "
              << d << " m\n";
    EXPECT_LE(d, 1e-8);
    const Machinery m = machinery(r.output, n);
    EXPECT_GE(m.migrations, 1);
    EXPECT_GE(m.fluid_ghosts, 1);
    EXPECT_GE(m.min_fluid, 1) << "a rank without fluid";
  }
}

// The first step's pressure solved on 2 and 4 ranks, put into the matrix that one rank
// assembles for the same state (here, through the library), row by row by particle id.
TEST(MpiSpheric, IsphPressureOfTheRanksSolvesTheOneRankMatrix) {
  const fs::path base = sphworks::test::scratch_dir();
  ASSERT_NO_FATAL_FAILURE(prepare_inputs(base));
  // Negative pressures kept: the snapshot's pressure is then the solution itself.
  const std::vector<std::string> sets{"solver.scheme=isph", "solver.ppe_tolerance=1e-12",
                                      "solver.ppe_negative_pressure=keep"};
  std::string args = "--until-step 1";
  for (const auto& s : sets) args += " --set " + s;
  std::map<int, std::map<std::uint64_t, double>> pressure;
  for (int n : {2, 4}) {
    const fs::path rn = run_folder(base, "p" + std::to_string(n));
    ASSERT_EQ(solve(n, rn, args).exit_code, 0);
    const auto c = sphworks::io::read_checkpoint(rn / "out/checkpoint.h5");
    const auto& ps = c.particles.particles;
    for (std::size_t i = 0; i < ps.size(); ++i) pressure[n][ps.id[i]] = ps.pressure[i];
  }

  // One rank, this process (MPI only now: the mpiexec runs above came first).
  sphworks::solver::MpiSession mpi;
  const auto cfg = sphworks::io::CaseConfig::load(kCase, "ci", sets);
  sphworks::solver::SimState st;
  auto fluid = sphworks::io::read_particle_file(base / "inputs/fluid.h5");
  st.particles = std::move(fluid.particles);
  st.meta = fluid.meta;
  st.particles.append(sphworks::io::read_particle_file(base / "inputs/walls.h5").particles);
  sphworks::Vec3 lo = sphworks::Vec3::Constant(INFINITY), hi = -lo;
  for (const auto& b : sphworks::io::read_surface_file(base / "inputs/surfaces.h5").bodies)
    for (const sphworks::Vec3& v : b.mesh.vertices) {
      lo = lo.cwiseMin(v);
      hi = hi.cwiseMax(v);
    }
  const auto settings = sphworks::solver::resolve_settings(cfg, lo, hi, st.meta.local_origin);
  sphworks::solver::Isph one(settings, st);
  std::ostringstream quiet;
  sphworks::Log log(quiet, sphworks::LogLevel::Error);
  one.initialise(st, log);
  one.prepare(st);
  one.advance(st);
  const auto& sys = one.system();
  const double own = sphworks::sph::relative_residual(sys.A, sys.b, one.solution());
  std::cout << "ISPH first step, 1 rank: " << sys.particle_of.size()
            << " rows, relative residual of its own solution " << own << "\n";
  EXPECT_LE(own, 1e-11);
  for (int n : {2, 4}) {
    std::vector<double> x(sys.particle_of.size());
    double dx = 0;
    for (std::size_t r = 0; r < x.size(); ++r) {
      const auto it = pressure[n].find(st.particles.id[sys.particle_of[r]]);
      ASSERT_NE(it, pressure[n].end());
      x[r] = it->second;
      dx = std::max(dx, std::abs(x[r] - one.solution()[r]));
    }
    const double res = sphworks::sph::relative_residual(sys.A, sys.b, x);
    std::cout << "ISPH first step, " << n << " ranks' pressure in the 1-rank matrix: relative "
              << "residual " << res << ", largest difference to 1 rank's " << dx << " Pa\n";
    EXPECT_LE(res, 1e-11) << n << " ranks";
  }
}

#endif

}  // namespace

namespace {

#ifdef SPHWORKS_MPI_LONG
// The probes to t = 1.0 s on 2 and 4 ranks against 1 rank: H2 and H4 within 1 mm, P1 within 5 %
// (floor 50 Pa), row by row (the same steps: the time step is reduced over ranks exactly).
TEST(MpiSpheric, ProbesToOneSecondOnOneTwoFourRanks) {
  const fs::path base = sphworks::test::scratch_dir();
  ASSERT_NO_FATAL_FAILURE(prepare_inputs(base));
  const std::string to_1s = "--set solver.t_end=1.0 --set output.interval=0.5";
  const fs::path r1 = run_folder(base, "r1");
  ASSERT_EQ(solve(1, r1, to_1s, 2).exit_code, 0);
  const Csv ref = read_csv(r1 / "out/probes.csv");
  ASSERT_GT(ref.rows.size(), 500u);
  const int t = ref.column("time [s]"), h2 = ref.column("H2 [m]"), h4 = ref.column("H4 [m]"),
            p1 = ref.column("P1 [Pa]");
  ASSERT_GE(t, 0);
  ASSERT_GE(h2, 0);
  ASSERT_GE(h4, 0);
  ASSERT_GE(p1, 0);
  EXPECT_GT(ref.rows.back()[t], 0.99);
  for (int n : {2, 4}) {
    SCOPED_TRACE(std::to_string(n) + " ranks");
    const fs::path rn = run_folder(base, "r" + std::to_string(n));
    ASSERT_EQ(solve(n, rn, to_1s).exit_code, 0);
    const Csv got = read_csv(rn / "out/probes.csv");
    ASSERT_EQ(got.rows.size(), ref.rows.size());
    double dh = 0, dp = 0;
    for (std::size_t i = 0; i < ref.rows.size(); ++i) {
      ASSERT_EQ(got.rows[i][t], ref.rows[i][t]) << "row " << i;
      dh = std::max({dh, std::abs(got.rows[i][h2] - ref.rows[i][h2]),
                     std::abs(got.rows[i][h4] - ref.rows[i][h4])});
      const double allowed = std::max(50.0, 0.05 * std::abs(ref.rows[i][p1]));
      dp = std::max(dp, std::abs(got.rows[i][p1] - ref.rows[i][p1]) / allowed);
    }
    std::cout << n << " ranks to t = 1 s: largest H2/H4 difference " << dh
              << " m, largest P1 difference " << dp << " of its allowance\n";
    EXPECT_LE(dh, 1e-3);
    EXPECT_LE(dp, 1.0);
  }
}

#endif

}  // namespace
