#pragma once
// Particle shifting (design §5 options; docs/wcsph.md "Particle shifting"), the Fickian form of
// Lind, Xu, Stansby & Rogers 2012 (J. Comput. Phys. 231, 1499) with its free-surface treatment:
//
//   grad C_a  = sum_b V_b (1 + R (W_ab / W(dr))^n) grad_a W_ab     (all neighbours: fluid, walls)
//   dr_a      = -D grad C_a,
//   D         = A h^2                  (Lind: A = 0.5, a displacement per step independent of dt)
//            or A h |u_a| dt            (Skillen et al. 2013; A typically 1..6, e.g. 2),
//
// R (W/W(dr))^n is Lind's anti-clumping term (Monaghan's tensile-correction form, R = 0.2,
// n = 4); R = 0 gives the plain concentration gradient. Only fluid particles shift; the output
// is zero for the others.
//
// Free surface. Near a free surface the truncated support makes grad C point into the fluid, so
// the plain shift pushes particles out of the fluid. For a fluid particle flagged as free
// surface (free_surface.hpp) the component along the surface normal n is removed:
//   dr_a <- (I - n n^T) dr_a,   n = -G_a/|G_a|,  G_a = sum_b V_b grad_a W_ab (R = 0),
// or n from the caller (e.g. a kernel-corrected normal, Marrone et al. 2010). Particles that are
// not flagged but have a flagged fluid neighbour within the kernel support ("near surface") get
// the same projection when |G_a| h >= near_gradient (default 0.005: under a flat still surface
// the truncated layers have |G| h >= 0.0084 for every kernel of docs/wcsph.md, the smallest being
// quartic alpha = 1.5's third layer, so all of them are treated; an untreated particle is pushed
// by at most A h (|G| h) < 0.0025 h per step under Lind's law). Where |G_a| is that small, n is
// dominated by disorder, and those particles shift freely.
// With R = 0 and n = -G/|G| the shift of a treated particle is parallel to n, so the projection
// removes all of it (the surface is then not shifted at all); with R > 0 or a caller normal the
// tangential part survives. Finally |dr_a| is capped at max_shift * dr (direction kept).
//
// Walls (wall_tangential = true). Kernel sums near a wall are complete only to a few per cent
// (docs/walls.md), so grad C there has a small systematic part across the wall, and a
// velocity-scaled shift integrates it: still water in a tank creeps into the half-spacing gap in
// front of the walls and its level falls by 1.2 dr within 1.5 s (docs/validation.md
// "Hydrostatic tank"). With the option, a fluid particle with wall or fictitious neighbours
// loses the part of its shift along n_w = sum_w W_aw n_w / |sum_w W_aw n_w| (the walls' normals,
// kernel-weighted; into the fluid): it shifts along the wall only, as a free-surface particle
// shifts along the surface.
//
// Gather (spatial::for_each_neighbour) then per-particle finishing: bit-identical for any
// thread count.
#include "sphworks/core/error.hpp"
#include "sphworks/core/particle_set.hpp"
#include "sphworks/spatial/cell_grid.hpp"
#include "sphworks/spatial/pair_loop.hpp"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace sphworks::sph {

enum class ShiftingLaw {
  Lind,     ///< D = A h^2
  Skillen,  ///< D = A h |u_a| dt
};

struct ShiftingParams {
  double dr = 0;                         ///< lattice spacing, m (required: W(dr) and the cap)
  ShiftingLaw law = ShiftingLaw::Lind;
  double A = 0.5;                        ///< Lind 0.5; Skillen's A is typically 1..6 (set it)
  double dt = 0;                         ///< time step, s (Skillen only)
  double tensile_R = 0.2;                ///< Lind's anti-clumping R (0: off)
  int tensile_n = 4;                     ///< its exponent
  double max_shift = 0.1;                ///< cap on |dr_a|, in units of dr (<= 0: no cap)
  double near_gradient = 0.005;          ///< near-surface projection when |G_a| h >= this
  bool wall_tangential = false;          ///< near walls, shift along the walls only
};

/// Scratch of shifting(): reused between calls (no allocation once the size is stable).
struct ShiftingWorkspace {
  std::vector<Vec3> grad_c;          ///< G_a (R = 0), for the normal
  std::vector<std::uint8_t> near;    ///< has a flagged fluid neighbour
  std::vector<Vec3> wall_normal;     ///< sum_w W_aw n_w (with wall_tangential only)
};

