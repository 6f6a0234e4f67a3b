// Validation of ISPH on still water (issue acceptance; docs/validation.md "ISPH"): the shipped
// hydrostatic tank (cases/hydrostatic-tank, H = 0.5 m, dr = H/20) through the three stages with
// solver.scheme = isph and the recommended preset:
//   - the first step's pressure: RMS |p - rho g (H - z)| <= 0.5 % rho g H over the fluid, max
//     <= 1 % farther than 2h from the walls and the surface, max <= 3 % elsewhere;
//   - after 1 s: rms |u| <= 5e-3 sqrt(g H), max |u| <= 3e-2 sqrt(g H); the height probe stays
//     within 0.1 dr of H every step (volume conservation); no particle lost;
//   - BoomerAMG's iterations at dr and dr/2: max/min <= 1.5 and <= 20 (Jacobi's printed for
//     contrast).
// Built three times (tests/validation/CMakeLists.txt): with SPHWORKS_ISPH_SEED the `seed` preset
// against twice these limits (label `open`: eq. 24's symmetric corrector is unstable here); with
// SPHWORKS_ISPH_LONG only the iterations, at dr, dr/2 and dr/4 (label `long`: 204k PPE rows).
#include "sphworks/io/checkpoint_file.hpp"
#include "sphworks/io/particle_file.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using namespace sphworks;
using sphworks::test::run_stage;

namespace {

constexpr double kG = 9.81, kH = 0.5, kRho0 = 1000;
#if defined(SPHWORKS_ISPH_SEED)
#define ISPH_SUITE IsphHydrostaticTankSeed
constexpr double kLimit = 2;  // the issue: the seed preset within twice the limits
const char* const kPreset = " solver.preset=seed ";
#elif defined(SPHWORKS_ISPH_LONG)
#define ISPH_SUITE IsphHydrostaticTankLong
constexpr double kLimit = 1;
const char* const kPreset = " ";
#else
#define ISPH_SUITE IsphHydrostaticTank
constexpr double kLimit = 1;
const char* const kPreset = " ";
#endif

fs::path tank_case() { return sphworks::test::source_dir() / "cases/hydrostatic-tank/case.toml"; }

// The stages of the tank in dir, the solver with `solve_args` (--set ... and the like).
std::string run_tank(const fs::path& dir, const std::string& stage_args,
                     const std::string& solve_args) {
  run_stage("sph-mesh2particles", tank_case(), "--out-dir", dir, stage_args);
  run_stage("sph-wall", tank_case(), "--run-dir", dir, stage_args);
  return run_stage("sph-solve", tank_case(), "--run-dir", dir,
                   stage_args + " --set solver.scheme=isph" + kPreset + solve_args);
}

// Column `name` of a CSV series (header row first).
std::vector<double> csv_column(const fs::path& path, const std::string& name) {
  std::ifstream f(path);
  std::string line;
  std::getline(f, line);
  std::vector<std::string> header;
  std::stringstream hs(line);
  for (std::string c; std::getline(hs, c, ',');) header.push_back(c);
  const auto it = std::find(header.begin(), header.end(), name);
  if (it == header.end()) throw std::runtime_error("no column " + name + " in " + path.string());
  const auto k = static_cast<std::size_t>(it - header.begin());
  std::vector<double> v;
  while (std::getline(f, line)) {
    std::stringstream ls(line);
    std::string c;
    for (std::size_t i = 0; i <= k && std::getline(ls, c, ','); ++i)
      if (i == k) v.push_back(std::stod(c));
  }
  return v;
}

// The tank's inner faces: the bounding box of its wall layer.
[[maybe_unused]] void wall_box(const ParticleSet& ps, Vec3& lo, Vec3& hi) {
  lo = Vec3::Constant(std::numeric_limits<double>::infinity());
  hi = -lo;
  for (std::size_t i = 0; i < ps.size(); ++i)
    if (ps.kind[i] == Kind::Wall) {
      lo = lo.cwiseMin(ps.position[i]);
      hi = hi.cwiseMax(ps.position[i]);
    }
}

}  // namespace

