#pragma once
// The ends of a step that both schemes share across ranks (wcsph.cpp, isph.cpp): the forces
// on the bodies from each rank's own boundary particles, and the step's counts over all ranks
// once the ghosts are dropped.
#include "sphworks/solver/body_forces.hpp"
#include "sphworks/solver/distribution.hpp"

#include "step_guards.hpp"

#include <cmath>
#include <vector>

namespace sphworks::solver::detail {

/// Each body's force from the boundary particles' `force`; across ranks each rank sums its own
/// (the ghosts' entries are zeroed) and the sum over ranks is the force (in another order than
/// on one rank: equal to round-off).
inline std::vector<Vec3> step_body_forces(const ParticleSet& ps, std::vector<Vec3>& force,
                                          int num_bodies, Distribution* dist) {
  if (!dist) return sum_body_forces(ps, force, num_bodies);
  for (std::size_t i = 0; i < ps.size(); ++i)
    if (dist->is_ghost(i)) force[i] = Vec3::Zero();
  std::vector<Vec3> bodies = sum_body_forces(ps, force, num_bodies);
  std::vector<double> f(3 * bodies.size());
  for (std::size_t b = 0; b < bodies.size(); ++b)
    for (int k = 0; k < 3; ++k) f[3 * b + k] = bodies[b][k];
  dist->sum(f);
  for (std::size_t b = 0; b < bodies.size(); ++b)
    bodies[b] = Vec3(f[3 * b], f[3 * b + 1], f[3 * b + 2]);
  return bodies;
}

/// Across ranks, after the commit: the ghosts go with the particles that left (`leaving`,
/// ascending; the next prepare() exchanges anew), and the wall-constraint corrections, the
/// deletions and their mass are summed over ranks into the step's record.
inline void finish_step_across(Distribution& dist, SimState& st, StepInfo& info,
                               const std::vector<std::size_t>& leaving, double left_mass,
                               double dt, std::vector<std::size_t>& keep) {
  dist.drop_ghosts(st, leaving, keep);
  std::vector<double> sums{info.constrained * 1.0, leaving.size() * 1.0, left_mass};
  dist.sum(sums);
  info.constrained = std::llround(sums[0]);
  finish_step(st, info, static_cast<std::size_t>(std::llround(sums[1])), sums[2], dt);
}

}  // namespace sphworks::solver::detail
