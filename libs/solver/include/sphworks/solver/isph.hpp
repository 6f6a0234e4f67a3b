#pragma once
// The ISPH projection scheme of design §5 (eqs 17-24, 16, 27) with OpenMP threads, on one
// process or across MPI ranks (a Distribution, as WCSPH); the pressure Poisson equation through
// hypre, its rows distributed over the ranks with the particles (docs/isph.md).
//
// One step, from the state at t_n:
//   prepare()  periodic wrap, cell list and canonical (cell, id) order; free-surface flags by
//              div r (eq. 27); the kernel-gradient correction (corrected gradient); shifting
//              vectors (option). The pressure is the last solve's (hydrostatic at t = 0).
//   advance()  time step (fixed, or eq. 25 with U = max(U_ref, max |u|));
//              predictor  u* = u_n + dt (g + nu lap u)        (eq. 22; walls u* = dt g)
//              PPE        -lap p = -(rho0/dt) div u*          (eq. 23, sph/ppe.hpp)
//              corrector  u_{n+1} = u* - (dt/rho0) grad p     (eq. 24 or its alternatives)
//              positions  r_{n+1} = r_n + dt u_{n+1} (+ shift) (eq. 16), the wall constraint
//              and the face policies of step_guards.hpp.
//              Nothing is written into the state before every guard has passed (a solve that
//              does not converge is a guard): GuardFailure leaves the state at t_n.
// The density stays rho0; walls never move.
#include "sphworks/solver/distribution.hpp"
#include "sphworks/solver/scheme.hpp"
#include "sphworks/spatial/active_cells.hpp"
#include "sphworks/sph/ppe.hpp"
#include "sphworks/sph/shifting.hpp"

#include <Eigen/Core>

#include <memory>
#include <vector>

namespace sphworks::solver {

class PpeSolver;
namespace detail {
class RowBlocks;
}

class Isph final : public Scheme {
 public:
  /// dist: across MPI ranks (N > 1), null on one process.
  Isph(const Settings& settings, const SimState& initial, Distribution* dist = nullptr);
  ~Isph() override;

  void initialise(SimState& state, Log& log) override;
  void prepare(SimState& state) override;
  StepInfo advance(SimState& state) override;
  const spatial::CellGrid& grid() const override { return dist_ ? dist_->grid() : grid_; }
  const std::vector<Vec3>& body_forces() const override { return body_force_; }
  int num_bodies() const override { return num_bodies_; }

  /// The last step's system and solution (tests: the residual, the roles): this rank's rows.
  const sph::PpeSystem& system() const { return sys_; }
  const std::vector<double>& solution() const { return x_; }

 private:
  double time_step(const SimState& state, StepInfo& info) const;
  // nu_t_ and nu_t_max_ from the strain rates of the step's start (solver.turbulence).
  void eddy_viscosity(const SimState& state);
  void projection_divergence(const SimState& state, double dt, StepInfo& info);
  spatial::CellGrid& active_grid() { return dist_ ? dist_->grid() : grid_; }
  bool ghost(std::size_t i) const { return dist_ && dist_->is_ghost(i); }
  // Runs a step's guards; across ranks every rank then stops alike (Distribution::agree).
  template <class F>
  void guarded(F&& f) {
    if (dist_) dist_->agree(f);
    else f();
  }
  // The pressure solve of one step (u_star_ done): assembly, hypre, the recomputed residual,
  // p_new_ for every particle of the storage (isph.cpp).
  template <class K>
  void solve_pressure(const K& kernel, const SimState& state, StepInfo& info,
                      const sph::PpeParams& pp, const sph::PpeConsistency& lin);
  // solver.ppe_negative_pressure = clamp: the fluid's rows of x_ at 0 and more, the wet wall
  // rows extrapolated again from them, and those that see no water within `support` at 0 and
  // more too (isph.cpp).
  void clamp_negative_pressure(const ParticleSet& ps, const sph::PpeParams& pp,
                               const detail::RowBlocks& blocks, double support);

  Settings settings_;
  Distribution* dist_ = nullptr;
  spatial::CellGrid grid_;
  // Cells with fluid and near it, rebuilt after each sort; null when every cell is visited.
  spatial::ActiveCells wet_cells_;
  const spatial::ActiveCells* wet() const { return settings_.skip_dry_cells ? &wet_cells_ : nullptr; }
  std::unique_ptr<PpeSolver> ppe_;
  int num_bodies_ = 0;
  double wall_bottom_ = 0;  // m, lowest boundary particle along -g (+inf: none)
  std::vector<Vec3> body_force_;
  std::vector<Vec3> force_, u_star_, u_new_, visc_acc_, shift_, void_, normal_, grad_;
  std::vector<double> div_, p_new_, x_, p_dir_;
  std::vector<Vec3> u_after_;                   // the new velocity, walls at rest (ppe.csv)
  std::vector<double> div_in_, div_out_;         // D(u*), D(u_{n+1}) of the fluid
  bool has_buffer_ = false;  // an inflow buffer in the storage (Dirichlet rows of its own)
  std::vector<std::uint8_t> surface_;
  // Air closure (solver.ppe_surface = air): the surface rows closed by air, and the rows that
  // stay Dirichlet (the other surface rows, inflow buffers); air_c0_ is the full lattice's
  // diagonal (sph/ppe.hpp).
  std::vector<std::uint8_t> air_, dirichlet_rows_;
  double air_c0_ = 0;
  // Fluid particles that are water (their fluid neighbours fill a quarter of the support; empty:
  // no wall clamp), and the walls in tension after the extrapolation, 2 where they see water
  // (clamp_negative_pressure).
  std::vector<std::uint8_t> water_, tension_;
  // m, fluid below each surface particle along its normal, and straight down (air closure)
  // fill_: the fluid neighbours' sum V W of each fluid particle (kWaterFill in isph.cpp).
  std::vector<double> depth_, depth_down_, fill_;
  // solver.turbulence = smagorinsky: each fluid particle's eddy viscosity (m^2/s) from its
  // strain rate at the start of the step, and its largest value over the ranks (eq. 25).
  std::vector<double> nu_t_;
  double nu_t_max_ = 0;
  std::vector<std::int64_t> parent_, index_of_id_;
  std::vector<std::uint32_t> wall_slot_;
  std::vector<float> wall_d2_;
  std::vector<std::pair<std::size_t, Vec3>> fix_;
  std::vector<std::size_t> keep_, leaving_;
  std::vector<Eigen::Matrix3d> kgc_, grad_u_;  // grad_u_: velocity gradients (eddy_viscosity)
  sph::PpeSystem sys_;
  sph::ShiftingWorkspace shift_ws_;
};

}  // namespace sphworks::solver
