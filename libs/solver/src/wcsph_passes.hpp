#pragma once
// The two pair passes of a WCSPH step (design §5; docs/wcsph.md), as batched functors for
// spatial::for_each_pair_parallel (docs/neighbours.md "Batched functors": all the pairs of a
// particle at once): each writes data of a and b only. Pairs of two boundary particles are
// skipped: fixed walls exchange nothing in the dynamic boundary. The terms are those of
// sph/wcsph_terms.hpp, with the divisions shared: one 1/(r2 + eta2) and one 1/(rho_a + rho_b)
// per pair; p/rho^2 and m/rho of b per fluid pair (no arrays of them: memory).
#include "sphworks/spatial/pair_loop.hpp"
#include "sphworks/sph/wcsph_terms.hpp"

#include "step_guards.hpp"

#include <Eigen/Core>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace sphworks::solver::detail {

using spatial::detail::PairHits;

/// Doubles between two threads' slots of a per-thread reduction (one 64-byte cache line).
inline constexpr std::size_t kThreadStride = 8;

/// The batched pair loop's first half (spatial::detail::SymmetricBatch): per pair the kernel
/// gradient factor F = dW(r)/r (grad_a W_ab = F r_ab; 0 at r = 0) and 1/(r^2 + eta2), in one
/// loop over contiguous arrays that the compiler runs in SIMD lanes. Their sqrt and
/// divisions are what bounds a pair loop that takes one pair at a time.
struct GradientFactors {
  double F[PairHits::kCapacity], inv[PairHits::kCapacity];

  template <class Kernel>
  GradientFactors(const Kernel& kernel, const PairHits& h, double eta2) {
    const Kernel k = kernel;
    const int n = h.n;
#pragma omp simd
    for (int i = 0; i < n; ++i) {
      const double r2 = h.r2[i];
      const double r = std::sqrt(r2);
      F[i] = r2 > 0 ? k.dW_lanes(r) / r : 0.0;
      inv[i] = 1.0 / (r2 + eta2);
    }
  }
};

/// Momentum: pressure bracket, laminar viscosity, artificial viscosity; force F_ab on a and
/// -F_ab on b (conservative), and per thread the largest h |u_ab.r_ab|/(r^2+eta^2) over its
/// pairs (the viscous part of U in eq. 25: only the maximum over all pairs is used, so no
/// array per particle). With kernel correction (L non-null) the pressure term uses the
/// symmetrised corrected gradient 0.5 (L_a + L_b) grad_a W_ab, still antisymmetric in (a, b).
template <class Kernel>
struct MomentumFunctor {
  Kernel kernel;
  sph::MomentumParams mp;
  const Kind* kind;
  const Vec3* u;
  const double* rho;
  const double* p;
  const double* m;
  const Eigen::Matrix3d* L;  // null: no correction
  Vec3* force;
  double* visc_max;  // kThreadStride doubles per OpenMP thread (no false sharing)
  // Per fluid particle, up to kWallSlots nearest wall-layer particles with distinct normals
  // (one per face near it: a floor, a side wall, a corner's three), index and squared distance,
  // for the wall constraint of advance(); written on the fluid side of fluid-wall pairs only.
  // Fluid particle f's slots are row row[f] (rows for fluid particles only).
  const Vec3* normal;
  const std::uint32_t* row;
  std::uint32_t* slot;
  float* slot_d2;

  void remember_wall(std::size_t f, std::size_t w, double r2) const {
    detail::remember_wall(slot, slot_d2, normal, row[f], w, r2);
  }

  /// The wall slots of a fluid-wall pair (any pair with a fluid particle may be passed).
  [[gnu::always_inline]] void walls(std::size_t a, std::size_t b, double r2) const {
    if (kind[a] == Kind::Fluid && kind[b] == Kind::Wall)
      remember_wall(a, b, r2);
    else if (kind[b] == Kind::Fluid && kind[a] == Kind::Wall)
      remember_wall(b, a, r2);
  }

