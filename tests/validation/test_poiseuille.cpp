// Validation: laminar plane Poiseuille flow (design §5, the test of the laminar viscosity's
// factor K; §7). Runs the shipped case cases/poiseuille/case.toml (plates at z = 0 and z = H,
// periodic along x and y, body force F along x) to steady state and measures the profile u_x(z)
// by binning the fluid particles' velocities in layers of dr in the last snapshot
// (docs/validation.md, "Poiseuille").
//
// The walls are the dynamic boundary: wall and fictitious particles at rest take part in the
// laminar term, a no-slip wall whose effective plane need not be the wall layer's. So a parabola
// u = a0 + a1 z + a2 z^2 is fitted to the bins away from the walls (the first and last bins, one
// dr from the wall layer, excluded); its zeros z0, z1 are the no-slip planes of the channel the
// walls make, its curvature gives the effective viscosity nu_eff = -F/(2 a2). The acceptance:
// every bin within 2 % (of the peak) of that channel's analytic profile F/(2 nu) (z - z0)(z1 - z)
// with the fluid's nu, at the recommended preset. The uncalibrated factor 20 and the seed preset
// (factor 16) are run and reported.
#include "sphworks/io/particle_file.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using namespace sphworks;
using sphworks::test::quote;
using sphworks::test::run;
using sphworks::test::run_stage;

