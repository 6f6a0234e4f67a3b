// The ISPH step: prepare (sort, free surface, correction, shifting) and advance (predictor,
// pressure Poisson solve, corrector, positions), on one process or across ranks. docs/isph.md.
#include "sphworks/solver/isph.hpp"

#include "sphworks/core/log.hpp"
#include "sphworks/solver/body_forces.hpp"
#include "sphworks/solver/ppe_solver.hpp"
#include "sphworks/spatial/pair_loop.hpp"
#include "sphworks/sph/eddy_viscosity.hpp"
#include "sphworks/sph/free_surface.hpp"
#include "sphworks/sph/free_surface_marrone.hpp"
#include "sphworks/sph/isph_terms.hpp"
#include "sphworks/sph/kernel_correction.hpp"
#include "sphworks/sph/kernels.hpp"
#include "sphworks/sph/wcsph_terms.hpp"

#include "scheme_common.hpp"
#include "isph_ranks.hpp"
#include "rank_sums.hpp"
#include "step_guards.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace sphworks::solver {

namespace {

// A fluid particle is water, not a drop or a jet a particle thick, when its fluid neighbours'
// sum V W reaches this (Wendland at alpha 2 on the lattice: 0.64 under a flat surface, 0.32 in a
// single layer, 0.09 along a line of particles). With the wall clamp the walls beside no water
// hold no tension, and a drop is a Dirichlet row (solve_pressure).
constexpr double kWaterFill = 0.25;

PpeSolverSettings solver_settings(const Settings& s) {
  PpeSolverSettings p;
  p.tolerance = s.isph.tolerance;
  p.max_iterations = s.isph.max_iterations;
  p.preconditioner = s.isph.preconditioner == PpeMethod::Jacobi ? PpePreconditioner::Jacobi
                                                                 : PpePreconditioner::BoomerAmg;
  return p;
}

// Lowest elevation (along -g) of the boundary particles, which never move: the depth scale of
// U_ref = sqrt(2 g H) is the hydrostatic level above it. +inf without walls.
double lowest_wall(const Settings& s, const SimState& st) {
  const Vec3 up = detail::up_direction(detail::hydrostatic_gravity(s));
  double lo = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < st.particles.size(); ++i)
    if (st.particles.kind[i] != Kind::Fluid) lo = std::min(lo, up.dot(st.particles.position[i]));
  return lo;
}


// x at any global row: this rank's rows from x, the other ranks' rows (those named at
// construction, fetched once; collective) from their owners. x must not change in between.
class RowValues {
 public:
  RowValues(const detail::RowBlocks& blocks, std::span<const double> x,
            std::vector<std::int64_t> remote)
      : blocks_(blocks), x_(x), remote_(std::move(remote)) {
    std::sort(remote_.begin(), remote_.end());
    remote_.erase(std::unique(remote_.begin(), remote_.end()), remote_.end());
    blocks.values_at(x, remote_, remote_x_);
  }
  double operator()(std::int64_t r) const {
    if (blocks_.mine(r)) return x_[static_cast<std::size_t>(r - blocks_.first())];
    const auto it = std::lower_bound(remote_.begin(), remote_.end(), r);
    return remote_x_[static_cast<std::size_t>(it - remote_.begin())];
  }

 private:
  const detail::RowBlocks& blocks_;
  std::span<const double> x_;
  std::vector<std::int64_t> remote_;
  std::vector<double> remote_x_;
};

}  // namespace

Isph::Isph(const Settings& settings, const SimState& initial, Distribution* dist)
    : settings_(settings), dist_(dist),
      grid_(dist ? dist->global_box() : detail::grid_box(settings, initial),
            detail::support_of(settings), 2),
      ppe_(std::make_unique<PpeSolver>(solver_settings(settings),
                                       dist ? dist->comm() : MPI_COMM_WORLD)) {
  for (std::int32_t b : initial.particles.body) num_bodies_ = std::max(num_bodies_, b + 1);
  wall_bottom_ = lowest_wall(settings, initial);
  if (dist_) {
    num_bodies_ = static_cast<int>(dist_->max(num_bodies_));
    wall_bottom_ = dist_->min(wall_bottom_);
  }
}

Isph::~Isph() = default;

