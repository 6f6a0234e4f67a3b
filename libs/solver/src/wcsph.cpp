// The WCSPH step: prepare (sort, EOS, options) and advance (two pair passes, symplectic order).
#include "sphworks/solver/wcsph.hpp"

#include "sphworks/core/log.hpp"
#include "sphworks/spatial/pair_loop.hpp"
#include "sphworks/sph/boundary_adami.hpp"
#include "sphworks/sph/eos.hpp"
#include "sphworks/sph/free_surface.hpp"
#include "sphworks/sph/kernel_correction.hpp"
#include "sphworks/sph/kernels.hpp"
#include "sphworks/sph/shepard.hpp"
#include "sphworks/sph/shifting.hpp"

#include "sphworks/solver/body_forces.hpp"

#include "scheme_common.hpp"
#include "rank_sums.hpp"
#include "wcsph_passes.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace sphworks::solver {

using detail::gather;
using detail::grid_box;
using detail::hydrostatic_gravity;
using detail::support_of;
using detail::up_direction;

Wcsph::Wcsph(const Settings& settings, const SimState& initial, Distribution* dist)
    : settings_(settings), dist_(dist),
      grid_(dist ? dist->global_box() : grid_box(settings, initial), support_of(settings), 2) {
  for (std::int32_t b : initial.particles.body) num_bodies_ = std::max(num_bodies_, b + 1);
  if (dist_) num_bodies_ = static_cast<int>(dist_->max(num_bodies_));
  const PhysicsSettings& ph = settings_.physics;
  laminar_factor_ = ph.laminar_factor;
  if (ph.laminar_calibration && ph.laminar_factor > 0)
    laminar_factor_ /= laminar_lattice_ratio(ph.kernel, ph.alpha, ph.laminar_factor);
}

Wcsph::~Wcsph() = default;

double Wcsph::support() const { return support_of(settings_); }

void Wcsph::initialise(SimState& st, Log& log) {
  ParticleSet& ps = st.particles;
  const PhysicsSettings& ph = settings_.physics;
  const Vec3 gh = hydrostatic_gravity(settings_);
  const double dr = settings_.dr, g = gh.norm();
  const Vec3 up = up_direction(gh);

  double top = -std::numeric_limits<double>::infinity(), bottom = -top, umax = 0;
  std::int64_t nfluid = 0;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    if (ps.kind[i] != Kind::Fluid) continue;
    ++nfluid;
    const double e = up.dot(ps.position[i]);
    top = std::max(top, e);
    bottom = std::min(bottom, e);
    umax = std::max(umax, ps.velocity[i].norm());
  }
  if (dist_) {
    dist_->agree([&] { detail::check_fluid_inside(settings_, ps, false); });
    top = dist_->max(top);
    bottom = dist_->min(bottom);
    umax = dist_->max(umax);
    nfluid = dist_->sum(nfluid);
    if (nfluid == 0) throw InputError("sph-solve: the fluid set is empty: nothing to simulate");
  } else {
    detail::check_fluid_inside(settings_, ps);
  }
  const double level = ph.has_hydrostatic_level ? ph.hydrostatic_level : top + 0.5 * dr;
  st.hydrostatic_level = level;

  st.c0 = ph.c0;
  if (!(st.c0 > 0)) {
    const double depth = level - bottom;
    st.c0 = ph.sound_speed_factor * std::max(std::sqrt(g * std::max(depth, 0.0)), umax);
    if (!(st.c0 > 0))
      throw InputError("sph-solve: solver.c0 = 0 (automatic) needs gravity or an initial "
                       "velocity to scale from; set solver.c0 in the case file");
    log.info("c0 = ", st.c0, " m/s (", ph.sound_speed_factor, " x max(sqrt(g H), max|u0|), H = ",
             depth, " m)");
  }
  const sph::Tait eos{ph.rho0, st.c0, ph.gamma};

  // Wet boundary particles (a fluid particle within the kernel support) start hydrostatic
  // like the fluid; dry ones at rho0 (zero pressure), so that a dry floor does not push.
  if (dist_) {
    dist_->exchange(st);
  } else {
    drho_.resize(ps.size());  // the permute's scratch (ParticleSet::permute)
    spatial::sort_particles(grid_, ps, true, drho_);
  }
  std::vector<std::uint8_t> wet(ps.size(), 0);
  spatial::for_each_neighbour(
      active_grid(), ps.position, support(),
      [&](std::size_t a, std::size_t b, const Vec3&, double) {
        if (ps.kind[a] != Kind::Fluid && ps.kind[b] == Kind::Fluid) wet[a] = 1;
      },
      settings_.threads);
  std::int64_t nwet = 0, nall = 0;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    nall += !ghost(i);
    const double depth = level - up.dot(ps.position[i]);
    double vol = ps.volume[i];
    if (!(vol > 0)) vol = dr * dr * dr;
    double rho = ph.rho0;
    if (ps.kind[i] == Kind::Fluid) {
      rho = sph::hydrostatic_density(eos, g, depth);
    } else {
      ps.velocity[i] = Vec3::Zero();
      if (wet[i]) {
        rho = sph::hydrostatic_density(eos, g, std::max(depth, 0.0));
        nwet += !ghost(i);
      }
    }
    ps.density[i] = rho;
    ps.mass[i] = rho * vol;
    ps.volume[i] = vol;
  }
  if (laminar_factor_ != ph.laminar_factor)
    log.info("laminar factor K = ", ph.laminar_factor, " calibrated to ", laminar_factor_,
             " (the term is exact for a quadratic velocity on the initial lattice)");
  if (dist_) {
    nwet = dist_->sum(nwet);
    nall = dist_->sum(nall);
    // The next prepare() exchanges again: the storage holds owned particles between steps.
    std::vector<std::size_t> keep;
    dist_->drop_ghosts(st, {}, keep);
  }
  log.info("initial state: hydrostatic below z = ", level, " m (", nfluid, " fluid, ", nwet,
           " wet boundary particles of ", nall - nfluid, ")");
}

