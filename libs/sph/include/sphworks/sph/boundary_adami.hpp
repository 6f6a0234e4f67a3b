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
// Curved walls (params.centripetal). The (g - a_w) term takes the fluid's acceleration normal to
// the wall to be the wall's: true for still water and flat walls, not for water moving along a
// curved wall, which accelerates towards the centre of curvature by kappa |u_t|^2 (a flip bucket:
// U^2/R = 2 g at 14 m/s on a 10 m radius), so the true pressure rises towards a concave wall by
// rho kappa |u_t|^2 per metre more than the extrapolation knows. With the term each pair uses
// the fluid's own acceleration along the wall's curvature,
//
//   a_wf = (v^T S_f v) n_w,   v = the tangential part of u_f - u_wall,w,
//   S_f = S_w + z S_w^2       (the parallel surface through the fluid particle, z = -n_w . r_wf
//                              its height over the wall particle's layer, to first order)
//
// S_w the wall's shape operator (dn = -S_w dx along the surface; 1/R along a cylinder's
// circumference for a concave wall, negative for a convex one), fitted per wall particle by
// least squares to the normals of its own layer's neighbours (|dx . n_w| < layer_tolerance,
// n_w . n_b > cos 30 degrees: an edge's other face is another surface), its principal
// curvatures clipped to +-1/support (a radius below the kernel's reach is not resolved; an
// edge's fill particles have no second direction and get S = 0). The sums ride on the
// pressure pass's own wall-wall pairs (the gather visits them anyway), so the term costs no
// pass of its own.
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

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <span>
#include <string>
#include <vector>