namespace {

// The case's physics (cases/poiseuille/case.toml).
constexpr double kF = 1e-4;   // body force along x, m/s^2
constexpr double kNu = 1e-6;  // m^2/s
constexpr double kRho0 = 1000;

fs::path snapshot(const fs::path& out, int k) {
  char name[32];
  std::snprintf(name, sizeof name, "snap_%06d.h5", k);
  return out / name;
}

struct Profile {
  double time = 0;
  double H = 0, dr = 0;             ///< plate distance (between the wall layers), spacing
  std::vector<double> z, u;         ///< per bin: mean z and mean u_x of its particles
  std::vector<std::size_t> count;
  double max_density_deviation = 0; ///< max |rho/rho0 - 1| over the fluid
  double max_cross_speed = 0;       ///< max |u_y|, |u_z| over the fluid
  // Fit on the interior bins.
  double nu_eff = 0, z0 = 0, z1 = 0, fit_residual = 0;
  // Errors relative to the peak of the analytic profile.
  double error_effective = 0;       ///< vs F/(2 nu) (z - z0)(z1 - z)
  double error_nominal = 0;         ///< vs F/(2 nu) z (H - z), walls at the wall layers
  double peak_ratio = 0;            ///< measured peak / F H^2/(8 nu)
};

Profile measure(const fs::path& file) {
  const auto snap = io::read_particle_file(file);
  const ParticleSet& ps = snap.particles;
  Profile p;
  p.time = snap.meta.time;
  p.dr = snap.meta.dr;
  double zlo = std::numeric_limits<double>::infinity(), zhi = -zlo;
  for (std::size_t i = 0; i < ps.size(); ++i)
    if (ps.kind[i] == Kind::Wall) {
      zlo = std::min(zlo, ps.position[i].z());
      zhi = std::max(zhi, ps.position[i].z());
    }
  p.H = zhi - zlo;
  const int nb = static_cast<int>(std::lround(p.H / p.dr));
  std::vector<double> su(nb, 0), sz(nb, 0);
  p.count.assign(nb, 0);
  for (std::size_t i = 0; i < ps.size(); ++i) {
    if (ps.kind[i] != Kind::Fluid) continue;
    const double z = ps.position[i].z() - zlo;
    const int b = std::clamp(static_cast<int>(std::floor(z / p.dr)), 0, nb - 1);
    su[b] += ps.velocity[i].x();
    sz[b] += z;
    ++p.count[b];
    p.max_density_deviation =
        std::max(p.max_density_deviation, std::abs(ps.density[i] / kRho0 - 1));
    p.max_cross_speed = std::max(
        {p.max_cross_speed, std::abs(ps.velocity[i].y()), std::abs(ps.velocity[i].z())});
  }
  for (int b = 0; b < nb; ++b) {
    EXPECT_GT(p.count[b], 0u) << "empty bin " << b;
    p.z.push_back(p.count[b] ? sz[b] / p.count[b] : (b + 0.5) * p.dr);
    p.u.push_back(p.count[b] ? su[b] / p.count[b] : 0);
  }

  // Least squares u = a0 + a1 s + a2 s^2 in s = z/H over bins 1..nb-2.
  Eigen::MatrixXd A(nb - 2, 3);
  Eigen::VectorXd y(nb - 2);
  for (int b = 1; b < nb - 1; ++b) {
    const double s = p.z[b] / p.H;
    A.row(b - 1) << 1, s, s * s;
    y(b - 1) = p.u[b];
  }
  const Eigen::Vector3d c = A.colPivHouseholderQr().solve(y);
  const double a0 = c(0), a1 = c(1) / p.H, a2 = c(2) / (p.H * p.H);
  p.nu_eff = -kF / (2 * a2);
  const double disc = std::sqrt(a1 * a1 - 4 * a2 * a0);
  p.z0 = std::min((-a1 + disc) / (2 * a2), (-a1 - disc) / (2 * a2));
  p.z1 = std::max((-a1 + disc) / (2 * a2), (-a1 - disc) / (2 * a2));
  const double peak_effective = kF / (2 * kNu) * std::pow((p.z1 - p.z0) / 2, 2);
  const double peak_nominal = kF * p.H * p.H / (8 * kNu);
  double umax = 0;
  for (int b = 0; b < nb; ++b) {
    const double z = p.z[b];
    const double fit = a0 + a1 * z + a2 * z * z;
    if (b > 0 && b < nb - 1)
      p.fit_residual = std::max(p.fit_residual, std::abs(p.u[b] - fit) / peak_effective);
    p.error_effective = std::max(
        p.error_effective, std::abs(p.u[b] - kF / (2 * kNu) * (z - p.z0) * (p.z1 - z)) / peak_effective);
    p.error_nominal =
        std::max(p.error_nominal, std::abs(p.u[b] - kF / (2 * kNu) * z * (p.H - z)) / peak_nominal);
    umax = std::max(umax, p.u[b]);
  }
  p.peak_ratio = umax / peak_nominal;
  return p;
}

void print(const std::string& label, const Profile& p) {
  const double peak = kF * p.H * p.H / (8 * kNu);
  std::cout << "poiseuille, " << label << ", t = " << p.time << " s:\n";
  for (std::size_t b = 0; b < p.z.size(); ++b)
    std::cout << "  z = " << p.z[b] / p.dr << " dr: u/u_max = " << p.u[b] / peak << " (analytic, "
              << "walls at the wall layers: " << kF / (2 * kNu) * p.z[b] * (p.H - p.z[b]) / peak
              << "; effective channel: "
              << kF / (2 * kNu) * (p.z[b] - p.z0) * (p.z1 - p.z[b]) / peak << ")\n";
  std::cout << "  fit on the interior bins: nu_eff/nu = " << p.nu_eff / kNu
            << ", no-slip planes at z0 = " << p.z0 / p.dr << " dr and H + " << (p.z1 - p.H) / p.dr
            << " dr (residual " << p.fit_residual << " of the peak)\n"
            << "  max deviation from the analytic profile of the effective channel: "
            << 100 * p.error_effective << " % of its peak; of the channel between the wall layers: "
            << 100 * p.error_nominal << " %; peak " << p.peak_ratio
            << " x F H^2/(8 nu); max |rho/rho0 - 1| = " << p.max_density_deviation
            << ", max |u_y|, |u_z| = " << p.max_cross_speed / peak << " u_max\n";
}

}  // namespace