void Isph::initialise(SimState& st, Log& log) {
  ParticleSet& ps = st.particles;
  const PhysicsSettings& ph = settings_.physics;
  const Vec3 gh = detail::hydrostatic_gravity(settings_);
  const double dr = settings_.dr, g = gh.norm();
  const Vec3 up = detail::up_direction(gh);
  if (dist_) dist_->agree([&] { detail::check_fluid_inside(settings_, ps, false); });
  else detail::check_fluid_inside(settings_, ps);
  double top = -std::numeric_limits<double>::infinity();
  std::int64_t nfluid = 0, nall = static_cast<std::int64_t>(ps.size());
  for (std::size_t i = 0; i < ps.size(); ++i)
    if (ps.kind[i] == Kind::Fluid) {
      ++nfluid;
      top = std::max(top, up.dot(ps.position[i]));
    }
  if (dist_) {
    top = dist_->max(top);
    nfluid = dist_->sum(nfluid);
    nall = dist_->sum(nall);
    if (nfluid == 0)
      throw Collective<InputError>("sph-solve: the run has no fluid particle (check the case's "
                                   "fluid volume and fluid.h5)");
  }
  const double level = ph.has_hydrostatic_level ? ph.hydrostatic_level : top + 0.5 * dr;
  st.hydrostatic_level = level;
  st.c0 = 0;  // incompressible
  // Density rho0 everywhere (masses from the sampling volumes); pressure hydrostatic below the
  // level for every particle (the first solve's initial guess, and what t = 0 outputs show).
  for (std::size_t i = 0; i < ps.size(); ++i) {
    double vol = ps.volume[i];
    if (!(vol > 0)) vol = dr * dr * dr;
    ps.volume[i] = vol;
    ps.density[i] = ph.rho0;
    ps.mass[i] = ph.rho0 * vol;
    if (ps.kind[i] != Kind::Fluid) ps.velocity[i] = Vec3::Zero();
    ps.pressure[i] = ph.rho0 * g * std::max(level - up.dot(ps.position[i]), 0.0);
  }
  log.info("initial state: rho0 everywhere, hydrostatic pressure below z = ", level, " m (",
           nfluid, " fluid, ", nall - nfluid, " wall and fictitious particles)");
}

