#pragma once
// delta-SPH density diffusion (design §5; docs/wcsph.md), added to the continuity rate:
//
//   drho_a/dt += 2 delta h c0 sum_b (m_b/rho_b) psi_ab (r_ab . grad_a W_ab)/(r^2 + eta^2)
//
//   Molteni & Colagrossi 2009:  psi_ab = rho_a - rho_b
//   Fourtakas et al. 2019:      psi_ab = (rho_a - rho_b) - (rho_a^H - rho_b^H)
//
// with rho^H the hydrostatic density at each particle's depth (eos.hpp hydrostatic_density,
// computed by the caller once per particle and step). Fluid-fluid pairs only: walls keep their
// density by continuity alone (the diffusion across a wall would leak fluid density into it).
//
// Sign: r_ab . grad_a W_ab = r w'(r) <= 0, so a denser than b loses density: it diffuses. In the
// continuum limit the sum is delta h c0 lap(rho) (Brookshaw's Laplacian: 2 sum_b V_b f_ab
// (r_ab . grad_a W)/r^2 -> lap f).
//
// Conservation: the b side receives (m_a/rho_a)(-psi_ab) times the same factor, so
// (m_a/rho_a) D_a + (m_b/rho_b) D_b = 0 for every pair: sum_a V_a drho_a/dt = 0 with
// V_a = m_a/rho_a, i.e. the term leaves sum_a m_a ln(rho_a) unchanged (d ln rho = drho/rho). It
// does not conserve sum_a rho_a or the total volume sum_a m_a/rho_a exactly (second order in the
// density differences); the mass m_a itself is never touched.
#include "sphworks/core/particle_set.hpp"
#include "sphworks/sph/wcsph_terms.hpp"

#include <cstddef>
#include <span>

namespace sphworks::sph {

struct DiffusionParams {
  double delta = 0.1;  ///< the delta-SPH coefficient (design §5: 0.1)
  double h = 0;        ///< smoothing length, m
  double c0 = 0;       ///< reference sound speed, m/s
  double eta2() const { return eta2_of(h); }
  double coefficient() const { return 2.0 * delta * h * c0; }
};

/// The pair factor 2 delta h c0 psi_ab (r_ab . grad_a W_ab)/(r^2 + eta^2): D_a += (m_b/rho_b)
/// times it, D_b -= (m_a/rho_a) times it.
inline double diffusion_pair(const DiffusionParams& dp, double psi_ab, const Vec3& r_ab,
                             const Vec3& gradW, double r2) {
  return dp.coefficient() * psi_ab * r_ab.dot(gradW) / (r2 + dp.eta2());
}

/// Diffusion pass for the symmetric pair loop. rho_h empty: Molteni-Colagrossi; otherwise
/// Fourtakas with rho_h the per-particle hydrostatic densities. kind empty: every particle is
/// fluid; otherwise pairs with a non-fluid particle are skipped. drho is accumulated (it may
/// already hold the continuity rate).
template <class Kernel>
struct DensityDiffusionPass {
  Kernel kernel;
  DiffusionParams params;
  std::span<const double> density;
  std::span<const double> mass;
  std::span<const double> rho_h;  ///< optional: hydrostatic densities (Fourtakas)
  std::span<const Kind> kind;     ///< optional: fluid-fluid pairs only
  std::span<double> drho;         ///< kg/m^3/s, accumulated

  void operator()(std::size_t a, std::size_t b, const Vec3& r_ab, double r2) const {
    if (!kind.empty() && (kind[a] != Kind::Fluid || kind[b] != Kind::Fluid)) return;
    double psi = density[a] - density[b];
    if (!rho_h.empty()) psi -= rho_h[a] - rho_h[b];
    const double f = diffusion_pair(params, psi, r_ab, grad_W(kernel, r_ab, r2), r2);
    drho[a] += (mass[b] / density[b]) * f;
    drho[b] -= (mass[a] / density[a]) * f;
  }
};

}  // namespace sphworks::sph