void Wcsph::prepare(SimState& st) {
  ParticleSet& ps = st.particles;
  const PhysicsSettings& ph = settings_.physics;
  spatial::CellGrid& grid = active_grid();
  if (dist_) {
    // Migration, ghosts, canonical order; the Verlet arrays travel with their particles (or
    // are dropped on every rank).
    dist_->exchange(st);
  } else {
    // drho_ is free until advance() fills it: the sort's scratch (no buffer of its own).
    drho_.resize(ps.size());
    detail::sort_or_fail(grid_, ps, st.step, drho_);
    const std::size_t n = ps.size();
    if (st.density_prev.size() == n && st.velocity_prev.size() == n) {
      // drho_ and force_ are free until advance() fills them: no extra buffer per particle.
      gather(st.density_prev, grid_.order(), drho_);
      gather(st.velocity_prev, grid_.order(), force_);
    } else {
      st.density_prev.clear();
      st.velocity_prev.clear();
    }
  }
  const std::size_t n = ps.size();
  if (settings_.skip_dry_cells)
    wet_cells_.build(grid, [&](std::size_t i) { return ps.kind[i] == Kind::Fluid; });
  sph::with_kernel(ph.kernel, settings_.h(), [&](const auto& kernel) {
    if (ph.shepard_every > 0 && st.step > 0 && st.step % ph.shepard_every == 0) {
      scratch_.resize(n);
      scratch2_.resize(n);
      sph::shepard_density(kernel, grid, ps, scratch_, scratch2_, settings_.threads);
      for (std::size_t i = 0; i < n; ++i)
        if (ps.kind[i] == Kind::Fluid) ps.density[i] = scratch_[i];
      if (dist_) dist_->refresh(ps.density);
      ++st.counters.shepard;
      // Verlet's t_{n-1} density is not filtered: the next step is an Euler step.
      st.density_prev.clear();
      st.velocity_prev.clear();
    }
    equation_of_state(st);
    if (ph.boundary == Boundary::Adami) {
      // Wall pressure and density extrapolated from the fluid, and the no-slip (or free-slip)
      // velocity that the viscous terms see (the walls' own velocity stays zero for continuity).
      sph::AdamiParams ap;
      ap.eos = sph::Tait{ph.rho0, st.c0, ph.gamma};
      ap.gravity = ph.gravity;
      ap.free_slip = ph.free_slip;
      ap.centripetal = ph.wall_centripetal;
      ap.layer_tolerance = 0.5 * settings_.dr;
      scratch_.resize(n);
      scratch2_.resize(n);
      u_visc_.resize(n);
      sph::adami_boundary(kernel, grid, ps, ap, {}, scratch_, scratch2_, u_visc_,
                          settings_.threads, wet());
      for (std::size_t i = 0; i < n; ++i) {
        if (ps.kind[i] == Kind::Fluid) {
          u_visc_[i] = ps.velocity[i];
          continue;
        }
        // No tension across a wall: a negative extrapolated pressure (fluid in tension near
        // the wall, or a wall above the fluid through the g.r term) would pull fluid into it.
        if (scratch_[i] < 0) {
          ps.pressure[i] = 0;
          ps.density[i] = ph.rho0;
        } else {
          ps.pressure[i] = scratch_[i];
          ps.density[i] = scratch2_[i];
        }
      }
      if (dist_) {  // the ghost walls' extrapolated state, from their owners
        dist_->refresh(ps.pressure);
        dist_->refresh(ps.density);
        dist_->refresh(u_visc_);
      }
    }
    if (ph.kernel_correction) {
      kgc_.resize(n);
      sph::kernel_correction(kernel, grid, ps, kgc_, {}, settings_.threads);
      if (dist_) dist_->refresh(kgc_);
    }
    if (ph.shifting) {
      // Skillen et al. 2013 with Lind's free-surface treatment: D = A h |u| dt, with the dt of
      // the previous step (the coming one is not known before the forces); shift applied with
      // the position update of advance().
      div_.resize(n);
      surface_.resize(n);
      shift_.resize(n);
      sph::FreeSurfaceParams fp;
      fp.dr = settings_.dr;
      sph::free_surface_flags(kernel, grid, ps, fp, div_, surface_, settings_.threads, wet());
      if (dist_) {
        dist_->refresh(div_);
        dist_->refresh(surface_);
      }
      sph::ShiftingParams sp;
      sp.dr = settings_.dr;
      sp.law = sph::ShiftingLaw::Skillen;
      sp.A = ph.shifting_coefficient;
      sp.dt = st.dt > 0 ? st.dt : 0.4 * settings_.h() / st.c0;
      sp.wall_tangential = ph.shifting_along_walls;
      sph::shifting(kernel, grid, ps, sp, surface_, {}, shift_, shift_ws_, settings_.threads,
                    wet());
    }
  });
}

