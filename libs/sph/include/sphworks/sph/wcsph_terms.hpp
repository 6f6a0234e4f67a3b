#pragma once
// The pair terms of WCSPH (design §5, Lee et al. 2010 eqs 1-2 and 16 with the errata of §5;
// docs/wcsph.md): continuity, pressure gradient, laminar viscosity, Monaghan's artificial
// viscosity. Each is a small pure function of one pair, plus a pass functor that accumulates it
// for both particles of the pair in the symmetric loop of spatial/pair_loop.hpp
// (for_each_pair or for_each_pair_parallel: the functors write data of a and b only).
//
// Notation (design §5): r_ab = x_a - x_b (minimum image), u_ab = u_a - u_b,
// grad_a W_ab = w'(r) r_ab / r, eta^2 = 0.01 h^2.
//
//   continuity   drho_a/dt = sum_b m_b u_ab . grad_a W_ab
//   momentum     du_a/dt   = g - sum_b m_b (p_a/rho_a^2 + p_b/rho_b^2 + Pi_ab + PiAV_ab) grad_a W_ab
//   laminar      Pi_ab   = -(K nu/(rho_a+rho_b)) (u_ab . r_ab)/(r^2 + eta^2)
//                (the paper prints e_ab for r_ab; K = 4(d+2): 16 is the paper's 2-D value kept
//                by the `seed` preset, 20 the consistent 3-D one, which makes the sum tend to
//                nu lap u for a divergence-free field)
//   Monaghan AV  PiAV_ab = -alpha c0 mu_ab / rho_bar  if u_ab . r_ab < 0, else 0,
//                mu_ab = h (u_ab . r_ab)/(r^2 + eta^2), rho_bar = (rho_a + rho_b)/2
//                (c0, the reference sound speed, for c_bar: with gamma = 7 and |rho/rho0 - 1| of
//                1 % the local Tait sound speed differs by 3 %, not worth a pow per pair)
//
// Conservation. Every bracket above is symmetric in (a, b) and grad_b W_ba = -grad_a W_ab, so
// the pair exerts F_ab = -m_a m_b (...) grad_a W_ab on a and exactly -F_ab on b. The momentum
// pass therefore accumulates forces (m du/dt without gravity), computed once per pair and added
// with opposite signs: sum_a m_a du_a/dt - M g is zero up to the round-off of summing the
// per-particle totals, whatever the masses. F_ab is parallel to r_ab, so angular momentum is
// conserved too (up to the round-off of the cross products). The caller divides by m_a.
#include "sphworks/core/particle_set.hpp"

#include <cmath>
#include <cstddef>
#include <span>

namespace sphworks::sph {

/// eta^2 = 0.01 h^2 (design §5): keeps 1/(r^2 + eta^2) finite for coincident particles.
inline constexpr double eta2_of(double h) { return 0.01 * h * h; }

/// grad_a W_ab = w'(r) r_ab / r; zero for r = 0 (the gradient of a radial kernel vanishes there).
template <class Kernel>
inline Vec3 grad_W(const Kernel& k, const Vec3& r_ab, double r2) {
  if (!(r2 > 0)) return Vec3::Zero();
  const double r = std::sqrt(r2);
  return (k.dW(r) / r) * r_ab;
}

/// Continuity: u_ab . grad_a W_ab. drho_a/dt += m_b times it, drho_b/dt += m_a times it (the
/// b side: m_a u_ba . grad_b W_ba, the same dot product).
inline double continuity_pair(const Vec3& u_ab, const Vec3& gradW) { return u_ab.dot(gradW); }

/// Parameters of the momentum terms.
struct MomentumParams {
  double h = 0;             ///< smoothing length, m
  double nu = 0;            ///< kinematic viscosity, m^2/s (0: no laminar term)
  double visc_factor = 20;  ///< K of the laminar term: 20 (3-D consistent) or 16 (paper, `seed`)
  double alpha_av = 0;      ///< Monaghan's alpha (0: off)
  double c0 = 0;            ///< reference sound speed for the artificial viscosity, m/s
  double eta2() const { return eta2_of(h); }
};

/// Pressure bracket p_a/rho_a^2 + p_b/rho_b^2 (Pa m^6/kg^2).
inline double pressure_pair(double p_a, double rho_a, double p_b, double rho_b) {
  return p_a / (rho_a * rho_a) + p_b / (rho_b * rho_b);
}

/// Laminar Pi_ab (symmetric in a, b), given u_ab . r_ab and r^2.
inline double laminar_pair(const MomentumParams& mp, double rho_a, double rho_b, double ur,
                           double r2) {
  return -(mp.visc_factor * mp.nu / (rho_a + rho_b)) * ur / (r2 + mp.eta2());
}

/// Monaghan's PiAV_ab (symmetric in a, b): acts on approaching pairs only.
inline double artificial_pair(const MomentumParams& mp, double rho_a, double rho_b, double ur,
                              double r2) {
  if (!(ur < 0)) return 0.0;
  const double mu = mp.h * ur / (r2 + mp.eta2());
  return -mp.alpha_av * mp.c0 * mu / (0.5 * (rho_a + rho_b));
}

/// The whole momentum bracket of a pair: pressure + laminar + artificial viscosity, each term
/// included when its parameter is non-zero.
inline double momentum_bracket(const MomentumParams& mp, double p_a, double rho_a, double p_b,
                               double rho_b, const Vec3& u_ab, const Vec3& r_ab, double r2) {
  double s = pressure_pair(p_a, rho_a, p_b, rho_b);
  if (mp.nu != 0 || mp.alpha_av != 0) {
    const double ur = u_ab.dot(r_ab);
    if (mp.nu != 0) s += laminar_pair(mp, rho_a, rho_b, ur, r2);
    if (mp.alpha_av != 0) s += artificial_pair(mp, rho_a, rho_b, ur, r2);
  }
  return s;
}

/// Continuity pass: drho[a] += m_b u_ab.gradW, drho[b] += m_a u_ab.gradW. drho is zeroed by the
/// caller. For walls by continuity (design §5 dynamic boundary) the same pass applies.
template <class Kernel>
struct ContinuityPass {
  Kernel kernel;
  std::span<const Vec3> velocity;
  std::span<const double> mass;
  std::span<double> drho;  ///< kg/m^3/s, accumulated

  void operator()(std::size_t a, std::size_t b, const Vec3& r_ab, double r2) const {
    const double s = continuity_pair(velocity[a] - velocity[b], grad_W(kernel, r_ab, r2));
    drho[a] += mass[b] * s;
    drho[b] += mass[a] * s;
  }
};

/// Momentum pass: force[a] += F_ab, force[b] -= F_ab with F_ab = -m_a m_b bracket grad_a W_ab
/// (N; du_a/dt = force[a]/m_a + g). force is zeroed by the caller.
template <class Kernel>
struct MomentumPass {
  Kernel kernel;
  MomentumParams params;
  std::span<const Vec3> velocity;
  std::span<const double> density;
  std::span<const double> pressure;
  std::span<const double> mass;
  std::span<Vec3> force;  ///< N, accumulated

  void operator()(std::size_t a, std::size_t b, const Vec3& r_ab, double r2) const {
    const double s = momentum_bracket(params, pressure[a], density[a], pressure[b], density[b],
                                      velocity[a] - velocity[b], r_ab, r2);
    const Vec3 F = (-(mass[a] * mass[b]) * s) * grad_W(kernel, r_ab, r2);
    force[a] += F;
    force[b] -= F;
  }
};

}  // namespace sphworks::sph
