// The dynamic boundary (solver.boundary = "dynamic", the seed and dualsphysics presets) holds no
// tension: a wall particle's density by continuity stays at rho0 or above (docs/wcsph.md "Walls:
// the default and why"). Water that leaves a wall drives the wall's continuity rate negative; without the
// floor the deficit grew until the SPHERIC `seed` run at the paper's spacing stopped on the
// density guard (a floor particle at -0.27 kg/m^3 at t = 3.63 s).
#include "sphworks/solver/settings.hpp"
#include "sphworks/solver/state.hpp"
#include "sphworks/solver/wcsph.hpp"
#include "small_wcsph_settings.hpp"

#include "sphworks/core/log.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <sstream>

using namespace sphworks;
using namespace sphworks::solver;

TEST(DynamicBoundary, WallDensityStaysAtRho0WhenTheWaterLeaves) {
  const double dr = 0.01, rho0 = 1000;
  const int nw = 12, nf = 8, layers = 4;
  SimState st;
  ParticleSet& ps = st.particles;
  ps.resize(static_cast<std::size_t>(nw * nw + nf * nf * layers));
  std::size_t i = 0;
  for (int y = 0; y < nw; ++y)  // a floor of wall particles at z = 0, normal up
    for (int x = 0; x < nw; ++x, ++i) {
      ps.id[i] = i;
      ps.kind[i] = Kind::Wall;
      ps.position[i] = Vec3((x + 0.5) * dr, (y + 0.5) * dr, 0);
      ps.normal[i] = Vec3(0, 0, 1);
      ps.volume[i] = dr * dr * dr;
    }
  // A block of water on it, half a spacing above, moving away from the floor.
  for (int z = 0; z < layers; ++z)
    for (int y = 0; y < nf; ++y)
      for (int x = 0; x < nf; ++x, ++i) {
        ps.id[i] = i;
        ps.kind[i] = Kind::Fluid;
        ps.position[i] = Vec3((x + 2.5) * dr, (y + 2.5) * dr, (z + 0.5) * dr);
        ps.volume[i] = dr * dr * dr;
        ps.velocity[i] = Vec3(0, 0, 0.5);
      }
  for (std::size_t k = 0; k < ps.size(); ++k) {
    ps.density[k] = rho0;
    ps.mass[k] = rho0 * ps.volume[k];
  }
  st.meta.dr = dr;
  st.meta.next_id = i;

  Settings s = small_wcsph_settings(dr, Vec3(-0.05, -0.05, -0.05), Vec3(0.17, 0.17, 0.3));
  s.physics.boundary = Boundary::Dynamic;

  std::ostringstream sink;
  Log log(sink);
  Wcsph scheme(s, st);
  scheme.initialise(st, log);
  double wall_min = std::numeric_limits<double>::infinity(), fluid_min = wall_min;
  for (int k = 0; k < 60; ++k) {
    scheme.prepare(st);
    scheme.advance(st);
    for (std::size_t j = 0; j < st.particles.size(); ++j) {
      const double rho = st.particles.density[j];
      if (st.particles.kind[j] == Kind::Wall)
        wall_min = std::min(wall_min, rho);
      else
        fluid_min = std::min(fluid_min, rho);
    }
  }
  // The same pairs thin the water's bottom layer: the walls' rate was negative too.
  EXPECT_LT(fluid_min, rho0 - 0.1) << "the water did not leave the floor: the test shows nothing";
  EXPECT_EQ(wall_min, rho0);
}
