#pragma once
// The state of a run that a checkpoint must hold to resume it exactly: the particles (every
// field, in any order: the next step sorts them canonically) and a few scalars.
#include "sphworks/core/particle_set.hpp"
#include "sphworks/io/particle_file.hpp"

#include <cstdint>
#include <vector>

namespace sphworks::solver {

struct RunCounters {
  std::int64_t deleted_open = 0;  ///< fluid particles deleted at open faces and outflows, whole run
  double deleted_mass = 0;        ///< kg, their mass
  std::int64_t entered = 0;       ///< buffer particles that became fluid at inflows, whole run
  double entered_mass = 0;        ///< kg, their mass
  std::int64_t shepard = 0;       ///< Shepard re-initialisations applied
  std::int64_t constrained = 0;   ///< fluid particles put back in front of a wall, whole run
};

struct SimState {
  ParticleSet particles;
  io::ParticleMetadata meta;  ///< dr, case name, local origin, next_id (travel to every file)
  double time = 0;            ///< s
  std::int64_t step = 0;
  double dt = 0;              ///< s, the last step's
  double dt_first = 0;        ///< s, the first step's (reference of the dt_min guard)
  double c0 = 0;              ///< m/s, resolved at t = 0 and kept across restarts
  double hydrostatic_level = 0;  ///< m, elevation of the initial free surface (Fourtakas)
  double accel_prev = 0;         ///< m/s^2, ISPH: the last step's max |g + viscous| of the fluid (eq. 25)
  RunCounters counters;
  /// Verlet only: velocity and density at t_{n-1}, in the particles' storage order (empty:
  /// the next step is an Euler step, as at t = 0 and after a Shepard filter).
  std::vector<Vec3> velocity_prev;
  std::vector<double> density_prev;
};

}  // namespace sphworks::solver
