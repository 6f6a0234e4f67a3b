#pragma once
// The WCSPH scheme of design §5 on one process with OpenMP threads (docs/wcsph.md).
//
// One step, from the state at t_n:
//   prepare()  periodic wrap, cell list and canonical (cell, id) order, Shepard filter (every N steps), equation of
//              state (walls: negative pressure clamped), wall state (Adami option), shifting
//              vectors. The state is now sorted, and the probes may sample it (grid()).
//   advance()  momentum pass (pair forces, incl. the fluid's force on every wall particle:
//              forces()), time step (fixed, or eq. 25 from those forces), then the symplectic
//              order of design §5:
//                 u_{n+1}   = u_n + dt a(rho_n, r_n)
//                 rho_{n+1} = rho_n + dt D(u_{n+1}, r_n)     (second pass, same pairs)
//                 r_{n+1}   = r_n + dt u_{n+1} (+ shifting)
//              or, with solver.time_scheme = verlet, ONE pass for forces and density rate
//              from t_n and u_{n+1} = u_{n-1} + 2 dt a_n, rho_{n+1} = rho_{n-1} + 2 dt D_n,
//              r_{n+1} = r_n + dt u_n + dt^2/2 a_n (an Euler step every N steps);
//              and the deletion of fluid particles past an open face (counted).
//              Nothing is written into the state before every guard has passed: a failed
//              guard (GuardFailure) leaves the state at t_n, ready for a checkpoint.
// Walls (wall and fictitious particles) never move; pairs of two boundary particles are
// skipped (they exchange nothing in the dynamic boundary).
#include "sphworks/core/error.hpp"
#include "sphworks/solver/settings.hpp"
#include "sphworks/solver/state.hpp"
#include "sphworks/spatial/cell_grid.hpp"
#include "sphworks/sph/shifting.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace sphworks {
class Log;
}

namespace sphworks::solver {

/// A guard of design §5b tripped: the run must stop. The state is still the last good one.
class GuardFailure : public Error {
 public:
  GuardFailure(std::string message, std::int64_t step, std::uint64_t id)
      : Error(std::move(message)), step_(step), id_(id) {}
  std::int64_t step() const { return step_; }
  std::uint64_t particle_id() const { return id_; }

 private:
  std::int64_t step_;
  std::uint64_t id_;
};

struct StepInfo {
  double dt = 0;
  const char* dt_limit = "fixed";  ///< which limit of eq. 25 set dt
  double max_speed = 0;            ///< m/s, fluid, at t_n
  double max_accel = 0;            ///< m/s^2, fluid, at t_n
  std::int64_t deleted = 0;        ///< fluid particles deleted at open faces by this step
  std::int64_t constrained = 0;    ///< fluid particles put back in front of a wall this step
};

class Wcsph {
 public:
  /// The grid's box: the domain, grown on non-periodic axes to hold every particle of the
  /// initial state plus one kernel support.
  Wcsph(const Settings& settings, const SimState& initial);
  ~Wcsph();

  /// t = 0 only: resolves c0, the hydrostatic density of fluid and wet walls, masses from
  /// densities and volumes. Logs what it did.
  void initialise(SimState& state, Log& log);
  /// Sorts and computes what the step needs at t_n (see the header comment).
  void prepare(SimState& state);
  /// Advances the prepared state by one step; throws GuardFailure.
  StepInfo advance(SimState& state);

  const Settings& settings() const { return settings_; }
  const spatial::CellGrid& grid() const { return grid_; }
  /// Force of the fluid on each body (index = the particles' body field) at t_n, N, after
  /// advance() (summed before any deletion, body_forces.hpp).
  const std::vector<Vec3>& body_forces() const { return body_force_; }
  int num_bodies() const { return num_bodies_; }
  double h() const { return settings_.h(); }
  double support() const;

 private:
  void equation_of_state(SimState& state);
  double time_step(const SimState& state, StepInfo& info) const;

  Settings settings_;
  spatial::CellGrid grid_;
  // Per-particle work arrays, reused every step (no allocation once the count is stable).
  int num_bodies_ = 0;
  double laminar_factor_ = 0;  // K as applied (calibrated or not)
  std::vector<Vec3> body_force_;
  std::vector<Vec3> force_, u_new_, shift_, u_visc_;
  std::vector<double> drho_, visc_, rho_h_, scratch_, scratch2_, div_, p_rho2_, vol_;
  std::vector<std::uint8_t> surface_;
  std::vector<std::size_t> keep_, leaving_;
  /// Smallest distance of a fluid particle in front of a wall particle's plane, dr.
  static constexpr double kWallGap = 0.1;
  std::vector<std::uint32_t> wall_slot_;  // kWallSlots per particle (wcsph_passes.hpp)
  std::vector<float> wall_d2_;
  std::vector<std::pair<std::size_t, Vec3>> fix_;
  std::vector<Eigen::Matrix3d> kgc_;
  sph::ShiftingWorkspace shift_ws_;
};

}  // namespace sphworks::solver
