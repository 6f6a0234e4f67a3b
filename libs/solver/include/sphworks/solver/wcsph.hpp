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
#include "sphworks/solver/distribution.hpp"
#include "sphworks/solver/scheme.hpp"
#include "sphworks/solver/settings.hpp"
#include "sphworks/solver/state.hpp"
#include "sphworks/spatial/active_cells.hpp"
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

class Wcsph final : public Scheme {
 public:
  /// The grid's box: the domain, grown on non-periodic axes to hold every particle of the
  /// initial state plus one kernel support.
  /// With a Distribution (MPI, N > 1 ranks): `initial` is this rank's part, the grid is the
  /// window of the global grid, and every step exchanges ghosts (docs/parallel.md).
  Wcsph(const Settings& settings, const SimState& initial, Distribution* dist = nullptr);
  ~Wcsph() override;

  /// t = 0 only: resolves c0, the hydrostatic density of fluid and wet walls, masses from
  /// densities and volumes. Logs what it did.
  void initialise(SimState& state, Log& log) override;
  /// Sorts and computes what the step needs at t_n (see the header comment).
  void prepare(SimState& state) override;
  /// Advances the prepared state by one step; throws GuardFailure.
  StepInfo advance(SimState& state) override;

  const Settings& settings() const { return settings_; }
  const spatial::CellGrid& grid() const override { return dist_ ? dist_->grid() : grid_; }
  /// Force of the fluid on each body (index = the particles' body field) at t_n, N, after
  /// advance() (summed before any deletion, body_forces.hpp).
  const std::vector<Vec3>& body_forces() const override { return body_force_; }
  int num_bodies() const override { return num_bodies_; }
  double h() const { return settings_.h(); }
  double support() const;

 private:
  StepInfo advance_step(SimState& state);
  void equation_of_state(SimState& state);
  double time_step(const SimState& state, StepInfo& info, double max_visc) const;
  spatial::CellGrid& active_grid() { return dist_ ? dist_->grid() : grid_; }
  bool ghost(std::size_t i) const { return dist_ && dist_->is_ghost(i); }
  // Runs a step's guards; across ranks every rank then stops alike (Distribution::agree).
  template <class F>
  void guarded(F&& f) {
    if (dist_) dist_->agree(f);
    else f();
  }

  Settings settings_;
  Distribution* dist_ = nullptr;
  spatial::CellGrid grid_;
  // Cells with fluid (wet) and near it, rebuilt after each sort; null when every cell is visited.
  spatial::ActiveCells wet_cells_;
  const spatial::ActiveCells* wet() const { return settings_.skip_dry_cells ? &wet_cells_ : nullptr; }
  // Per-particle work arrays, reused every step (no allocation once the count is stable).
  int num_bodies_ = 0;
  double laminar_factor_ = 0;  // K as applied (calibrated or not)
  std::vector<Vec3> body_force_;
  std::vector<Vec3> force_, shift_, u_visc_;
  std::vector<double> drho_, visc_max_, rho_h_, scratch_, scratch2_, div_;
  std::vector<std::uint8_t> surface_;
  std::vector<std::size_t> keep_, leaving_;
  std::vector<std::uint32_t> wall_row_;   // fluid particle -> its row of wall slots
  std::vector<std::uint32_t> wall_slot_;  // kWallSlots per fluid particle (wcsph_passes.hpp)
  std::vector<float> wall_d2_;
  std::vector<std::pair<std::size_t, Vec3>> fix_;
  std::vector<Eigen::Matrix3d> kgc_;
  sph::ShiftingWorkspace shift_ws_;
};

}  // namespace sphworks::solver