void Isph::prepare(SimState& st) {
  ParticleSet& ps = st.particles;
  const PhysicsSettings& ph = settings_.physics;
  // Across ranks: migration, ghosts (one support around the rank's box), canonical order.
  if (dist_) dist_->exchange(st);
  else detail::sort_or_fail(grid_, ps, st.step);
  spatial::CellGrid& grid = active_grid();
  const std::size_t n = ps.size();
  // The passes over fluid particles skip the rest (bit-identical; spatial/active_cells.hpp).
  if (settings_.skip_dry_cells)
    wet_cells_.build(grid, [&](std::size_t i) { return ps.kind[i] == Kind::Fluid; });
  // Across ranks a parent may be beyond the halo (-1 here): the assembly asks its owner.
  sph::parent_indices(ps, parent_, index_of_id_);
  div_.resize(n);
  surface_.resize(n);
  sph::with_kernel(ph.kernel, settings_.h(), [&](const auto& kernel) {
    // Marrone's first stage sums the kernel correction's matrix: it is kept for it.
    const bool corrected = settings_.isph.gradient == PressureGradient::Corrected;
    if (corrected) kgc_.resize(n);
    if (settings_.isph.marrone) {
      normal_.resize(n);
      sph::marrone_surface_flags(kernel, grid, ps, sph::MarroneParams{}, div_, normal_, surface_,
                                 settings_.threads,
                                 corrected ? std::span<Eigen::Matrix3d>(kgc_)
                                           : std::span<Eigen::Matrix3d>(),
                                 wet());
    } else {
      sph::FreeSurfaceParams fp;
      fp.dr = settings_.dr;
      fp.fraction = settings_.isph.surface_fraction;
      sph::free_surface_flags(kernel, grid, ps, fp, div_, surface_, settings_.threads);
    }
    // Every pass below reads its neighbours' flags: the ghosts get their owners' (whose
    // neighbourhoods are complete).
    if (dist_) {
      dist_->refresh(div_);
      dist_->refresh(surface_);
      if (settings_.isph.marrone) dist_->refresh(normal_);
    }
    const bool hydrostatic = settings_.isph.hydrostatic_consistency;
    // Inflow buffer particles (solver/inflow.hpp) are Dirichlet rows at their prescribed
    // pressure, like free-surface particles at theirs.
    has_buffer_ = false;
    for (std::size_t i = 0; i < n; ++i)
      if (ps.flags[i] & flag::kBuffer) {
        surface_[i] = 1;
        has_buffer_ = true;
      }
    if (corrected) {
      if (settings_.isph.marrone) sph::correction_from_moments(ps, kgc_);
      else sph::kernel_correction(kernel, grid, ps, kgc_, {}, settings_.threads);
      if (dist_) dist_->refresh(kgc_);
    }
    if (hydrostatic) {
      // The hydrostatic gradient rho0 g stands for the pressure gradient in the consistency
      // terms (sph/ppe.hpp): it makes still water exact. The lagged gradient of p_n would also
      // correct the dynamic part, but it feeds an impact's pressure back into the next step's
      // source and blew the SPHERIC dam break up at the back-wall impact (docs/isph.md).
      const Vec3 G = ph.rho0 * detail::hydrostatic_gravity(settings_);
      p_dir_.assign(n, 0.0);
      const Kind* kind = ps.kind.data();
      if (!settings_.isph.marrone) {
        void_.assign(n, Vec3::Zero());
        spatial::for_each_neighbour(
            grid, std::span<const Vec3>(ps.position), kernel.support(),
            [&](std::size_t a, std::size_t b, const Vec3& r_ab, double r2) {
              if (kind[a] != Kind::Fluid || !(r2 > 0)) return;
              const double r = std::sqrt(r2);
              void_[a] -= (ps.mass[b] / ph.rho0 * kernel.dW(r) / r) * r_ab;
            },
            settings_.threads, wet(), spatial::Gather::OfWet);
      }
      for (std::size_t i = 0; i < n; ++i) {
        if (kind[i] != Kind::Fluid || !surface_[i]) continue;
        // Marrone's normal where it ran (renormalised), else the plain void direction.
        const Vec3 nv = settings_.isph.marrone ? normal_[i] : void_[i];
        const double vn = nv.norm();
        if (vn > 0) p_dir_[i] = std::max(0.0, -0.5 * settings_.dr * G.dot(nv / vn));
      }
    } else if (has_buffer_ || dist_) {
      p_dir_.assign(n, 0.0);
    }
    if (has_buffer_)
      for (std::size_t i = 0; i < n; ++i)
        if (ps.flags[i] & flag::kBuffer) p_dir_[i] = ps.pressure[i];
    // The surface values from the owners' normals (a ghost's void sum is partial); every rank
    // refreshes, with or without values of its own.
    if (dist_) dist_->refresh(p_dir_);
    if (ph.shifting) {
      // Skillen et al. 2013 with Lind's free-surface treatment, as in WCSPH (docs/wcsph.md),
      // with the previous step's dt.
      shift_.resize(n);
      sph::ShiftingParams sp;
      sp.dr = settings_.dr;
      sp.law = sph::ShiftingLaw::Skillen;
      sp.A = ph.shifting_coefficient;
      sp.wall_tangential = ph.shifting_along_walls;
      sp.dt = st.dt > 0 ? st.dt : settings_.time.dt_fixed;
      if (sp.dt > 0)
        sph::shifting(kernel, grid, ps, sp, surface_, {}, shift_, shift_ws_, settings_.threads,
                      wet());
      else
        std::fill(shift_.begin(), shift_.end(), Vec3::Zero());
    }
  });
}

// solver.turbulence = smagorinsky (sph/eddy_viscosity.hpp): nu_t of every fluid particle from
// the velocities at the step's start, the owners' values on the ghosts (a ghost's sum is partial).
void Isph::eddy_viscosity(const SimState& st) {
  nu_t_max_ = 0;
  const double cs = settings_.isph.smagorinsky_cs;
  if (!(cs > 0)) return;
  const ParticleSet& ps = st.particles;
  const std::size_t n = ps.size();
  nu_t_.resize(n);
  grad_u_.resize(n);
  sph::with_kernel(settings_.physics.kernel, settings_.h(), [&](const auto& kernel) {
    sph::smagorinsky_viscosity(kernel, active_grid(), ps, settings_.physics.rho0,
                               cs * settings_.dr, nu_t_, grad_u_, settings_.threads, wet());
  });
  for (std::size_t i = 0; i < n; ++i)
    if (!ghost(i)) nu_t_max_ = std::max(nu_t_max_, nu_t_[i]);
  if (dist_) {
    dist_->refresh(nu_t_);
    nu_t_max_ = dist_->max(nu_t_max_);
  }
}