#ifndef SPHWORKS_ISPH_LONG
TEST(ISPH_SUITE, FirstStepPressureIsHydrostatic) {
  const fs::path dir = sphworks::test::scratch_dir();
  // Snapshots every 1e-4 s: the second one holds the pressure of the first solve.
  const std::string log =
      run_tank(dir, "", "solver.t_end=0.01 output.interval=0.0001 --until-step 1");
  ASSERT_FALSE(HasFailure()) << log;
  const auto snap = io::read_particle_file(dir / "out/snap_000001.h5");
  ASSERT_EQ(snap.meta.step, 1) << log;
  const auto ckpt = io::read_checkpoint(dir / "out/checkpoint.h5");
  const double h = ckpt.state.reals.at("h");
  const ParticleSet& ps = snap.particles;
  Vec3 lo, hi;
  wall_box(ps, lo, hi);
  const double scale = kRho0 * kG * kH;
  double sum2 = 0, max_inner = 0, max_all = 0;
  std::size_t n = 0, ninner = 0;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    if (ps.kind[i] != Kind::Fluid) continue;
    const Vec3& x = ps.position[i];
    const double e = std::abs(ps.pressure[i] - kRho0 * kG * (kH - x.z())) / scale;
    sum2 += e * e;
    ++n;
    max_all = std::max(max_all, e);
    const double wall = std::min({x.x() - lo.x(), hi.x() - x.x(), x.y() - lo.y(), hi.y() - x.y(),
                                  x.z() - lo.z()});
    if (wall > 2 * h && kH - x.z() > 2 * h) {
      max_inner = std::max(max_inner, e);
      ++ninner;
    }
  }
  const double rms = std::sqrt(sum2 / n);
  std::cout << "ISPH hydrostatic tank, first step, " << n << " fluid particles: RMS |p - rho g (H - z)| = "
            << 100 * rms << " % rho g H; max " << 100 * max_inner << " % over the " << ninner
            << " farther than 2h from walls and surface, " << 100 * max_all << " % overall\n";
  ASSERT_GT(ninner, 50u);
  EXPECT_LE(rms, kLimit * 0.005);
  EXPECT_LE(max_inner, kLimit * 0.01);
  EXPECT_LE(max_all, kLimit * 0.03);
}

TEST(ISPH_SUITE, StaysStillForOneSecond) {
  const fs::path dir = sphworks::test::scratch_dir();
  const std::string log =
      run_tank(dir, "", "solver.t_end=1.0 output.interval=0.5 solver.ppe_divergence=true");
  ASSERT_FALSE(HasFailure()) << log;
  EXPECT_NE(log.find(" 0 fluid particles left through open faces"), std::string::npos) << log;
  const auto ckpt = io::read_checkpoint(dir / "out/checkpoint.h5");
  const ParticleSet& ps = ckpt.particles.particles;
  const double dr = ckpt.particles.meta.dr;
  ASSERT_GE(ckpt.particles.meta.time, 1.0 - 1e-9);
  const std::size_t nfluid0 = io::read_particle_file(dir / "fluid.h5").particles.size();
  double umax = 0, u2 = 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    if (ps.kind[i] != Kind::Fluid) continue;
    const double u = ps.velocity[i].norm();
    umax = std::max(umax, u);
    u2 += u * u;
    ++n;
  }
  EXPECT_EQ(n, nfluid0);
  const double ref = std::sqrt(kG * kH), urms = std::sqrt(u2 / n);
  const auto level = csv_column(dir / "out/probes.csv", "level [m]");
  ASSERT_GT(level.size(), 50u);
  double worst = 0;
  for (double l : level) worst = std::max(worst, std::abs(l - kH));
  std::cout << "ISPH hydrostatic tank at t = 1 s: rms |u| = " << urms / ref << " sqrt(gH), max |u| = "
            << umax / ref << " sqrt(gH); water level within " << worst / dr << " dr of H over "
            << level.size() << " steps\n";
  EXPECT_LE(urms, kLimit * 5e-3 * ref);
  EXPECT_LE(umax, kLimit * 3e-2 * ref);
  EXPECT_LE(worst, kLimit * 0.1 * dr);
  // How incompressible each step was (ppe.csv): still water changes its volume by ~1e-5 a step
  // (lattice noise at ~1e-3 m/s); a tank that moves shows far more.
  const auto div_out = csv_column(dir / "out/ppe.csv", "dt D(u) [-]");
  ASSERT_GE(div_out.size(), 150u);  // one row a step (probes.csv has the final state too)
  const double div_max = *std::max_element(div_out.begin(), div_out.end());
  std::cout << "largest RMS relative volume change of a step after the projection: " << div_max << "\n";
  EXPECT_GT(div_max, 0);
  EXPECT_LE(div_max, kLimit * 1e-4);
}

