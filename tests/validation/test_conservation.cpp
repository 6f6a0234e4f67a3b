// Conservation of the WCSPH scheme (issue acceptance): linear momentum in a periodic box
// without walls or gravity, angular momentum of a rotating free droplet (artificial viscosity and
// delta-SPH on), total mass exact. Both run 1000 steps through the solver library itself.
#include "sphworks/solver/settings.hpp"
#include "sphworks/solver/state.hpp"
#include "sphworks/solver/wcsph.hpp"
#include "small_wcsph_settings.hpp"

#include "sphworks/core/log.hpp"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <sstream>

using namespace sphworks;
using namespace sphworks::solver;

namespace {

// n^3 fluid particles on the lattice of spacing dr in [0, n dr)^3, density rho0.
SimState block(int n, double dr, double rho0) {
  SimState st;
  ParticleSet& ps = st.particles;
  ps.resize(static_cast<std::size_t>(n) * n * n);
  std::size_t i = 0;
  for (int z = 0; z < n; ++z)
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x, ++i) {
        ps.id[i] = i;
        ps.kind[i] = Kind::Fluid;
        ps.position[i] = Vec3((x + 0.5) * dr, (y + 0.5) * dr, (z + 0.5) * dr);
        ps.volume[i] = dr * dr * dr;
        ps.density[i] = rho0;
        ps.mass[i] = rho0 * ps.volume[i];
      }
  st.meta.dr = dr;
  st.meta.next_id = i;
  return st;
}

// The ball inscribed in block(n, dr, rho0), centred at (n dr / 2) (1, 1, 1).
SimState ball(int n, double dr, double rho0) {
  SimState st = block(n, dr, rho0);
  const Vec3 c = Vec3::Constant(0.5 * n * dr);
  std::vector<std::size_t> keep;
  for (std::size_t i = 0; i < st.particles.size(); ++i)
    if ((st.particles.position[i] - c).norm() < 0.5 * n * dr) keep.push_back(i);
  st.particles.permute(keep);
  return st;
}

Vec3 momentum(const ParticleSet& ps) {
  Vec3 p = Vec3::Zero();
  for (std::size_t i = 0; i < ps.size(); ++i) p += ps.mass[i] * ps.velocity[i];
  return p;
}
Vec3 angular_momentum(const ParticleSet& ps) {
  Vec3 L = Vec3::Zero();
  for (std::size_t i = 0; i < ps.size(); ++i) L += ps.mass[i] * ps.position[i].cross(ps.velocity[i]);
  return L;
}
double scale_of_momentum(const ParticleSet& ps) {
  double s = 0;
  for (std::size_t i = 0; i < ps.size(); ++i) s += ps.mass[i] * ps.velocity[i].norm();
  return s;
}
double mass_of(const ParticleSet& ps) {
  double m = 0;
  for (double x : ps.mass) m += x;
  return m;
}

}  // namespace

static void check_linear_momentum(TimeScheme scheme_kind) {
  const int n = 10;
  const double dr = 0.01, L = n * dr;
  Settings s = small_wcsph_settings(dr, Vec3::Zero(), Vec3::Constant(L));
  s.domain.faces.fill(FacePolicy::Periodic);
  s.physics.artificial_viscosity = 0.05;
  s.physics.diffusion = Diffusion::Molteni;
  s.time.scheme = scheme_kind;
  if (scheme_kind == TimeScheme::Verlet) s.time.cfl = 0.5;  // leapfrog: half the stable step
  SimState st = block(n, dr, 1000);
  // A smooth, non-uniform velocity field with a net drift: every pair term is exercised.
  for (std::size_t i = 0; i < st.particles.size(); ++i) {
    const Vec3& x = st.particles.position[i];
    st.particles.velocity[i] =
        Vec3(0.3 + 0.2 * std::sin(2 * M_PI * x.y() / L), 0.1 * std::cos(2 * M_PI * x.z() / L),
             -0.15 * std::sin(2 * M_PI * x.x() / L));
  }
  std::ostringstream sink;
  Log log(sink);
  Wcsph scheme(s, st);
  scheme.initialise(st, log);
  const double m0 = mass_of(st.particles);
  const Vec3 p0 = momentum(st.particles);
  const double scale = scale_of_momentum(st.particles);
  for (int k = 0; k < 1000; ++k) {
    scheme.prepare(st);
    scheme.advance(st);
  }
  const Vec3 p1 = momentum(st.particles);
  const double rel = (p1 - p0).norm() / scale;
  std::cout << "linear momentum drift after 1000 steps: " << rel << " (relative to sum m|u| = "
            << scale << " kg m/s), t = " << st.time << " s\n";
  EXPECT_LT(rel, 1e-12);
  EXPECT_EQ(mass_of(st.particles), m0);
  EXPECT_EQ(st.particles.size(), static_cast<std::size_t>(n * n * n));
}

TEST(Conservation, LinearMomentumPeriodicBox) { check_linear_momentum(TimeScheme::Symplectic); }