/// Shift of every particle into shift_out (size ps.size(); zero for non-fluid). surface_flags:
/// the free-surface flags of free_surface_flags() (size ps.size()), or empty for no free-surface
/// treatment. normals: optional unit normals pointing out of the fluid (size ps.size()) used
/// instead of -G/|G| for the treated particles; empty: -G/|G|. The grid must be built on
/// ps.position with a cell edge >= kernel.support(). wet_fluid: the grid's cells wet where they
/// hold a fluid particle, or null (the same results).
template <class K>
void shifting(const K& kernel, const spatial::CellGrid& grid, const ParticleSet& ps,
              const ShiftingParams& params, std::span<const std::uint8_t> surface_flags,
              std::span<const Vec3> normals, std::span<Vec3> shift_out, ShiftingWorkspace& ws,
              int threads = 0, const spatial::ActiveCells* wet_fluid = nullptr) {
  const std::size_t n = ps.size();
  if (!(params.dr > 0)) throw Error("shifting: ShiftingParams::dr must be positive");
  if (params.law == ShiftingLaw::Skillen && !(params.dt > 0))
    throw Error("shifting: the Skillen law needs ShiftingParams::dt > 0");
  if (shift_out.size() != n || (!surface_flags.empty() && surface_flags.size() != n) ||
      (!normals.empty() && normals.size() != n))
    throw Error("shifting: span sizes (shift " + std::to_string(shift_out.size()) + ", flags " +
                std::to_string(surface_flags.size()) + ", normals " +
                std::to_string(normals.size()) + ") do not match " + std::to_string(n) +
                " particles");
  ws.grad_c.resize(n);
  ws.near.resize(n);
  ws.wall_normal.resize(params.wall_tangential ? n : 0);
  Vec3* nw = params.wall_tangential ? ws.wall_normal.data() : nullptr;
  const Vec3* wall_n = ps.normal.data();
  const Kind* kind = ps.kind.data();
  const double* m = ps.mass.data();
  const double* rho = ps.density.data();
  const std::uint8_t* flag = surface_flags.empty() ? nullptr : surface_flags.data();
  Vec3* gp = shift_out.data();  // grad C with the tensile term, accumulated in place
  Vec3* g = ws.grad_c.data();
  std::uint8_t* near = ws.near.data();
  const bool tensile = params.tensile_R != 0;
  const double inv_wdr = 1.0 / kernel.W(params.dr);
  const long long N = static_cast<long long>(n);
#pragma omp parallel for schedule(static) num_threads(spatial::detail::thread_count(threads))
  for (long long i = 0; i < N; ++i) {
    gp[i] = Vec3::Zero();
    g[i] = Vec3::Zero();
    near[i] = 0;
    if (nw) nw[i] = Vec3::Zero();
  }
  spatial::for_each_neighbour(
      grid, std::span<const Vec3>(ps.position), kernel.support(),
      [&](std::size_t a, std::size_t b, const Vec3& r_ab, double r2) {
        if (kind[a] != Kind::Fluid || !(r2 > 0)) return;
        const double r = std::sqrt(r2);
        const Vec3 gw = ((m[b] / rho[b]) * kernel.dW(r) / r) * r_ab;
        g[a] += gw;
        if (tensile) {
          const double q = kernel.W(r) * inv_wdr;
          const double q2 = q * q;
          const double f = params.tensile_n == 4 ? q2 * q2 : std::pow(q, params.tensile_n);
          gp[a] += (1.0 + params.tensile_R * f) * gw;
        } else {
          gp[a] += gw;
        }
        if (flag && flag[b] && kind[b] == Kind::Fluid) near[a] = 1;
        if (nw && kind[b] != Kind::Fluid) nw[a] += kernel.W(r) * wall_n[b];
      },
      threads, wet_fluid, spatial::Gather::OfWet);
  const double h = kernel.h;
  const double cap = params.max_shift > 0 ? params.max_shift * params.dr : 0.0;
#pragma omp parallel for schedule(static) num_threads(spatial::detail::thread_count(threads))
  for (long long i = 0; i < N; ++i) {
    if (kind[i] != Kind::Fluid) {
      gp[i] = Vec3::Zero();
      continue;
    }
    const double D = params.law == ShiftingLaw::Lind
                         ? params.A * h * h
                         : params.A * h * ps.velocity[i].norm() * params.dt;
    Vec3 s = -D * gp[i];
    if (flag) {
      const double gn = g[i].norm();
      const bool treat = flag[i] || (near[i] && gn * h >= params.near_gradient);
      if (treat) {
        Vec3 nrm = Vec3::Zero();
        if (!normals.empty())
          nrm = normals[i];
        else if (gn > 0)
          nrm = -g[i] / gn;
        s -= s.dot(nrm) * nrm;
      }
    }
    if (nw) {
      const double len = nw[i].norm();
      if (len > 0) {
        const Vec3 nrm = nw[i] / len;
        s -= s.dot(nrm) * nrm;
      }
    }
    if (cap > 0) {
      const double len = s.norm();
      if (len > cap) s *= cap / len;
    }
    gp[i] = s;
  }
}

/// The same with a workspace allocated here.
template <class K>
void shifting(const K& kernel, const spatial::CellGrid& grid, const ParticleSet& ps,
              const ShiftingParams& params, std::span<const std::uint8_t> surface_flags,
              std::span<Vec3> shift_out, int threads = 0) {
  ShiftingWorkspace ws;
  shifting(kernel, grid, ps, params, surface_flags, std::span<const Vec3>(), shift_out, ws,
           threads);
}

}  // namespace sphworks::sph
