#pragma once
// What the run loop (run.hpp) asks of a time-integration scheme: WCSPH (wcsph.hpp) or ISPH
// (isph.hpp), chosen by solver.scheme. One step is prepare() at t_n (sort, flags, what the
// probes sample), then advance() to t_{n+1}; a guard that trips throws GuardFailure and leaves
// the state at t_n for the checkpoint.
#include "sphworks/core/error.hpp"
#include "sphworks/solver/settings.hpp"
#include "sphworks/solver/state.hpp"
#include "sphworks/spatial/cell_grid.hpp"

#include <cstdint>
#include <memory>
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
  std::int64_t deleted = 0;        ///< fluid particles deleted at open faces and outflows
  double deleted_mass = 0;         ///< kg, their mass
  std::int64_t constrained = 0;    ///< fluid particles put back in front of a wall this step
  // ISPH: the pressure Poisson solve of the step.
  int ppe_iterations = -1;         ///< -1: no solve (WCSPH)
  double ppe_residual = 0;         ///< relative, recomputed from the assembled matrix
  double ppe_setup_seconds = 0, ppe_solve_seconds = 0;
  std::size_t ppe_rows = 0, ppe_surface = 0;
  /// RMS over the fluid particles that are unknowns of the PPE of dt D(u*), the divergence the
  /// projection is given, and of dt D(u_{n+1}), what it left: the relative volume change of a
  /// step before and after it (docs/isph.md "ppe.csv").
  double ppe_divergence_in = 0, ppe_divergence_out = 0;
};

class Scheme {
 public:
  virtual ~Scheme() = default;
  /// t = 0 only: resolves the initial state (hydrostatic pressure, masses). Logs what it did.
  virtual void initialise(SimState& state, Log& log) = 0;
  /// Sorts and computes what the step needs at t_n.
  virtual void prepare(SimState& state) = 0;
  /// Advances the prepared state by one step; throws GuardFailure.
  virtual StepInfo advance(SimState& state) = 0;
  virtual const spatial::CellGrid& grid() const = 0;
  /// Force of the fluid on each body (index = the particles' body field) at t_n, N, after
  /// advance().
  virtual const std::vector<Vec3>& body_forces() const = 0;
  virtual int num_bodies() const = 0;
};

class Distribution;

/// The scheme of settings.scheme for this initial state; `dist` across MPI ranks (N > 1),
/// null on one process.
std::unique_ptr<Scheme> make_scheme(const Settings& settings, const SimState& initial,
                                    Distribution* dist = nullptr);

}  // namespace sphworks::solver