  /// All the pairs of particle a at once (spatial::detail::SymmetricBatch).
  void symmetric_batch(std::size_t a, const PairHits& h) const {
    const GradientFactors g(kernel, h, mp.eta2());
    batch_terms(a, h, g);
  }

  /// Particle a's side of a batch: its state, and its sums kept in registers until the end (a
  /// store per pair would chain every pair to the previous one through memory).
  struct Own {
    bool fluid;
    Vec3 u;
    double rho, m;
    // p / rho^2, and with p clamped at 0 (fluid-boundary pairs): b's are computed per pair, as
    // cheap as arrays of them here.
    double p_rho2, p0_rho2;
    Vec3 force = Vec3::Zero();
    double visc = 0;
  };
  Own own(std::size_t a) const {
    const double r2 = rho[a] * rho[a];
    return {kind[a] == Kind::Fluid, u[a], rho[a], m[a], p[a] / r2, std::max(p[a], 0.0) / r2};
  }

  /// The force of one pair with a fluid particle and r > 0 (F_ab on a, -F_ab on b).
  /// Fluid-boundary pairs: a fluid particle in tension is not pulled into the wall (its
  /// pressure counts from 0 there; the wall's is >= 0 already); still antisymmetric in a, b.
  [[gnu::always_inline]] void pair(std::size_t a, Own& o, std::size_t b, const Vec3& r_ab,
                                   const Vec3& gw, double inv) const {
    const double ur = (o.u - u[b]).dot(r_ab);
    const bool mixed = kind[a] != kind[b];
    // sph::pressure_pair's two halves, a's taken from o.
    const double pres = mixed ? o.p0_rho2 + std::max(p[b], 0.0) / (rho[b] * rho[b])
                              : o.p_rho2 + p[b] / (rho[b] * rho[b]);
    double visc_term = 0;
    if (mp.nu != 0 || mp.alpha_av != 0) {
      const double urx = ur * inv / (o.rho + rho[b]);
      if (mp.nu != 0) visc_term -= (mp.visc_factor * mp.nu) * urx;
      if (mp.alpha_av != 0 && ur < 0) visc_term -= (2 * mp.alpha_av * mp.c0 * mp.h) * urx;
    }
    const double mm = o.m * m[b];
    Vec3 F;
    if (L) {
      const Vec3 gc = 0.5 * ((L[a] + L[b]) * gw);
      F = -(mm * pres) * gc - (mm * visc_term) * gw;
    } else {
      F = -(mm * (pres + visc_term)) * gw;
    }
    o.force += F;
    force[b] -= F;
    const double mu = mp.h * std::abs(ur) * inv;
    o.visc = std::max(o.visc, mu);
  }

  void finish(std::size_t a, const Own& o) const {
    force[a] += o.force;
    double& vm = visc_max[kThreadStride * static_cast<std::size_t>(omp_get_thread_num())];
    vm = std::max(vm, o.visc);
  }

  /// The forces of the batch's pairs that have a fluid particle, pair by pair in the loop's
  /// order, and the wall slots.
  void batch_terms(std::size_t a, const PairHits& h, const GradientFactors& g) const {
    Own o = own(a);
    for (int i = 0; i < h.n; ++i) {
      const std::size_t b = h.b[i];
      if (!o.fluid && kind[b] != Kind::Fluid) continue;
      walls(a, b, h.r2[i]);
      if (!(h.r2[i] > 0)) continue;
      const Vec3 r_ab(h.d0[i], h.d1[i], h.d2[i]);
      pair(a, o, b, r_ab, g.F[i] * r_ab, g.inv[i]);
    }
    finish(a, o);
  }
};

/// Continuity with the velocities `u` (symplectic: u_{n+1}; Verlet: u_n), plus delta-SPH on fluid-fluid pairs (rho_h null:
/// Molteni-Colagrossi; otherwise Fourtakas with the hydrostatic densities).
template <class Kernel>
struct ContinuityFunctor {
  Kernel kernel;
  const Kind* kind;
  const Vec3* u;
  const double* rho;
  const double* m;
  bool diffusion;
  double diff_coef;  // 2 delta h c0
  double eta2;
  const double* rho_h;
  double* drho;