void Wcsph::equation_of_state(SimState& st) {
  ParticleSet& ps = st.particles;
  const sph::Tait eos{settings_.physics.rho0, st.c0, settings_.physics.gamma};
  const double floor = settings_.physics.pressure_floor;  // -inf: none
  const auto n = static_cast<std::ptrdiff_t>(ps.size());
#pragma omp parallel for schedule(static) num_threads(spatial::detail::thread_count(settings_.threads))
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    const double p = eos.pressure(ps.density[i]);
    ps.pressure[i] = ps.kind[i] == Kind::Fluid ? std::max(p, floor) : std::max(p, 0.0);
  }
}

double Wcsph::time_step(const SimState& st, StepInfo& info, double vmax) const {
  if (settings_.time.dt_fixed > 0) {
    info.dt_limit = "fixed";
    return settings_.time.dt_fixed;
  }
  const double h = settings_.h();
  const double U = st.c0 + vmax;
  double dt = 0.4 * h / U;
  info.dt_limit = "sound speed (0.4 h/U)";
  if (info.max_accel > 0) {
    const double dtf = 0.25 * std::sqrt(h / info.max_accel);
    if (dtf < dt) {
      dt = dtf;
      info.dt_limit = "acceleration (0.25 sqrt(h/F))";
    }
  }
  const double nu = settings_.physics.laminar_factor > 0 ? settings_.physics.nu : 0;
  if (nu > 0) {
    const double dtv = 0.125 * h * h / nu;
    if (dtv < dt) {
      dt = dtv;
      info.dt_limit = "viscosity (0.125 h^2/nu)";
    }
  }
  return settings_.time.cfl * dt;
}