double Isph::time_step(const SimState& st, StepInfo& info) const {
  if (settings_.time.dt_fixed > 0) {
    info.dt_limit = "fixed";
    return settings_.time.dt_fixed;
  }
  const double h = settings_.h();
  const double g = detail::hydrostatic_gravity(settings_).norm();
  double u_ref = settings_.isph.u_ref;
  if (!(u_ref > 0) && std::isfinite(wall_bottom_))
    u_ref = std::sqrt(2 * g * std::max(st.hydrostatic_level - wall_bottom_, 0.0));
  const double U = std::max(u_ref, info.max_speed);
  double dt = std::numeric_limits<double>::infinity();
  if (U > 0) {
    dt = 0.4 * h / U;
    info.dt_limit = "velocity (0.4 h/U)";
  }
  const double F = std::max(st.accel_prev, settings_.physics.gravity.norm());
  if (F > 0 && 0.25 * std::sqrt(h / F) < dt) {
    dt = 0.25 * std::sqrt(h / F);
    info.dt_limit = "acceleration (0.25 sqrt(h/F))";
  }
  const double nu =
      settings_.physics.laminar_factor > 0 ? settings_.physics.nu + nu_t_max_ : 0;
  if (nu > 0 && 0.125 * h * h / nu < dt) {
    dt = 0.125 * h * h / nu;
    info.dt_limit = "viscosity (0.125 h^2/nu)";
  }
  if (!std::isfinite(dt))
    throw InputError("sph-solve: ISPH has no time-step limit here (no velocity, no gravity, no "
                     "viscosity): set solver.dt or solver.u_ref in the case file");
  return settings_.time.cfl * dt;
}

template <class K>
void Isph::solve_pressure(const K& kernel, const SimState& st, StepInfo& info,
                          const sph::PpeParams& pp, const sph::PpeConsistency& lin) {
  const ParticleSet& ps = st.particles;
  const std::size_t n = ps.size();
  const int threads = settings_.threads;
  spatial::CellGrid& grid = active_grid();
  // Rows: this rank's fluid and wall particles, numbered after the lower ranks' rows.
  std::int64_t own_rows = 0;
  for (std::size_t i = 0; i < n; ++i) own_rows += ps.kind[i] != Kind::Fictitious && !ghost(i);
  const detail::RowBlocks blocks(dist_ ? dist_->comm() : MPI_COMM_SELF, own_rows);
  std::span<const std::uint8_t> ghost_flags;
  if (dist_) ghost_flags = dist_->ghost();
  // Extrapolated wall rows read their fluid neighbours only: walls away from the water are
  // not visited.
  // With the air closure the air-closed surface rows are unknowns; the other surface rows and
  // the inflow buffers stay Dirichlet.
  // With the wall clamp a drop (a fluid particle that is not water_) is a Dirichlet row too,
  // wherever Marrone's test put it: beside a wall its support is full of wall and fictitious
  // particles, so it is not flagged as surface, and the walls extrapolated from the drop itself
  // do not anchor its row; its pressure then came out of a nearly singular block at 1/dt scale
  // (MPa, docs/isph.md "Drops at the walls").
  const bool drops = !water_.empty();
  if (!lin.air.empty() || drops) {
    dirichlet_rows_.resize(n);
    for (std::size_t i = 0; i < n; ++i)
      dirichlet_rows_[i] = static_cast<std::uint8_t>(
          (surface_[i] && (lin.air.empty() || !lin.air[i])) ||
          (drops && ps.kind[i] == Kind::Fluid && !water_[i]));
  }
  sph::ppe_rows(kernel, grid, ps, lin.air.empty() && !drops ? surface_ : dirichlet_rows_, sys_,
                blocks.first(), threads, ghost_flags, pp.extrapolated_walls ? wet() : nullptr);
  if (dist_) {
    // A ghost's row and role are its owner's (a ghost wall's wetness is decided where its
    // neighbourhood is complete); then the parents' links, from the ranks that hold them.
    dist_->refresh(sys_.row_of);
    dist_->refresh(sys_.role);
  }
  sph::ppe_links(ps, pp, parent_, lin.dirichlet, sys_);
  if (dist_) {
    detail::link_remote_parents(dist_->comm(), ps, ghost_flags, parent_, lin.dirichlet, pp, sys_);
    dist_->refresh(sys_.link);
  }
  sph::ppe_entries(kernel, grid, ps, pp, u_star_, sys_, blocks.total(), threads, lin);

  // Solved from the last pressure.
  const std::size_t rows = sys_.particle_of.size();
  x_.resize(rows);
  for (std::size_t r = 0; r < rows; ++r) x_[r] = ps.pressure[sys_.particle_of[r]];
  const PpeSolveReport rep = ppe_->solve(sys_.A, sys_.b, x_);
  info.ppe_iterations = rep.iterations;
  info.ppe_residual = dist_ ? detail::relative_residual_across(blocks, sys_.A, sys_.b, x_)
                            : sph::relative_residual(sys_.A, sys_.b, x_);
  info.ppe_setup_seconds = rep.setup_seconds;
  info.ppe_solve_seconds = rep.solve_seconds;
  info.ppe_rows = static_cast<std::size_t>(blocks.total());
  info.ppe_surface = dist_ ? static_cast<std::size_t>(dist_->sum(std::int64_t(sys_.dirichlet)))
                           : sys_.dirichlet;
  // The solver's own residual is a recurrence; the recomputed one decides (a little slack for
  // the rounding of the recomputation). Both are global: every rank stops alike.
  if (!rep.converged || !(info.ppe_residual <= 10 * settings_.isph.tolerance)) {
    std::ostringstream o;
    o << "step " << st.step << ", t = " << st.time << " s: the pressure Poisson solve did not "
      << "converge (" << rep.iterations << " iterations, relative residual "
      << info.ppe_residual << " > solver.ppe_tolerance " << settings_.isph.tolerance
      << "): raise solver.ppe_max_iterations, or check the flow (a blow-up shows as a huge "
         "source)";
    throw GuardFailure(o.str(), st.step, 0);
  }
  if (settings_.isph.clamp_negative) clamp_negative_pressure(ps, pp, blocks, kernel.support());
  if (!dist_) {
    sph::scatter_pressure(sys_, pp, x_, p_new_);
    return;
  }
  // The storage's pressure: own rows from x, the ghosts' rows and the parents on other ranks
  // from their owners' solution.
  std::vector<std::int64_t> remote;
  for (std::size_t i = 0; i < n; ++i) {
    const std::int64_t r = sys_.row_of[i] >= 0 ? sys_.row_of[i] : sys_.link[i].row;
    if (r >= 0 && !blocks.mine(r)) remote.push_back(r);
  }
  const RowValues values(blocks, x_, std::move(remote));
  sph::scatter_pressure_by_row(sys_, pp, std::span<double>(p_new_), values);
}

