#pragma once
// Kernel-gradient correction of Bonet & Lok 1999 (Comput. Methods Appl. Mech. Engrg. 180, 97;
// design §5 options; docs/wcsph.md "Kernel-gradient correction"):
//
//   M_a = sum_b V_b grad_a W_ab (x) (x_b - x_a),   L_a = M_a^-1,   V_b = m_b / rho_b,
//
// summed over all neighbours (fluid and boundary) of each fluid particle a. The corrected
// gradient L_a grad_a W_ab reproduces the gradient of any linear field exactly:
//   sum_b V_b (f_b - f_a) L_a grad_a W_ab = L_a M_a grad f = grad f.
// For a radial kernel grad_a W_ab = (w'/r) r_ab and x_b - x_a = -r_ab, so
// M_a = sum_b V_b (-w'/r) r_ab r_ab^T is symmetric positive semi-definite; on an infinite lattice
// it is (1 - eps) I with eps the lattice's second-moment error (2.2e-3 for quartic alpha = 1.5,
// -2.0e-2 for cubic alpha = 1), so L is I/(1 - eps) there, not I.
//
// Ill-conditioned M (few or coplanar neighbours: a splash, a thin sheet) would amplify noise:
// L_a = I wherever the smallest eigenvalue of M_a is below min_eigenvalue (default 0.1; interior
// ~1, a flat free surface ~0.5, the corner of a still block 0.14..0.30 for the kernels of
// docs/wcsph.md), so 1/lambda_min, the largest amplification of L, stays <= 10. L = I for
// boundary particles.
//
// Momentum. L_a grad_a W_ab alone breaks the antisymmetry of the pair force; the symmetrised
// grad~_ab = (L_a + L_b)/2 grad_a W_ab satisfies grad~_ba = -grad~_ab, so the pair forces of
// CorrectedMomentumPass stay equal and opposite (linear momentum conserved; angular momentum is
// not, since grad~ is no longer parallel to r_ab).
#include "sphworks/core/error.hpp"
#include "sphworks/core/particle_set.hpp"
#include "sphworks/spatial/cell_grid.hpp"
#include "sphworks/spatial/pair_loop.hpp"
#include "sphworks/sph/wcsph_terms.hpp"

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include <cmath>
#include <cstddef>
#include <span>
#include <string>

namespace sphworks::sph {

using Mat3 = Eigen::Matrix3d;

struct CorrectionParams {
  double min_eigenvalue = 0.1;  ///< L = I where lambda_min(M) is below this (M is dimensionless)
};

/// The second half of kernel_correction(): `L` holds M_a for every fluid particle on entry
/// (marrone_surface_flags() computes the same M) and L_a on return, with the same fallbacks.
/// Returns the number of fluid particles that fell back to the identity.
inline std::size_t correction_from_moments(const ParticleSet& ps, std::span<Mat3> L,
                                           const CorrectionParams& params = {}) {
  const std::size_t n = ps.size();
  if (L.size() != n)
    throw Error("correction_from_moments: L has " + std::to_string(L.size()) + " entries for " +
                std::to_string(n) + " particles");
  const Kind* kind = ps.kind.data();
  std::size_t fallback = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (kind[i] != Kind::Fluid) {
      L[i].setIdentity();
      continue;
    }
    // M is symmetric up to round-off: symmetrise before the closed-form eigenvalues.
    const Mat3 M = 0.5 * (L[i] + L[i].transpose());
    Eigen::SelfAdjointEigenSolver<Mat3> es;
    es.computeDirect(M, Eigen::EigenvaluesOnly);
    const double lmin = es.eigenvalues()[0];
    if (!(lmin >= params.min_eigenvalue) || !M.allFinite()) {
      L[i].setIdentity();
      ++fallback;
    } else {
      L[i] = L[i].inverse().eval();
    }
  }
  return fallback;
}

/// L_a for every particle into L_out (size ps.size(); identity for non-fluid particles and where
/// M is ill-conditioned). Returns the number of fluid particles that fell back to the identity.
/// The grid must be built on ps.position with a cell edge >= kernel.support().
template <class K>
std::size_t kernel_correction(const K& kernel, const spatial::CellGrid& grid,
                              const ParticleSet& ps, std::span<Mat3> L_out,
                              const CorrectionParams& params = {}, int threads = 0) {
  const std::size_t n = ps.size();
  if (L_out.size() != n)
    throw Error("kernel_correction: L_out has " + std::to_string(L_out.size()) + " entries for " +
                std::to_string(n) + " particles");
  const Kind* kind = ps.kind.data();
  const double* m = ps.mass.data();
  const double* rho = ps.density.data();
  Mat3* L = L_out.data();
  const long long N = static_cast<long long>(n);
#pragma omp parallel for schedule(static) num_threads(spatial::detail::thread_count(threads))
  for (long long i = 0; i < N; ++i) L[i].setZero();
  spatial::for_each_neighbour(
      grid, std::span<const Vec3>(ps.position), kernel.support(),
      [&](std::size_t a, std::size_t b, const Vec3& r_ab, double r2) {
        if (kind[a] != Kind::Fluid) return;
        const Vec3 gw = (m[b] / rho[b]) * grad_W(kernel, r_ab, r2);
        L[a].noalias() -= gw * r_ab.transpose();  // grad W (x) (x_b - x_a), x_b - x_a = -r_ab
      },
      threads);
  return correction_from_moments(ps, L_out, params);
}

/// L_a grad_a W_ab: the corrected gradient (exact for linear fields; not antisymmetric).
inline Vec3 corrected_grad_W(const Mat3& L_a, const Vec3& gradW) { return L_a * gradW; }

/// (L_a + L_b)/2 grad_a W_ab: the symmetrised form for the momentum equation, antisymmetric
/// under a <-> b (grad_b W_ba = -grad_a W_ab), so pair forces stay equal and opposite.
inline Vec3 symmetric_corrected_grad_W(const Mat3& L_a, const Mat3& L_b, const Vec3& gradW) {
  return 0.5 * ((L_a + L_b) * gradW);
}

/// MomentumPass (wcsph_terms.hpp) with grad_a W_ab replaced by the symmetrised corrected
/// gradient: force[a] += F_ab, force[b] -= F_ab, F_ab = -m_a m_b bracket grad~_ab.
template <class Kernel>
struct CorrectedMomentumPass {
  Kernel kernel;
  MomentumParams params;
  std::span<const Vec3> velocity;
  std::span<const double> density;
  std::span<const double> pressure;
  std::span<const double> mass;
  std::span<const Mat3> L;  ///< from kernel_correction()
  std::span<Vec3> force;    ///< N, accumulated

  void operator()(std::size_t a, std::size_t b, const Vec3& r_ab, double r2) const {
    const double s = momentum_bracket(params, pressure[a], density[a], pressure[b], density[b],
                                      velocity[a] - velocity[b], r_ab, r2);
    const Vec3 F = (-(mass[a] * mass[b]) * s) *
                   symmetric_corrected_grad_W(L[a], L[b], grad_W(kernel, r_ab, r2));
    force[a] += F;
    force[b] -= F;
  }
};

}  // namespace sphworks::sph
