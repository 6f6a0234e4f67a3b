#pragma once
// Wall boundary of Adami, Hu & Adams 2012 (J. Comput. Phys. 231, 7057, eqs 22-27; design §5
// walls option; docs/wcsph.md "Adami wall boundary"). For each wall or fictitious particle w with
// fluid neighbours f (within the kernel support):
//
//   p_w   = [ sum_f p_f W_wf + (g - a_w) . sum_f rho_f r_wf W_wf ] / sum_f W_wf,  r_wf = x_w - x_f
//   rho_w = rho0 (1 + max(p_w, p_min)/B)^(1/gamma)          (inverse Tait, eos.hpp)
//   u_w   = 2 u_wall,w - sum_f u_f W_wf / sum_f W_wf        (no-slip velocity for the viscous term)
//
// or, free slip (params.free_slip), with ubar = sum_f u_f W_wf / sum_f W_wf and n_w the wall
// particle's unit normal into the fluid:
//
//   u_w   = ubar - 2 ((ubar - u_wall,w) . n_w) n_w
//
// the fluid's own tangential velocity (no shear across the wall: the viscous terms see none)
// with the normal part mirrored as in no slip (an approach to the wall is still damped by the
// artificial viscosity). For flows whose boundary layer is thinner than a particle spacing, a
// chute at prototype scale: a no-slip wall there makes a laminar boundary layer as thick as the
// artificial viscosity allows (docs/wcsph.md "Free-slip walls"). A wall particle without a
// normal keeps no slip.
//
// g is the gravity vector, a_w the wall particle's acceleration (zero for fixed walls; a span,
// so moving bodies can give each particle its own), u_wall,w the wall's own velocity
// (ps.velocity of the wall particle: zero for fixed walls). The (g - a_w) term makes p_w exact
// for a hydrostatic fluid: with p_f = p_s + rho_f (g . (x_f - x_s)) and constant rho_f, every
// pair gives p_f + rho_f (g . r_wf) = p(x_w) exactly, so the weighted mean is the hydrostatic
// pressure at the wall particle's own position.
//
// Pressure floor. The inverse Tait law exists for p > -B only. p_w below p_min = min_pressure_B
// * B (default -0.5 B, i.e. rho_w = 0.906 rho0 at gamma = 7) is clamped to p_min, in the output
// pressure as well as in the density, so p_w and rho_w stay on one Tait curve. Set
// min_pressure_B = 0 to forbid wall suction altogether (the dynamic-boundary habit).
//
// Walls without fluid neighbours: p = 0, rho = rho0, u = 0. Fluid entries are copied from ps.
// The pressure sum accumulates p_f + rho_f (g - a_w) . r_wf per pair (one scalar), so the pass
// needs no scratch. Gather (spatial::for_each_neighbour): bit-identical for any thread count.
#include "sphworks/core/error.hpp"
#include "sphworks/core/particle_set.hpp"
#include "sphworks/spatial/cell_grid.hpp"
#include "sphworks/spatial/pair_loop.hpp"
#include "sphworks/sph/eos.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <span>
#include <string>