namespace sphworks::sph {

struct AdamiParams {
  Tait eos{1000.0, 10.0};          ///< equation of state (rho0, c0, gamma)
  Vec3 gravity = Vec3(0, 0, -9.81);  ///< m/s^2
  double min_pressure_B = -0.5;    ///< pressure floor in units of B (must be > -1)
  bool free_slip = false;          ///< u_w mirrors only the normal part (needs ps.normal)
  bool centripetal = false;        ///< curved walls: the fluid's kappa |u_t|^2 (needs ps.normal)
  double layer_tolerance = 0;      ///< m, same wall layer when |dx . n| is below (centripetal)
};

namespace detail {

/// An orthonormal tangent pair of the unit normal n (deterministic).
inline void tangent_basis(const Vec3& n, Vec3& t1, Vec3& t2) {
  const Vec3 e = std::abs(n.x()) < 0.9 ? Vec3(1, 0, 0) : Vec3(0, 1, 0);
  t1 = (e - e.dot(n) * n).normalized();
  t2 = n.cross(t1);
}

/// The 2x2 shape operator in the tangent basis T = (t1, t2) of a wall particle from the sums
/// A = sum dx dx^T and B = sum dn dx^T over its layer neighbours: S = -B2 A2^-1, symmetrised,
/// the principal curvatures clipped to +-kappa_max; zero where the neighbours span no plane.
inline Eigen::Matrix2d shape_operator(const Eigen::Matrix<double, 3, 2>& T,
                                      const Eigen::Matrix3d& A, const Eigen::Matrix3d& B,
                                      double kappa_max) {
  const Eigen::Matrix2d A2 = T.transpose() * A * T;
  const Eigen::Matrix2d B2 = T.transpose() * B * T;
  const double det = A2.determinant();
  // Both tangent directions sampled: det(A2) against the square of its trace (1/4 for an
  // isotropic ring of neighbours, 0 for a row of them).
  if (!(det > 0.02 * A2.trace() * A2.trace())) return Eigen::Matrix2d::Zero();
  Eigen::Matrix2d S = -B2 * A2.inverse();
  S = 0.5 * (S + S.transpose()).eval();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(S);
  const Eigen::Vector2d k = es.eigenvalues().cwiseMax(-kappa_max).cwiseMin(kappa_max);
  return es.eigenvectors() * k.asDiagonal() * es.eigenvectors().transpose();
}

}  // namespace detail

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
  const Vec3* normal =
      (params.free_slip || params.centripetal) && ps.normal.size() == n ? ps.normal.data() : nullptr;
  if (params.centripetal && (!normal || !(params.layer_tolerance > 0)))
    throw Error("adami_boundary: the centripetal term needs the walls' normals and a positive "
                "layer_tolerance");
  // Per particle: A = sum dx dx^T, B = sum dn dx^T (layer neighbours) and the moments
  // M0 = sum_f rho_f W (n . r_wf) u u^T, M1 = the same times the fluid's height z = -n . r_wf
  // (fluid neighbours, u relative to the wall) that the shape operator is applied to after the
  // pass. Kept between calls (the solver's thread only calls this; 36 doubles a particle while
  // the term is on).
  static thread_local std::vector<Eigen::Matrix3d> curv;
  const bool centripetal = params.centripetal;
  if (centripetal) curv.assign(4 * n, Eigen::Matrix3d::Zero());
  Eigen::Matrix3d* CA = centripetal ? curv.data() : nullptr;
  const double cos_face = std::cos(30.0 * 3.14159265358979323846 / 180.0);
  const double tol = params.layer_tolerance;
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
        if (kind[w] == Kind::Fluid) return;
        if (kind[f] != Kind::Fluid) {
          if (!centripetal) return;
          const Vec3& nw = normal[w];
          if (nw.dot(normal[f]) < cos_face || std::abs(r_wf.dot(nw)) > tol) return;
          const Vec3 dx = -r_wf;  // x_f - x_w
          CA[4 * w] += dx * dx.transpose();
          CA[4 * w + 1] += (normal[f] - nw) * dx.transpose();
          return;
        }
        const double W = kernel.W(std::sqrt(r2));
        const Vec3 ga = acc ? Vec3(g - acc[w]) : g;
        P[w] += (pf[f] + rho[f] * ga.dot(r_wf)) * W;
        S[w] += W;
        U[w] += W * u[f];
        if (centripetal) {
          const Vec3 du = u[f] - u[w];
          const double nr = normal[w].dot(r_wf);  // -(the fluid's height over the wall layer)
          const Eigen::Matrix3d m = (rho[f] * W * nr) * (du * du.transpose());
          CA[4 * w + 2] += m;
          CA[4 * w + 3] -= nr * m;
        }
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
    double psum = P[i];
    if (centripetal && normal[i].squaredNorm() > 0.25) {
      // -sum_f rho_f W (a_wf . r_wf), a_wf = (v^T S v) n: the tangential block of M against S.
      // The fluid particle's streamline at height z over the wall layer curves as the parallel
      // surface there, S (1 - z S)^-1 = S + z S^2 + ...: its first two terms.
      Vec3 t1, t2;
      detail::tangent_basis(normal[i], t1, t2);
      Eigen::Matrix<double, 3, 2> T;
      T << t1, t2;
      const Eigen::Matrix2d S2 =
          detail::shape_operator(T, CA[4 * i], CA[4 * i + 1], 1.0 / kernel.support());
      const Eigen::Matrix2d M0 = T.transpose() * CA[4 * i + 2] * T;
      const Eigen::Matrix2d M1 = T.transpose() * CA[4 * i + 3] * T;
      psum -= (S2.array() * M0.array()).sum() + ((S2 * S2).array() * M1.array()).sum();
    }
    const double p = std::max(psum / sw, p_min);
    P[i] = p;
    S[i] = eos.density(p);
    const Vec3 mean = U[i] / sw;
    if (params.free_slip && normal && normal[i].squaredNorm() > 0.25) {
      const Vec3& nw = normal[i];
      U[i] = mean - (2.0 * (mean - u[i]).dot(nw)) * nw;
    } else {
      U[i] = 2.0 * u[i] - mean;
    }
  }
}

}  // namespace sphworks::sph