void Isph::clamp_negative_pressure(const ParticleSet& ps, const sph::PpeParams& pp,
                                   const detail::RowBlocks& blocks, double support) {
  // The fluid's rows only: a wall particle above the water line carries the linear extension
  // of the hydrostatic pressure (negative there), which the contact line needs to stay still.
  const std::size_t rows = sys_.particle_of.size();
  for (std::size_t r = 0; r < rows; ++r)
    if (ps.kind[sys_.particle_of[r]] == Kind::Fluid) x_[r] = std::max(x_[r], 0.0);
  if (!pp.extrapolated_walls) return;
  // Then each wet wall row again, from the clamped fluid (sph::extrapolate_wall_rows). Without
  // it the walls kept the unclamped solution's tension: the paper-spacing dam break had -28 kPa
  // on wall particles beside fluid at 0, which sucked a lone particle through the -y wall at
  // t = 0.5 s (docs/isph.md "Negative pressure").
  // A wall row's remote columns are fluid ghosts' rows; on one rank there are none.
  const sph::CsrMatrix& A = sys_.A;
  std::vector<std::int64_t> remote;
  for (std::size_t r = 0; dist_ && r < rows; ++r) {
    const std::size_t a = sys_.particle_of[r];
    if (ps.kind[a] != Kind::Wall || sys_.role[a] != sph::PpeRole::Unknown) continue;
    for (auto k = A.row_ptr[r]; k < A.row_ptr[r + 1]; ++k)
      if (!blocks.mine(A.col[static_cast<std::size_t>(k)]))
        remote.push_back(A.col[static_cast<std::size_t>(k)]);
  }
  const RowValues values(blocks, x_, std::move(remote));  // collective: every rank calls it
  sph::extrapolate_wall_rows(ps, sys_, std::span<double>(x_), values);
  // A wall particle that sees no water, only drops or a jet a particle thick, holds no tension:
  // with the linear extension a drop on a vertical wall hung from the wall particles above it
  // (-600 Pa beside a drop at 0 in the SPHERIC `ci` run, which climbed the x = 0 corner at
  // 1 m/s against gravity and left over the top). Still water's contact line is not touched.
  // Only the walls left in tension are searched for water (1: in tension, 2: and sees water).
  if (water_.empty()) return;
  tension_.assign(ps.size(), 0);
  for (std::size_t r = 0; r < rows; ++r)
    if (ps.kind[sys_.particle_of[r]] == Kind::Wall && x_[r] < 0) tension_[sys_.particle_of[r]] = 1;
  spatial::for_each_neighbour_of(
      active_grid(), std::span<const Vec3>(ps.position), support,
      [&](std::size_t i) { return tension_[i] != 0; },
      [&](std::size_t a, std::size_t b, const Vec3&, double) {
        if (ps.kind[b] == Kind::Fluid && water_[b]) tension_[a] = 2;
      },
      settings_.threads, wet(), spatial::Gather::FromWet);
  for (std::size_t r = 0; r < rows; ++r)
    if (tension_[sys_.particle_of[r]] == 1) x_[r] = 0;
}

