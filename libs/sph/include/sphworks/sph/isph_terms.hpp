#pragma once
// The pressure gradient of the ISPH corrector (design §5, eq. 24 and its alternatives;
// docs/isph.md "Corrector"), u_{n+1} = u* - (dt/rho0) G_a, for every fluid particle a, summed
// over all neighbours b (fluid, wall, fictitious), V_b = m_b/rho0:
//   symmetric   G_a = Sum_b V_b (p_a + p_b) grad_a W_ab          (eq. 24, the paper's)
//   difference  G_a = Sum_b V_b (p_b - p_a) grad_a W_ab
//   corrected   G_a = L_a Sum_b V_b (p_b - p_a) grad_a W_ab      (exact for a linear p)
// The symmetric form conserves momentum but carries 2 p_a Sum_b V_b grad_a W_ab, which is not
// zero where the support is not a full lattice (under the surface, beside the wall layer that
// sits dr/2 from the fluid): a spurious force that grows with the depth.
//
// Also the pressure force on each boundary particle w from its fluid neighbours f, minus the
// symmetric pair force on the fluid: F_w = -Sum_f V_w V_f (p_w + p_f) grad_w W_wf (forces.csv).
// Gather: bit-identical for any thread count.
#include "sphworks/core/error.hpp"
#include "sphworks/core/particle_set.hpp"
#include "sphworks/spatial/cell_grid.hpp"
#include "sphworks/spatial/pair_loop.hpp"

#include <Eigen/Core>

#include <cmath>
#include <span>

namespace sphworks::sph {

enum class GradientForm { Symmetric, Difference, Corrected };

/// grad_out[a] = G_a for fluid a (zero for the others); force_out[w] = F_w for boundary
/// particles (zero for fluid). L: per particle (Corrected only; kernel_correction()).
/// wet_fluid: the grid's cells wet where they hold a fluid particle, or null; with it the fluid
/// and the boundary particles are gathered apart (the fluid with all neighbours, the boundary
/// particles near the water with their fluid neighbours): the same sums, bit for bit.
template <class K>
void pressure_gradient(const K& kernel, const spatial::CellGrid& grid, const ParticleSet& ps,
                       double rho0, std::span<const double> p, GradientForm form,
                       std::span<const Eigen::Matrix3d> L, std::span<Vec3> grad_out,
                       std::span<Vec3> force_out, int threads = 0,
                       const spatial::ActiveCells* wet_fluid = nullptr) {
  const std::size_t n = ps.size();
  if (p.size() != n || grad_out.size() != n || force_out.size() != n ||
      (form == GradientForm::Corrected && L.size() != n))
    throw Error("pressure_gradient: the arrays need one entry per particle");
  const Kind* kind = ps.kind.data();
  const double* m = ps.mass.data();
  for (std::size_t i = 0; i < n; ++i) grad_out[i] = force_out[i] = Vec3::Zero();
  const auto pair = [&](std::size_t a, std::size_t b, const Vec3& r_ab, double r2) {
    if (!(r2 > 0)) return;
    const bool fa = kind[a] == Kind::Fluid;
    if (!fa && kind[b] != Kind::Fluid) return;
    const double r = std::sqrt(r2);
    const Vec3 gw = (kernel.dW(r) / r) * r_ab;
    const double Vb = m[b] / rho0;
    if (!fa) {
      force_out[a] -= ((m[a] / rho0) * Vb * (p[a] + p[b])) * gw;
      return;
    }
    const double s = form == GradientForm::Symmetric ? p[a] + p[b] : p[b] - p[a];
    grad_out[a] += (Vb * s) * gw;
  };
  const std::span<const Vec3> x(ps.position);
  if (!wet_fluid) {
    spatial::for_each_neighbour(grid, x, kernel.support(), pair, threads);
  } else {
    spatial::for_each_neighbour(grid, x, kernel.support(), pair, threads, wet_fluid,
                                spatial::Gather::OfWet);
    spatial::for_each_neighbour_of(
        grid, x, kernel.support(), [kind](std::size_t a) { return kind[a] != Kind::Fluid; },
        pair, threads, wet_fluid, spatial::Gather::FromWet);
  }
  if (form == GradientForm::Corrected)
    for (std::size_t i = 0; i < n; ++i)
      if (kind[i] == Kind::Fluid) grad_out[i] = L[i] * grad_out[i];
}

namespace detail {

// The pass of velocity_divergence: f(a, b, V_b grad_a W_ab) for every fluid particle a and each
// of its neighbours b; with wet_fluid (as pressure_gradient's) only the wet cells' rows, which
// hold every fluid particle.
template <class K, class F>
void fluid_pairs(const K& kernel, const spatial::CellGrid& grid, const ParticleSet& ps,
                 double rho0, int threads, const spatial::ActiveCells* wet_fluid, F&& f) {
  const Kind* kind = ps.kind.data();
  const double* m = ps.mass.data();
  const auto pair = [&](std::size_t a, std::size_t b, const Vec3& r_ab, double r2) {
    if (kind[a] != Kind::Fluid || !(r2 > 0)) return;
    const double r = std::sqrt(r2);
    f(a, b, ((m[b] / rho0) * (kernel.dW(r) / r)) * r_ab);
  };
  const std::span<const Vec3> x(ps.position);
  if (!wet_fluid)
    spatial::for_each_neighbour(grid, x, kernel.support(), pair, threads);
  else
    spatial::for_each_neighbour(grid, x, kernel.support(), pair, threads, wet_fluid,
                                spatial::Gather::OfWet);
}

}  // namespace detail

/// The SPH divergence of a velocity field, -Sum_b V_b u_ab . grad_a W_ab (V_b = m_b/rho0), for
/// fluid particles (zero for the others): the quantity the projection drives to zero.
template <class K>
void velocity_divergence(const K& kernel, const spatial::CellGrid& grid, const ParticleSet& ps,
                         double rho0, std::span<const Vec3> u, std::span<double> div_out,
                         int threads = 0, const spatial::ActiveCells* wet_fluid = nullptr) {
  const std::size_t n = ps.size();
  if (u.size() != n || div_out.size() != n)
    throw Error("velocity_divergence: the arrays need one entry per particle");
  for (std::size_t i = 0; i < n; ++i) div_out[i] = 0;
  detail::fluid_pairs(kernel, grid, ps, rho0, threads, wet_fluid,
                      [&](std::size_t a, std::size_t b, const Vec3& vgw) {
                        div_out[a] -= (u[a] - u[b]).dot(vgw);
                      });
}

/// The same for two fields in one pass (the projection's source field and its result,
/// docs/isph.md "ppe.csv").
template <class K>
void velocity_divergence(const K& kernel, const spatial::CellGrid& grid, const ParticleSet& ps,
                         double rho0, std::span<const Vec3> u1, std::span<const Vec3> u2,
                         std::span<double> d1, std::span<double> d2, int threads = 0,
                         const spatial::ActiveCells* wet_fluid = nullptr) {
  const std::size_t n = ps.size();
  if (u1.size() != n || u2.size() != n || d1.size() != n || d2.size() != n)
    throw Error("velocity_divergence: the arrays need one entry per particle");
  for (std::size_t i = 0; i < n; ++i) d1[i] = d2[i] = 0.0;
  detail::fluid_pairs(kernel, grid, ps, rho0, threads, wet_fluid,
                      [&](std::size_t a, std::size_t b, const Vec3& vgw) {
                        d1[a] -= (u1[a] - u1[b]).dot(vgw);
                        d2[a] -= (u2[a] - u2[b]).dot(vgw);
                      });
}

}  // namespace sphworks::sph
