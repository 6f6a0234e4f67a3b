#pragma once
// Smagorinsky's eddy viscosity for the ISPH predictor (solver.turbulence = smagorinsky;
// docs/isph.md "Eddy viscosity"):
//
//   grad u_a = sum_b V_b (u_b - u_a) (x) grad_a W_ab,   S_a = (grad u_a + grad u_a^T) / 2,
//   nu_t,a   = (Cs dr)^2 |S_a|,  |S| = sqrt(2 S:S),
//
// over the fluid neighbours b of each fluid particle a, V_b = m_b / rho0 (the incompressible
// scheme's volumes). Wall neighbours are left out: their zero velocity at one spacing from the
// fluid would read the boundary layer that the spacing cannot resolve as strain (the solver's
// laminar term keeps them, with the molecular viscosity only). The same closure as the SPS model
// of Dalrymple & Rogers 2006, reduced to its eddy viscosity. Non-fluid particles get 0.
//
// Gather (spatial::for_each_neighbour): each particle's sum is accumulated by one thread in a
// fixed neighbour order, so the result is bit-identical for any thread count.
#include "sphworks/core/error.hpp"
#include "sphworks/core/particle_set.hpp"
#include "sphworks/spatial/active_cells.hpp"
#include "sphworks/spatial/cell_grid.hpp"
#include "sphworks/spatial/pair_loop.hpp"

#include <Eigen/Dense>

#include <cmath>
#include <cstddef>
#include <span>
#include <string>

namespace sphworks::sph {

/// nu_t (m^2/s) of every particle for the mixing length `length` = Cs dr (m); grad_u is
/// caller-owned scratch (one matrix per particle) that holds the velocity gradients afterwards.
/// The grid must be built on ps.position with a cell edge >= kernel.support().
template <class K>
void smagorinsky_viscosity(const K& kernel, const spatial::CellGrid& grid, const ParticleSet& ps,
                           double rho0, double length, std::span<double> nu_t,
                           std::span<Eigen::Matrix3d> grad_u, int threads = 0,
                           const spatial::ActiveCells* active = nullptr) {
  const std::size_t n = ps.size();
  if (nu_t.size() != n || grad_u.size() != n)
    throw Error("smagorinsky_viscosity: spans have " + std::to_string(nu_t.size()) + " and " +
                std::to_string(grad_u.size()) + " entries for " + std::to_string(n) +
                " particles");
  for (auto& g : grad_u) g.setZero();
  const Kind* kind = ps.kind.data();
  const Vec3* u = ps.velocity.data();
  const double* m = ps.mass.data();
  spatial::for_each_neighbour(
      grid, std::span<const Vec3>(ps.position), kernel.support(),
      [&](std::size_t a, std::size_t b, const Vec3& r_ab, double r2) {
        if (kind[a] != Kind::Fluid || kind[b] != Kind::Fluid || !(r2 > 0)) return;
        const double r = std::sqrt(r2);
        const Vec3 gw = (m[b] / rho0 * kernel.dW(r) / r) * r_ab;
        grad_u[a] += (u[b] - u[a]) * gw.transpose();
      },
      threads, active, spatial::Gather::OfWet);
  const double l2 = length * length;
  for (std::size_t i = 0; i < n; ++i) {
    if (kind[i] != Kind::Fluid) {
      nu_t[i] = 0;
      continue;
    }
    const Eigen::Matrix3d S = 0.5 * (grad_u[i] + grad_u[i].transpose());
    nu_t[i] = l2 * std::sqrt(2 * S.squaredNorm());
  }
}

}  // namespace sphworks::sph