TEST(Poiseuille, ProfileMatchesTheParabola) {
  const fs::path dir = sphworks::test::scratch_dir();
  const fs::path case_file = sphworks::test::source_dir() / "cases/poiseuille/case.toml";
  run_stage("sph-mesh2particles", case_file, "--out-dir", dir);
  run_stage("sph-wall", case_file, "--run-dir", dir);
  ASSERT_FALSE(HasFailure());

  // The recommended preset (the case as shipped), the same without the lattice calibration of
  // K (the plain consistent factor 20), then the seed preset (quartic kernel, the paper's 2-D
  // factor 16, dynamic walls, no diffusion).
  struct Variant {
    std::string label, sets;
  };
  const std::vector<Variant> variants = {
      {"recommended preset", ""},
      {"recommended preset, K = 20 not calibrated", "--set solver.laminar_calibration=false"},
      {"seed preset (quartic, K = 16)", "--set solver.preset=seed"},
  };
  std::vector<Profile> profiles;
  for (std::size_t v = 0; v < variants.size(); ++v) {
    const fs::path run_dir = dir / ("run" + std::to_string(v));
    fs::create_directories(run_dir);
    for (const char* f : {"fluid.h5", "walls.h5", "surfaces.h5"}) fs::copy_file(dir / f, run_dir / f);
    run_stage("sph-solve", case_file, "--run-dir", run_dir, variants[v].sets);
    ASSERT_FALSE(HasFailure()) << variants[v].label;
    int last = 0;
    while (fs::exists(snapshot(run_dir / "out", last + 1))) ++last;
    ASSERT_GE(last, 1);
    const Profile p = measure(snapshot(run_dir / "out", last));
    const Profile before = measure(snapshot(run_dir / "out", last - 1));
    print(variants[v].label, p);
    const std::size_t mid = p.u.size() / 2;
    const double change = std::abs(p.u[mid] / before.u[mid] - 1);
    std::cout << "  steady: centre velocity changed by " << change << " since t = " << before.time
              << " s\n";
    // Steady, and incompressible enough (the case's c0).
    EXPECT_LT(change, 2e-3) << variants[v].label;
    EXPECT_LT(p.max_density_deviation, 0.01) << variants[v].label;
    profiles.push_back(p);
  }
  RecordProperty("error_recommended", std::to_string(profiles[0].error_effective));
  RecordProperty("nu_eff_recommended", std::to_string(profiles[0].nu_eff / kNu));
  RecordProperty("error_uncalibrated", std::to_string(profiles[1].error_effective));
  RecordProperty("error_seed_preset", std::to_string(profiles[2].error_effective));
  RecordProperty("nu_eff_seed_preset", std::to_string(profiles[2].nu_eff / kNu));

  // The acceptance: the recommended preset's profile within 2 % of the parabola.
  EXPECT_LE(profiles[0].error_effective, 0.02);
}

// Free-slip plates (solver.wall_slip = free-slip, Adami walls): the walls exert no shear, so the
// body force accelerates the whole channel as a plug, u_x = F t in every layer; with no slip the
// layers next to the plates lag (a Stokes layer sqrt(nu t) = 6 dr thick at 0.1 s). The two runs
// from rest to 0.1 s (180 steps).
TEST(Poiseuille, FreeSlipPlatesAccelerateTheChannelAsAPlug) {
  const fs::path dir = sphworks::test::scratch_dir();
  const fs::path case_file = sphworks::test::source_dir() / "cases/poiseuille/case.toml";
  run_stage("sph-mesh2particles", case_file, "--out-dir", dir);
  run_stage("sph-wall", case_file, "--run-dir", dir);
  ASSERT_FALSE(HasFailure());
  double worst_free = 0, first_bin_noslip = 0;
  for (const std::string slip : {"free-slip", "no-slip"}) {
    const fs::path run_dir = dir / slip;
    fs::create_directories(run_dir);
    for (const char* f : {"fluid.h5", "walls.h5", "surfaces.h5"}) fs::copy_file(dir / f, run_dir / f);
    run_stage("sph-solve", case_file, "--run-dir", run_dir,
              "--set solver.t_end=0.1 --set solver.wall_slip=" + slip);
    ASSERT_FALSE(HasFailure()) << slip;
    int last = 0;
    while (fs::exists(snapshot(run_dir / "out", last + 1))) ++last;
    ASSERT_GE(last, 1);
    const Profile p = measure(snapshot(run_dir / "out", last));
    const double plug = kF * p.time;
    double worst = 0;
    std::cout << slip << " plates, t = " << p.time << " s, u_x / (F t) per layer:";
    for (double ub : p.u) {
      std::cout << ' ' << ub / plug;
      worst = std::max(worst, std::abs(ub / plug - 1));
    }
    std::cout << "\n  max deviation from the plug " << 100 * worst << " %\n";
    if (slip == "free-slip") {
      worst_free = worst;
    } else {
      first_bin_noslip = std::min(p.u.front(), p.u.back()) / plug;
    }
  }
  RecordProperty("free_slip_max_deviation", std::to_string(worst_free));
  EXPECT_LT(worst_free, 0.01);
  // The same measure tells the walls' shear where it acts.
  EXPECT_LT(first_bin_noslip, 0.7);
}