// Verlet: u_{n+1} - u_{n-1} and the Euler steps are sums of antisymmetric pair forces too.
TEST(Conservation, LinearMomentumPeriodicBoxVerlet) { check_linear_momentum(TimeScheme::Verlet); }

TEST(Conservation, AngularMomentumRotatingDroplet) {
  const int n = 12;
  const double dr = 0.01;
  const Vec3 c = Vec3::Constant(0.5 * n * dr);
  Settings s = small_wcsph_settings(dr, Vec3::Constant(-0.1), Vec3::Constant(0.22));
  s.physics.artificial_viscosity = 0.1;
  s.physics.diffusion = Diffusion::Molteni;
  // A ball of the block in rigid rotation about z through its centre.
  SimState st = ball(n, dr, 1000);
  ParticleSet& ps = st.particles;
  const double omega = 5;  // rad/s: rim speed 0.3 m/s, c0/30
  for (std::size_t i = 0; i < ps.size(); ++i)
    ps.velocity[i] = omega * Vec3(0, 0, 1).cross(ps.position[i] - c);
  std::ostringstream sink;
  Log log(sink);
  Wcsph scheme(s, st);
  scheme.initialise(st, log);
  const double m0 = mass_of(ps);
  const Vec3 L0 = angular_momentum(ps);
  const Vec3 p0 = momentum(ps);
  for (int k = 0; k < 1000; ++k) {
    scheme.prepare(st);
    scheme.advance(st);
  }
  const Vec3 L1 = angular_momentum(st.particles);
  const double rel = (L1 - L0).norm() / L0.norm();
  std::cout << "angular momentum drift after 1000 steps: " << rel << " (L0 = " << L0.norm()
            << " kg m^2/s, " << st.particles.size() << " particles), t = " << st.time << " s\n";
  EXPECT_LT(rel, 1e-12);
  EXPECT_LT((momentum(st.particles) - p0).norm() / scale_of_momentum(st.particles), 1e-12);
  EXPECT_EQ(mass_of(st.particles), m0);
  EXPECT_EQ(st.counters.deleted_open, 0);
}

// solver.pressure_floor: a ball of water thrown apart (u = k r) goes into tension; the floor
// holds every fluid pressure at or above it, it does act (a particle sits on it; without the
// floor the tension goes far below it), and the pair forces stay antisymmetric: the momentum
// stays to round-off. With less tension to hold it, the ball spreads further.
TEST(Conservation, PressureFloorHoldsTheTensionAndKeepsTheMomentum) {
  const int n = 12;
  const double dr = 0.01, floor = -1000;  // B = rho0 c0^2 / 7 = 14.3 kPa here
  const Vec3 c = Vec3::Constant(0.5 * n * dr);
  struct Outcome {
    double min_p = 0, spread = 0, drift = 0;
    int at_floor = 0;
  };
  const auto run = [&](bool with_floor) {
    Settings s = small_wcsph_settings(dr, Vec3::Constant(-0.2), Vec3::Constant(0.32));
    if (with_floor) s.physics.pressure_floor = floor;
    SimState st = ball(n, dr, 1000);
    ParticleSet& ps = st.particles;
    for (std::size_t i = 0; i < ps.size(); ++i) ps.velocity[i] = 8.0 * (ps.position[i] - c);
    std::ostringstream sink;
    Log log(sink);
    Wcsph scheme(s, st);
    scheme.initialise(st, log);
    const Vec3 p0 = momentum(ps);
    Outcome o;
    o.min_p = std::numeric_limits<double>::infinity();
    for (int k = 0; k < 150; ++k) {
      scheme.prepare(st);
      scheme.advance(st);
      for (std::size_t i = 0; i < st.particles.size(); ++i) {
        o.min_p = std::min(o.min_p, st.particles.pressure[i]);
        o.at_floor += st.particles.pressure[i] == floor;
      }
    }
    for (std::size_t i = 0; i < st.particles.size(); ++i)
      o.spread += (st.particles.position[i] - c).squaredNorm() / st.particles.size();
    o.spread = std::sqrt(o.spread);
    o.drift = (momentum(st.particles) - p0).norm() / scale_of_momentum(st.particles);
    std::cout << (with_floor ? "floor " : "no floor ") << ": lowest pressure " << o.min_p
              << " Pa, " << o.at_floor << " particle-steps on the floor, rms radius " << o.spread
              << " m, momentum drift " << o.drift << ", t = " << st.time << " s\n";
    return o;
  };
  const Outcome free = run(false), held = run(true);
  EXPECT_LT(free.min_p, 3 * floor);  // the test's ball does go into deep tension
  EXPECT_GE(held.min_p, floor);
  EXPECT_GT(held.at_floor, 0);
  EXPECT_GT(held.spread, free.spread);
  EXPECT_LT(held.drift, 1e-12);
  EXPECT_LT(free.drift, 1e-12);
}