#endif  // !SPHWORKS_ISPH_LONG
#if !defined(SPHWORKS_ISPH_SEED) && !defined(SPHWORKS_ISPH_LONG)
TEST(ISPH_SUITE, RestartContinuesBitForBit) {
  // 6 steps in one go against 3 + --restart + 3: every field of every particle identical.
  const fs::path a = sphworks::test::scratch_dir() / "straight", b = a.parent_path() / "restarted";
  run_tank(a, "", "solver.ppe_divergence=true --until-step 6");
  run_tank(b, "", "solver.ppe_divergence=true --until-step 3");
  const std::string log =
      run_stage("sph-solve", tank_case(), "--run-dir", b,
                "--restart --until-step 6 --set solver.scheme=isph solver.ppe_divergence=true");
  ASSERT_FALSE(HasFailure()) << log;
  const auto ca = io::read_checkpoint(a / "out/checkpoint.h5");
  const auto cb = io::read_checkpoint(b / "out/checkpoint.h5");
  ASSERT_EQ(ca.particles.meta.step, 6);
  ASSERT_EQ(cb.particles.meta.step, 6);
  const ParticleSet& pa = ca.particles.particles;
  const ParticleSet& pb = cb.particles.particles;
  ASSERT_EQ(pa.size(), pb.size());
  std::size_t differ = 0;
  for (std::size_t i = 0; i < pa.size(); ++i)
    if (pa.id[i] != pb.id[i] || pa.position[i] != pb.position[i] ||
        pa.velocity[i] != pb.velocity[i] || pa.pressure[i] != pb.pressure[i])
      ++differ;
  EXPECT_EQ(differ, 0u);
  EXPECT_EQ(ca.state.reals.at("time"), cb.state.reals.at("time"));
  // ppe.csv: the same solves (its timing columns differ, of course).
  for (const char* col : {"iterations", "relative_residual", "dt D(u*) [-]", "dt D(u) [-]"})
    EXPECT_EQ(csv_column(a / "out/ppe.csv", col), csv_column(b / "out/ppe.csv", col)) << col;
}

#endif
#ifndef SPHWORKS_ISPH_SEED
// Two steps at dr and dr/2 (variant fine), and dr/4 (variant quarter) in the long build, with
// each preconditioner; iterations from ppe.csv.
TEST(ISPH_SUITE, AmgIterationsDoNotGrowUnderRefinement) {
#ifdef SPHWORKS_ISPH_LONG
  const std::vector<std::string> variants{"", "fine", "quarter"};
#else
  const std::vector<std::string> variants{"", "fine"};
#endif
  const std::size_t levels = variants.size();
  std::vector<int> amg(levels, 0), jacobi(levels, 0);
  int amg_min = 1 << 30, amg_max = 0;
  for (std::size_t level = 0; level < levels; ++level)
    for (const char* pc : {"boomeramg", "jacobi"}) {
      const fs::path dir = sphworks::test::scratch_dir() / (std::to_string(level) + pc);
      const std::string variant = variants[level].empty() ? "" : "--variant " + variants[level];
      const std::string log = run_tank(
          dir, variant, std::string("solver.ppe_preconditioner=\"") + pc + "\" --until-step 2");
      ASSERT_FALSE(HasFailure()) << log;
      const auto it = csv_column(dir / "out/ppe.csv", "iterations");
      const auto rows = csv_column(dir / "out/ppe.csv", "rows");
      ASSERT_EQ(it.size(), 2u);
      const int worst = static_cast<int>(std::max(it[0], it[1]));
      (std::string(pc) == "jacobi" ? jacobi : amg)[level] = worst;
      if (std::string(pc) == "boomeramg") {
        std::cout << "level " << level << ": " << rows.at(0) << " PPE rows\n";
        for (double v : it) {
          amg_min = std::min(amg_min, static_cast<int>(v));
          amg_max = std::max(amg_max, static_cast<int>(v));
        }
      }
    }
  std::cout << "PPE iterations (most of 2 steps), dr / dr/2" << (levels > 2 ? " / dr/4" : "")
            << ": BoomerAMG";
  for (std::size_t l = 0; l < levels; ++l) std::cout << (l ? " / " : " ") << amg[l];
  std::cout << ", Jacobi";
  for (std::size_t l = 0; l < levels; ++l) std::cout << (l ? " / " : " ") << jacobi[l];
  std::cout << "\n";
  EXPECT_LE(amg_max, 20);
  EXPECT_LE(double(amg_max) / amg_min, 1.5);
  for (std::size_t l = 1; l < levels; ++l)
    EXPECT_GT(jacobi[l], jacobi[l - 1]);  // Jacobi grows with the particle count
}
#endif