StepInfo Wcsph::advance(SimState& st) {
  try {
    return advance_step(st);
  } catch (const GuardFailure&) {
    // Verlet forms u_{n+1} over u_{n-1} (below): after a failed guard the t_{n-1} state may
    // be half overwritten, so the checkpoint of t_n goes without it (a restart from it begins
    // with an Euler step, as at t = 0).
    st.velocity_prev.clear();
    st.density_prev.clear();
    throw;
  }
}

StepInfo Wcsph::advance_step(SimState& st) {
  ParticleSet& ps = st.particles;
  spatial::CellGrid& grid = active_grid();
  const PhysicsSettings& ph = settings_.physics;
  const std::size_t n = ps.size();
  const double h = settings_.h();
  StepInfo info;
  // Inflow buffer particles (solver/inflow.hpp) are fluid to their neighbours, but move
  // rigidly with their prescribed velocity and keep their prescribed density.
  const auto buffer = [&](std::size_t i) { return (ps.flags[i] & flag::kBuffer) != 0; };

  force_.assign(n, Vec3::Zero());
  visc_max_.assign(detail::kThreadStride * spatial::detail::thread_count(settings_.threads), 0.0);
  drho_.assign(n, 0.0);
  // The wall slots of fluid particles only (most particles of a case are often walls): row r
  // of fluid particle i is wall_row_[i].
  wall_row_.resize(n);
  std::uint32_t fluid_rows = 0;
  for (std::size_t i = 0; i < n; ++i) {
    wall_row_[i] = fluid_rows;
    if (ps.kind[i] == Kind::Fluid) ++fluid_rows;
  }
  wall_slot_.assign(detail::kWallSlots * std::size_t{fluid_rows}, detail::kNoSlot);
  wall_d2_.assign(detail::kWallSlots * std::size_t{fluid_rows}, std::numeric_limits<float>::infinity());

  sph::MomentumParams mp;
  mp.h = h;
  mp.nu = ph.laminar_factor > 0 ? ph.nu : 0;
  mp.visc_factor = laminar_factor_;
  mp.alpha_av = ph.artificial_viscosity;
  mp.c0 = st.c0;

  const bool fourtakas = ph.diffusion == Diffusion::Fourtakas;
  if (fourtakas) {
    const sph::Tait eos{ph.rho0, st.c0, ph.gamma};
    const Vec3 gh = hydrostatic_gravity(settings_);
    const Vec3 up = up_direction(gh);
    const double g = gh.norm();
    // Fluid particles only: delta-SPH acts on fluid-fluid pairs (a wall's entry is never read).
    rho_h_.resize(n);
    const auto ni = static_cast<std::ptrdiff_t>(n);
#pragma omp parallel for schedule(static) num_threads(spatial::detail::thread_count(settings_.threads))
    for (std::ptrdiff_t i = 0; i < ni; ++i)
      if (ps.kind[i] == Kind::Fluid)
        rho_h_[i] = sph::hydrostatic_density(eos, g, st.hydrostatic_level - up.dot(ps.position[i]));
  }

  // Verlet: one pass with the velocities at t_n; an Euler step every N steps and whenever the
  // t_{n-1} state is missing (t = 0, after a Shepard filter or a change of particle count).
  const bool verlet = settings_.time.scheme == TimeScheme::Verlet;
  const bool euler = !verlet || st.density_prev.size() != n || st.velocity_prev.size() != n ||
                     st.step % settings_.time.verlet_euler_every == 0;

  // u_{n+1} goes where a spent array was, not into one of its own (24 bytes a particle): the
  // symplectic order writes it over the forces (the body forces summed, the accelerations
  // taken), Verlet over u_{n-1} (its position update still needs a_n; the commit swaps it
  // with u_n, which becomes the next step's u_{n-1}).
  if (verlet && st.velocity_prev.size() != n) st.velocity_prev.resize(n);
  std::vector<Vec3>& u_new = verlet ? st.velocity_prev : force_;
  sph::with_kernel(ph.kernel, h, [&](const auto& kernel) {
    using K = std::decay_t<decltype(kernel)>;
    const double R = kernel.support();
    detail::MomentumFunctor<K> mom{
        kernel, mp, ps.kind.data(),
        ph.boundary == Boundary::Adami ? u_visc_.data() : ps.velocity.data(), ps.density.data(),
        ps.pressure.data(),
        ps.mass.data(), ph.kernel_correction ? kgc_.data() : nullptr, force_.data(), visc_max_.data(),
        ps.normal.data(), wall_row_.data(), wall_slot_.data(), wall_d2_.data()};
    detail::ContinuityFunctor<K> con{
        kernel, ps.kind.data(), verlet ? ps.velocity.data() : u_new.data(), ps.density.data(),
        ps.mass.data(), ph.diffusion != Diffusion::None, 2.0 * ph.delta * h * st.c0,
        sph::eta2_of(h), fourtakas ? rho_h_.data() : nullptr, drho_.data()};
    if (verlet) {
      detail::MomentumContinuityFunctor<K> both{mom, con};
      spatial::for_each_pair_parallel(grid, ps.position, R, both, settings_.threads, wet());
    } else {
      spatial::for_each_pair_parallel(grid, ps.position, R, mom, settings_.threads, wet());
    }

    // Accelerations at t_n and the time step (ghosts' sums are partial: their owners count).
    double vmax = 0;
    for (std::size_t t = 0; t < visc_max_.size(); t += detail::kThreadStride)
      vmax = std::max(vmax, visc_max_[t]);
    for (std::size_t i = 0; i < n; ++i) {
      if (ghost(i)) continue;
      if (ps.kind[i] != Kind::Fluid) continue;
      info.max_speed = std::max(info.max_speed, ps.velocity[i].norm());
      if (buffer(i)) continue;  // prescribed: its one-sided support's force is not applied
      const Vec3 a = force_[i] / ps.mass[i] + ph.gravity;
      info.max_accel = std::max(info.max_accel, a.norm());
    }
    if (dist_) {
      vmax = dist_->max(vmax);
      info.max_accel = dist_->max(info.max_accel);
      info.max_speed = dist_->max(info.max_speed);
    }
    info.dt = time_step(st, info, vmax);
    const double dt = info.dt;
    detail::check_time_step(settings_, st, info, "max |a| = " + std::to_string(info.max_accel) + " m/s^2");
    body_force_ = detail::step_body_forces(ps, force_, num_bodies_, dist_);

    // u_{n+1} for the fluid; boundary particles keep theirs (zero).
    guarded([&] {
      for (std::size_t i = 0; i < n; ++i) {
        if (ps.kind[i] != Kind::Fluid || ghost(i) || buffer(i)) {
          u_new[i] = ps.velocity[i];
          continue;
        }
        const Vec3 a = force_[i] / ps.mass[i] + ph.gravity;
        u_new[i] = euler ? Vec3(ps.velocity[i] + dt * a) : Vec3(st.velocity_prev[i] + (2 * dt) * a);
        if (!u_new[i].allFinite()) {
          std::ostringstream o;
          o << "step " << st.step << ", t = " << st.time << " s: fluid particle " << ps.id[i]
            << " at " << detail::position_text(ps.position[i])
            << " got a non-finite velocity (NaN/Inf in its forces)";
          throw GuardFailure(o.str(), st.step, ps.id[i]);
        }
      }
    });

    if (!verlet) {
      if (dist_) dist_->refresh(u_new);
      spatial::for_each_pair_parallel(grid, ps.position, R, con, settings_.threads, wet());
    }
  });

  // Check everything before writing anything.
  const double dt = info.dt;
  // The new density, and a fluid particle's displacement: symplectic dt u_{n+1}; Verlet
  // dt u_n + dt^2/2 a_n (Verlet's position update, DualSPHysics's too).
  // The dynamic boundary holds no tension: its density stays at or above rho0, as in
  // DualSPHysics's dynamic boundary. Its pressure is clamped at 0 below rho0 anyway; without
  // the floor the deficit kept growing wherever water ran past a wall and left it (the `seed`
  // run at the paper's spacing: a floor particle at -0.27 kg/m^3 at t = 3.63 s), and a wall
  // in deficit stays soft until continuity has filled it again.
  const bool dynamic_walls = ph.boundary == Boundary::Dynamic;
  const auto density_new = [&](std::size_t i) {
    if (buffer(i)) return ps.density[i];  // prescribed by the inflow zone
    const double rho =
        euler ? ps.density[i] + dt * drho_[i] : st.density_prev[i] + (2 * dt) * drho_[i];
    return dynamic_walls && ps.kind[i] != Kind::Fluid && rho < ph.rho0 ? ph.rho0 : rho;
  };
  const auto displacement = [&](std::size_t i) -> Vec3 {
    if (!verlet || buffer(i)) return dt * u_new[i];
    const Vec3 a = force_[i] / ps.mass[i] + ph.gravity;
    return dt * ps.velocity[i] + (0.5 * dt * dt) * a;
  };
  leaving_.clear();
  fix_.clear();
  guarded([&] {
    for (std::size_t i = 0; i < n; ++i) {
      if (ghost(i)) continue;
      const double rho = density_new(i);
      if (!(rho > 0) || !std::isfinite(rho)) {
        std::ostringstream o;
        o << "step " << st.step << ", t = " << st.time << " s: " << kind_name(ps.kind[i])
          << " particle " << ps.id[i] << " at " << detail::position_text(ps.position[i])
          << " got the density " << rho << " kg/m^3 (NaN, Inf or not positive)";
        throw GuardFailure(o.str(), st.step, ps.id[i]);
      }
      if (ps.kind[i] != Kind::Fluid || buffer(i)) continue;  // a buffer moves rigidly
      Vec3 x = ps.position[i] + displacement(i);
      if (ph.shifting && !shift_.empty()) x += shift_[i];
      if (detail::settle_position(settings_, ps, wall_slot_.data() + detail::kWallSlots * std::size_t{wall_row_[i]}, i, x,
                                  u_new[i], st.step, st.time, fix_, info.constrained))
        leaving_.push_back(i);
    }
  });

  // Commit.
  const auto ni = static_cast<std::ptrdiff_t>(n);
  if (verlet) {
    st.density_prev.resize(n);
    st.velocity_prev.resize(n);
  }
#pragma omp parallel for schedule(static) num_threads(spatial::detail::thread_count(settings_.threads))
  for (std::ptrdiff_t i = 0; i < ni; ++i) {
    const double rho = density_new(i);
    if (ps.kind[i] == Kind::Fluid) {
      const Vec3 dx = displacement(i);
      if (verlet) std::swap(ps.velocity[i], st.velocity_prev[i]);  // u_{n+1}, and u_n kept
      else ps.velocity[i] = u_new[i];
      ps.position[i] += dx;
      if (ph.shifting && !shift_.empty() && !buffer(i)) ps.position[i] += shift_[i];
    } else if (verlet) {
      st.velocity_prev[i] = ps.velocity[i];
    }
    if (verlet) st.density_prev[i] = ps.density[i];
    ps.density[i] = rho;
  }
  for (const auto& [i, x] : fix_) ps.position[i] = x;
  double left_mass = 0;
  for (std::size_t i : leaving_) left_mass += ps.mass[i];
  if (dist_) {
    detail::finish_step_across(*dist_, st, info, leaving_, left_mass, dt, keep_);
    return info;
  }
  if (!leaving_.empty()) {
    // Particles past an open face (found by the checks above): deleted now and counted; the
    // rest keep their order.
    detail::delete_particles(ps, leaving_, keep_, drho_);  // drho_ is spent: the scratch
    if (verlet) {  // drho_ and force_ are spent: their storage serves the gather
      gather(st.density_prev, keep_, drho_);
      gather(st.velocity_prev, keep_, force_);
    }
  }
  detail::finish_step(st, info, leaving_.size(), left_mass, dt);
  return info;
}

}  // namespace sphworks::solver