  /// All the pairs of particle a at once (spatial::detail::SymmetricBatch).
  void symmetric_batch(std::size_t a, const PairHits& h) const {
    const GradientFactors g(kernel, h, eta2);
    batch_terms(a, h, g);
  }

  /// Particle a's side of a batch: its state, and its rate kept in a register until the end.
  struct Own {
    bool fluid;
    Vec3 u;
    double m, rho, vol, rho_h;  // vol = m / rho (b's computed per fluid pair, not stored)
    double drho = 0;
  };
  Own own(std::size_t a) const {
    return {kind[a] == Kind::Fluid, u[a], m[a], rho[a], m[a] / rho[a], rho_h ? rho_h[a] : 0.0};
  }

  /// The density rates of one pair with a fluid particle and r > 0; delta-SPH on fluid-fluid
  /// pairs.
  [[gnu::always_inline]] void pair(Own& o, std::size_t b, const Vec3& r_ab, const Vec3& gw,
                                   double inv) const {
    const double s = (o.u - u[b]).dot(gw);
    double db = o.m * s;
    o.drho += m[b] * s;
    if (diffusion && o.fluid && kind[b] == Kind::Fluid) {
      double psi = o.rho - rho[b];
      if (rho_h) psi -= o.rho_h - rho_h[b];
      const double f = diff_coef * psi * r_ab.dot(gw) * inv;
      o.drho += (m[b] / rho[b]) * f;
      db -= o.vol * f;
    }
    drho[b] += db;
  }

  void finish(std::size_t a, const Own& o) const { drho[a] += o.drho; }

  /// The density rates of the batch's pairs that have a fluid particle, in the loop's order.
  void batch_terms(std::size_t a, const PairHits& h, const GradientFactors& g) const {
    Own o = own(a);
    for (int i = 0; i < h.n; ++i) {
      const std::size_t b = h.b[i];
      if (!(o.fluid || kind[b] == Kind::Fluid) || !(h.r2[i] > 0)) continue;
      const Vec3 r_ab(h.d0[i], h.d1[i], h.d2[i]);
      pair(o, b, r_ab, g.F[i] * r_ab, g.inv[i]);
    }
    finish(a, o);
  }
};

/// Verlet's single pass: the momentum terms and the continuity (with delta-SPH) of each pair,
/// both from the state at t_n, sharing r and grad W. The continuity part sees the velocities
/// of `con.u` (the particles' own: walls at rest), the viscous terms those of `mom.u`.
template <class Kernel>
struct MomentumContinuityFunctor {
  MomentumFunctor<Kernel> mom;
  ContinuityFunctor<Kernel> con;

  /// All the pairs of particle a at once (spatial::detail::SymmetricBatch): the factors once,
  /// then one loop over the pairs for both sums (each pair's b, r and grad W loaded once; each
  /// sum in the order of its own pass, so the same bits as the two loops).
  void symmetric_batch(std::size_t a, const PairHits& h) const {
    const GradientFactors g(mom.kernel, h, con.eta2);
    auto om = mom.own(a);
    auto oc = con.own(a);
    for (int i = 0; i < h.n; ++i) {
      const std::size_t b = h.b[i];
      if (!om.fluid && mom.kind[b] != Kind::Fluid) continue;
      mom.walls(a, b, h.r2[i]);
      if (!(h.r2[i] > 0)) continue;
      const Vec3 r_ab(h.d0[i], h.d1[i], h.d2[i]);
      const Vec3 gw = g.F[i] * r_ab;
      mom.pair(a, om, b, r_ab, gw, g.inv[i]);
      con.pair(oc, b, r_ab, gw, g.inv[i]);
    }
    mom.finish(a, om);
    con.finish(a, oc);
  }
};

}  // namespace sphworks::solver::detail
