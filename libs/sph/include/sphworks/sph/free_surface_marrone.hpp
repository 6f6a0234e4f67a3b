#pragma once
// Free-surface detection of Marrone et al. 2010 (J. Comput. Phys. 229; design §5 ISPH option;
// docs/isph.md "Free surface"), in two stages:
//
// 1. lambda_a, the smallest eigenvalue of M_a = Sum_b V_b grad_a W_ab (x) (x_b - x_a) (the
//    matrix that kernel_correction() inverts), summed over every neighbour, fluid and
//    boundary: ~1 where the support is full, ~0.5 on a flat surface, -> 0 for an isolated
//    particle. lambda <= lambda_surface: surface; lambda > lambda_interior: interior.
// 2. The others are candidates: with the normal n_a = -L_a Sum_b V_b grad_a W_ab / |.| (towards
//    the void) and H = support/2 (h for the usual 2h kernels), a candidate is on the surface
//    when its scan region holds no fluid particle: the cone of half-angle 45 degrees about n
//    within sqrt(2) H, and the ball of radius H about x_a + H n beyond it.
//
// Why the scan looks at fluid only and stage 1 at everything: a wall that rises above the water
// fills part of a contact-line particle's support and sits inside its cone, yet the particle
// borders air and needs p = 0; a fluid particle beside a wall under water has a full support
// (lambda ~ 1 with the wall's particles) and is never a candidate. Integral measures (div r)
// cannot tell those apart next to a wall layer that sits dr/2 from the fluid lattice.
//
// Gather (spatial::for_each_neighbour): bit-identical for any thread count.
#include "sphworks/core/error.hpp"
#include "sphworks/core/particle_set.hpp"
#include "sphworks/spatial/cell_grid.hpp"
#include "sphworks/spatial/pair_loop.hpp"
#include "sphworks/sph/wcsph_terms.hpp"

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include <cmath>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace sphworks::sph {

struct MarroneParams {
  double lambda_surface = 0.2;   ///< at or below: surface without a scan
  double lambda_interior = 0.75; ///< above: interior without a scan
};

/// Flags (1 = free surface) of the fluid particles into flags_out; lambda_out and normal_out
/// (size ps.size(), zero for non-fluid) receive stage 1's eigenvalue and the unit normal.
/// moments_out (optional, size ps.size()): stage 1's matrix M_a = sum_b V_b grad_a W_ab (x)
/// (x_b - x_a) (zero for non-fluid), bit for bit the M of sph::kernel_correction, which then
/// needs no pass of its own (correction_from_moments). Returns the number flagged. The grid
/// must be built on ps.position. wet_fluid: the grid's cells wet where they hold a fluid
/// particle, or null (the same results: both stages act on fluid particles only).
template <class K>
std::size_t marrone_surface_flags(const K& kernel, const spatial::CellGrid& grid,
                                  const ParticleSet& ps, const MarroneParams& params,
                                  std::span<double> lambda_out, std::span<Vec3> normal_out,
                                  std::span<std::uint8_t> flags_out, int threads = 0,
                                  std::span<Eigen::Matrix3d> moments_out = {},
                                  const spatial::ActiveCells* wet_fluid = nullptr) {
  const std::size_t n = ps.size();
  if (lambda_out.size() != n || normal_out.size() != n || flags_out.size() != n ||
      (!moments_out.empty() && moments_out.size() != n))
    throw Error("marrone_surface_flags: the outputs need one entry per particle (" +
                std::to_string(n) + ")");
  const Kind* kind = ps.kind.data();
  const double* m = ps.mass.data();
  const double* rho = ps.density.data();
  const double R = kernel.support();
  std::vector<Eigen::Matrix3d> own;
  if (moments_out.empty()) own.assign(n, Eigen::Matrix3d::Zero());
  else std::fill(moments_out.begin(), moments_out.end(), Eigen::Matrix3d::Zero());
  const std::span<Eigen::Matrix3d> M =
      moments_out.empty() ? std::span<Eigen::Matrix3d>(own) : moments_out;
  std::vector<Vec3> s(n, Vec3::Zero());
  spatial::for_each_neighbour(
      grid, std::span<const Vec3>(ps.position), R,
      [&](std::size_t a, std::size_t b, const Vec3& r_ab, double r2) {
        if (kind[a] != Kind::Fluid) return;
        const Vec3 gw = (m[b] / rho[b]) * grad_W(kernel, r_ab, r2);
        M[a].noalias() -= gw * r_ab.transpose();
        s[a] += gw;
      },
      threads, wet_fluid, spatial::Gather::OfWet);
  // Stage 1.
  std::vector<std::uint8_t> candidate(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    flags_out[i] = 0;
    lambda_out[i] = 0;
    normal_out[i] = Vec3::Zero();
    if (kind[i] != Kind::Fluid) continue;
    const Eigen::Matrix3d Ms = 0.5 * (M[i] + M[i].transpose());
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
    es.computeDirect(Ms, Eigen::EigenvaluesOnly);
    const double lambda = es.eigenvalues()[0];
    lambda_out[i] = lambda;
    // The renormalised gradient of 1 where M is invertible, the plain one where it is not.
    Vec3 v = -s[i];
    if (lambda > 1e-6) v = -(M[i].inverse() * s[i]);
    const double vn = v.norm();
    if (vn > 0) normal_out[i] = v / vn;
    if (!(lambda > params.lambda_surface)) flags_out[i] = 1;
    else if (lambda <= params.lambda_interior && vn > 0) candidate[i] = 1;
  }
  // Stage 2: a fluid particle in the scan region keeps a candidate inside.
  const double H = 0.5 * R, H2 = H * H, far2 = 2 * H2;
  std::vector<std::uint8_t> blocked(n, 0);
  spatial::for_each_neighbour_of(
      grid, std::span<const Vec3>(ps.position), R,
      [&](std::size_t a) { return candidate[a] != 0; },
      [&](std::size_t a, std::size_t b, const Vec3& r_ab, double r2) {
        if (!candidate[a] || blocked[a] || kind[b] != Kind::Fluid) return;
        const Vec3 x_ba = -r_ab;
        const Vec3& nv = normal_out[a];
        if (r2 < far2) {
          // Inside the cone of 45 degrees: n . x_ba > |x_ba| cos 45.
          const double c = nv.dot(x_ba);
          if (c > 0 && 2 * c * c > r2) blocked[a] = 1;
        } else if ((x_ba - H * nv).squaredNorm() < H2) {
          blocked[a] = 1;
        }
      },
      threads, wet_fluid, spatial::Gather::OfWet);
  std::size_t count = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (candidate[i] && !blocked[i]) flags_out[i] = 1;
    count += flags_out[i];
  }
  return count;
}

}  // namespace sphworks::sph