// How incompressible the step was: the RMS of dt D(u*) and of dt D(u_{n+1}) over the fluid
// particles that are unknowns of the PPE (an exact projection leaves ~0; docs/isph.md
// "How much divergence the projection removes"). Walls are at rest after the step; before it
// they carry the predictor's u* as in the PPE's source.
void Isph::projection_divergence(const SimState& st, double dt, StepInfo& info) {
  const ParticleSet& ps = st.particles;
  const std::size_t n = ps.size();
  u_after_.resize(n);
  for (std::size_t i = 0; i < n; ++i)
    u_after_[i] = ps.kind[i] == Kind::Fluid ? u_new_[i] : ps.velocity[i];
  if (dist_) dist_->refresh(u_after_);  // the ghosts' corrected velocities
  div_in_.resize(n);
  div_out_.resize(n);
  sph::with_kernel(settings_.physics.kernel, settings_.h(), [&](const auto& kernel) {
    sph::velocity_divergence(kernel, active_grid(), ps, settings_.physics.rho0, u_star_,
                             u_after_, div_in_, div_out_, settings_.threads, wet());
  });
  std::vector<double> sums{0.0, 0.0, 0.0};
  for (std::size_t i = 0; i < n; ++i) {
    if (ps.kind[i] != Kind::Fluid || ghost(i) || sys_.role[i] != sph::PpeRole::Unknown) continue;
    sums[0] += div_in_[i] * div_in_[i];
    sums[1] += div_out_[i] * div_out_[i];
    sums[2] += 1;
  }
  if (dist_) dist_->sum(sums);
  if (sums[2] > 0) {
    info.ppe_divergence_in = dt * std::sqrt(sums[0] / sums[2]);
    info.ppe_divergence_out = dt * std::sqrt(sums[1] / sums[2]);
  }
}