namespace sphworks::sph {

struct AdamiParams {
  Tait eos{1000.0, 10.0};          ///< equation of state (rho0, c0, gamma)
  Vec3 gravity = Vec3(0, 0, -9.81);  ///< m/s^2
  double min_pressure_B = -0.5;    ///< pressure floor in units of B (must be > -1)
  bool free_slip = false;          ///< u_w mirrors only the normal part (needs ps.normal)
};

/// Extrapolated wall pressure, density and velocity into p_out, rho_out, u_out (size ps.size()
/// each; fluid entries copied from ps). wall_accel: per-particle wall acceleration a_w (size
/// ps.size()), or empty for fixed walls. The outputs must not alias ps.pressure, ps.density or
/// ps.velocity (u_wall is read from ps.velocity; the extrapolated velocity is for the viscous term
/// only and must not replace the wall's kinematic velocity). The grid must be built on
/// ps.position with a cell edge >= kernel.support(). wet_fluid: the grid's cells wet where they
/// hold a fluid particle, or null; with it only walls near the fluid are visited (the same
/// results).
template <class K>
void adami_boundary(const K& kernel, const spatial::CellGrid& grid, const ParticleSet& ps,
                    const AdamiParams& params, std::span<const Vec3> wall_accel,
                    std::span<double> p_out, std::span<double> rho_out, std::span<Vec3> u_out,
                    int threads = 0, const spatial::ActiveCells* wet_fluid = nullptr) {
  const std::size_t n = ps.size();
  if (p_out.size() != n || rho_out.size() != n || u_out.size() != n ||
      (!wall_accel.empty() && wall_accel.size() != n))
    throw Error("adami_boundary: span sizes (p " + std::to_string(p_out.size()) + ", rho " +
                std::to_string(rho_out.size()) + ", u " + std::to_string(u_out.size()) +
                ", accel " + std::to_string(wall_accel.size()) + ") do not match " +
                std::to_string(n) + " particles");
  if (n > 0 && (p_out.data() == ps.pressure.data() || rho_out.data() == ps.density.data() ||
                u_out.data() == ps.velocity.data()))
    throw Error("adami_boundary: the outputs must not alias the particle set's fields");
  if (!(params.min_pressure_B > -1.0))
    throw Error("adami_boundary: min_pressure_B must be > -1 (the inverse Tait law needs p > -B)");
  const Kind* kind = ps.kind.data();
  const double* pf = ps.pressure.data();
  const double* rho = ps.density.data();
  const Vec3* u = ps.velocity.data();
  const Vec3* acc = wall_accel.empty() ? nullptr : wall_accel.data();
  const Vec3* normal = params.free_slip && ps.normal.size() == n ? ps.normal.data() : nullptr;
  double* P = p_out.data();   // sum_f (p_f + rho_f (g - a_w) . r_wf) W_wf, then p_w
  double* S = rho_out.data(); // sum_f W_wf, then rho_w
  Vec3* U = u_out.data();     // sum_f u_f W_wf, then u_w
  const Vec3 g = params.gravity;
  const long long N = static_cast<long long>(n);
#pragma omp parallel for schedule(static) num_threads(spatial::detail::thread_count(threads))
  for (long long i = 0; i < N; ++i) {
    if (kind[i] == Kind::Fluid) {
      P[i] = pf[i];
      S[i] = rho[i];
      U[i] = u[i];
    } else {
      P[i] = 0.0;
      S[i] = 0.0;
      U[i] = Vec3::Zero();
    }
  }
  spatial::for_each_neighbour(
      grid, std::span<const Vec3>(ps.position), kernel.support(),
      [&](std::size_t w, std::size_t f, const Vec3& r_wf, double r2) {
        if (kind[w] == Kind::Fluid || kind[f] != Kind::Fluid) return;
        const double W = kernel.W(std::sqrt(r2));
        const Vec3 ga = acc ? Vec3(g - acc[w]) : g;
        P[w] += (pf[f] + rho[f] * ga.dot(r_wf)) * W;
        S[w] += W;
        U[w] += W * u[f];
      },
      threads, wet_fluid, spatial::Gather::FromWet);
  const Tait& eos = params.eos;
  const double p_min = params.min_pressure_B * eos.B();
#pragma omp parallel for schedule(static) num_threads(spatial::detail::thread_count(threads))
  for (long long i = 0; i < N; ++i) {
    if (kind[i] == Kind::Fluid) continue;
    const double sw = S[i];
    if (!(sw > 0)) {
      P[i] = 0.0;
      S[i] = eos.rho0;
      U[i] = Vec3::Zero();
      continue;
    }
    const double p = std::max(P[i] / sw, p_min);
    P[i] = p;
    S[i] = eos.density(p);
    const Vec3 mean = U[i] / sw;
    if (normal && normal[i].squaredNorm() > 0.25) {
      const Vec3& nw = normal[i];
      U[i] = mean - (2.0 * (mean - u[i]).dot(nw)) * nw;
    } else {
      U[i] = 2.0 * u[i] - mean;
    }
  }
}

}  // namespace sphworks::sph