StepInfo Isph::advance(SimState& st) {
  ParticleSet& ps = st.particles;
  const PhysicsSettings& ph = settings_.physics;
  const std::size_t n = ps.size();
  const double h = settings_.h(), rho0 = ph.rho0;
  const int threads = settings_.threads;
  const Vec3 g = ph.gravity;
  spatial::CellGrid& grid = active_grid();
  StepInfo info;
  const auto buffer = [&](std::size_t i) { return (ps.flags[i] & flag::kBuffer) != 0; };
  for (std::size_t i = 0; i < n; ++i)
    if (ps.kind[i] == Kind::Fluid && !ghost(i))
      info.max_speed = std::max(info.max_speed, ps.velocity[i].norm());
  if (dist_) info.max_speed = dist_->max(info.max_speed);
  eddy_viscosity(st);
  info.dt = time_step(st, info);
  const double dt = info.dt;
  guarded([&] {
    detail::check_time_step(settings_, st, info,
                            "max |u| = " + std::to_string(info.max_speed) + " m/s");
  });

  visc_acc_.assign(n, Vec3::Zero());
  force_.resize(n);  // pressure_gradient() writes every entry
  u_star_.resize(n);
  u_new_.resize(n);
  p_new_.resize(n);  // scatter_pressure() writes every entry
  wall_slot_.assign(detail::kWallSlots * n, detail::kNoSlot);
  wall_d2_.assign(detail::kWallSlots * n, std::numeric_limits<float>::infinity());
  const Kind* kind = ps.kind.data();
  const Vec3* u = ps.velocity.data();
  const double* m = ps.mass.data();
  const double eta2 = sph::eta2_of(h);
  const double visc = 0.5 * ph.laminar_factor * ph.nu;  // K nu / (rho_a + rho_b) times rho0
  // With the eddy viscosity a fluid pair's nu is nu + the mean of the two particles' nu_t; a
  // wall pair keeps the molecular nu (the strain beside a wall is the unresolved boundary
  // layer's, not the flow's breaking; docs/isph.md "Eddy viscosity").
  const bool eddy = settings_.isph.smagorinsky_cs > 0 && ph.laminar_factor > 0;
  const double visc_t = 0.5 * ph.laminar_factor;
  const double* nu_t = eddy ? nu_t_.data() : nullptr;
  // solver.ppe_negative_pressure = clamp with extrapolated walls: the walls beside a drop or a
  // jet hold no tension (clamp_negative_pressure); water_ from fill_, each fluid particle's sum
  // of its fluid neighbours' V W in the predictor's pass.
  const bool film_walls = settings_.isph.clamp_negative && settings_.isph.extrapolated_walls;

  sph::with_kernel(ph.kernel, h, [&](const auto& kernel) {
    const double R = kernel.support();
    // Predictor (eq. 22): the laminar term and, for the wall constraint, the nearest wall
    // particles of each fluid particle; with the air closure also the depth of fluid below
    // each surface particle along its (Marrone) normal and straight down (the sheet test
    // below), with the wall clamp each fluid particle's fill.
    const bool air = settings_.isph.surface_air;
    const Vec3 up = detail::up_direction(g);
    if (air) {
      depth_.assign(n, 0.0);
      depth_down_.assign(n, 0.0);
    }
    if (film_walls) fill_.assign(n, 0.0);
    spatial::for_each_neighbour(
        grid, std::span<const Vec3>(ps.position), R,
        [&](std::size_t a, std::size_t b, const Vec3& r_ab, double r2) {
          if (kind[a] != Kind::Fluid || !(r2 > 0)) return;
          if (kind[b] == Kind::Wall)
            detail::remember_wall(wall_slot_.data(), wall_d2_.data(), ps.normal.data(), a, b, r2);
          const double r = std::sqrt(r2);
          if (film_walls && kind[b] == Kind::Fluid) fill_[a] += m[b] / rho0 * kernel.W(r);
          if (air && kind[b] == Kind::Fluid && surface_[a]) {
            const double nn = normal_[a].norm();
            if (nn > 0) depth_[a] = std::max(depth_[a], r_ab.dot(normal_[a]) / nn);
            depth_down_[a] = std::max(depth_down_[a], r_ab.dot(up));
          }
          if (visc == 0 && !eddy) return;
          const Vec3 gw = (kernel.dW(r) / r) * r_ab;
          const double k =
              eddy && kind[b] == Kind::Fluid ? visc + visc_t * 0.5 * (nu_t[a] + nu_t[b]) : visc;
          visc_acc_[a] += (k * (m[b] / rho0) * (u[a] - u[b]).dot(r_ab) / (r2 + eta2)) * gw;
        },
        threads, wet(), spatial::Gather::OfWet);
    for (std::size_t i = 0; i < n; ++i)
      u_star_[i] = buffer(i)                ? u[i]
                   : kind[i] == Kind::Fluid ? Vec3(u[i] + dt * (g + visc_acc_[i]))
                                            : Vec3(u[i] + dt * g);
    if (dist_) dist_->refresh(u_star_);  // a ghost's viscous sum is partial
    water_.clear();  // empty: no wall clamp (clamp_negative_pressure)
    if (film_walls) {
      // Water, not a drop or a jet a particle thick (kWaterFill).
      water_.assign(n, 0);
      for (std::size_t i = 0; i < n; ++i)
        water_[i] = kind[i] == Kind::Fluid && fill_[i] >= kWaterFill;
      if (dist_) dist_->refresh(water_);
    }

    // Pressure Poisson equation (eq. 23), solved from the last pressure.
    sph::PpeParams pp{rho0, dt, g, settings_.isph.extrapolated_walls};
    sph::PpeConsistency lin;
    if (settings_.isph.hydrostatic_consistency) {
      lin.gradient = Vec3(rho0 * detail::hydrostatic_gravity(settings_));
      lin.dirichlet = p_dir_;
    } else if (has_buffer_)
      lin.dirichlet = p_dir_;
    if (air) {
      if (!(air_c0_ > 0)) air_c0_ = sph::lattice_diagonal(kernel, settings_.dr);
      // Only in a sheet: a surface particle with less fluid than solver.ppe_air_depth below it
      // along its normal and straight down (from the predictor's pass); the surface of deep
      // water keeps its Dirichlet row. Straight down too: at a wall the fluid's normal tilts
      // away from the wall (0.42 horizontal at the still tank's contact line), and the depth
      // along it ran into the wall within 2.7 dr.
      const double sheet = settings_.isph.air_depth * settings_.dr;
      air_.assign(n, 0);
      for (std::size_t i = 0; i < n; ++i)
        air_[i] = static_cast<std::uint8_t>(surface_[i] && kind[i] == Kind::Fluid && !buffer(i) &&
                                            depth_[i] < sheet && depth_down_[i] < sheet);
      lin.air = air_;
      lin.air_c0 = air_c0_;
      lin.air_dr = settings_.dr;
    }
    guarded([&] { solve_pressure(kernel, st, info, pp, lin); });
    if (has_buffer_)
      for (std::size_t i = 0; i < n; ++i)
        if (buffer(i)) p_new_[i] = ps.pressure[i];

    // Corrector (eq. 24 or its alternatives) for the fluid, and the pressure force on each
    // boundary particle for forces.csv (sph/isph_terms.hpp).
    grad_.resize(n);
    const sph::GradientForm form =
        settings_.isph.gradient == PressureGradient::Symmetric    ? sph::GradientForm::Symmetric
        : settings_.isph.gradient == PressureGradient::Difference ? sph::GradientForm::Difference
                                                                  : sph::GradientForm::Corrected;
    sph::pressure_gradient(kernel, grid, ps, rho0, p_new_, form, kgc_, grad_, force_, threads,
                           wet());
  });

  guarded([&] {
    for (std::size_t i = 0; i < n; ++i) {
      if (kind[i] != Kind::Fluid || buffer(i) || ghost(i)) {
        u_new_[i] = u[i];
        continue;
      }
      u_new_[i] = u_star_[i] - (dt / rho0) * grad_[i];
      // Eq. 25's force limit takes the predictor's acceleration (g and viscosity), not the
      // projection's: the pressure that removes a divergence scales as 1/dt, and so does its
      // dU/dt, so limiting dt by it feeds back (the paper-spacing dam break went from 1.8 to
      // 0.11 ms in 8 steps, to MPa pressures and a particle through a wall; docs/isph.md).
      const double acc = (u_star_[i] - u[i]).norm() / dt;
      info.max_accel = std::max(info.max_accel, acc);
      if (!u_new_[i].allFinite()) {
        std::ostringstream o;
        o << "step " << st.step << ", t = " << st.time << " s: fluid particle " << ps.id[i]
          << " at " << detail::position_text(ps.position[i])
          << " got a non-finite velocity (NaN/Inf in the pressure gradient)";
        throw GuardFailure(o.str(), st.step, ps.id[i]);
      }
    }
  });
  if (dist_) info.max_accel = dist_->max(info.max_accel);
  if (settings_.isph.divergence_report) projection_divergence(st, dt, info);
  body_force_ = detail::step_body_forces(ps, force_, num_bodies_, dist_);

  // Positions (eq. 16) and the guards, before anything is written.
  leaving_.clear();
  fix_.clear();
  guarded([&] {
    for (std::size_t i = 0; i < n; ++i) {
      if (kind[i] != Kind::Fluid || buffer(i) || ghost(i)) continue;  // a buffer moves rigidly
      Vec3 x = ps.position[i] + dt * u_new_[i];
      if (ph.shifting && !shift_.empty()) x += shift_[i];
      if (detail::settle_position(settings_, ps, wall_slot_.data() + detail::kWallSlots * i, i,
                                  x, u_new_[i], st.step, st.time, fix_, info.constrained))
        leaving_.push_back(i);
    }
  });

  // Commit.
  for (std::size_t i = 0; i < n; ++i) {
    ps.pressure[i] = p_new_[i];
    if (kind[i] != Kind::Fluid) continue;
    ps.position[i] += dt * u_new_[i];
    if (ph.shifting && !shift_.empty() && !buffer(i)) ps.position[i] += shift_[i];
    ps.velocity[i] = u_new_[i];
  }
  for (const auto& [i, x] : fix_) ps.position[i] = x;
  double left_mass = 0;
  for (std::size_t i : leaving_) left_mass += ps.mass[i];
  st.accel_prev = info.max_accel;
  if (dist_) {
    detail::finish_step_across(*dist_, st, info, leaving_, left_mass, dt, keep_);
    return info;
  }
  if (!leaving_.empty()) detail::delete_particles(ps, leaving_, keep_);
  detail::finish_step(st, info, leaving_.size(), left_mass, dt);
  return info;
}

}  // namespace sphworks::solver
