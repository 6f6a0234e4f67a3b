#pragma once
// Probes of the solver (design §5b "Probes"; docs/probes.md): water height, pressure and
// velocity at fixed places, sampled every step from the particles as the solver holds them
// (sorted into a CellGrid). One implementation: sph-post plots the solver's CSV and never
// recomputes a probe.
//
//   height    the free-surface elevation above (x, y): scanning DOWN from z_max to z_min, the
//             highest z where the kernel-interpolated FLUID fraction crosses 0.5 coming from
//             above; z_min when dry (see probes.cpp for the exact definition and the reason).
//   pressure  Shepard interpolation of the fluid pressure at the sensor moved into the fluid by
//             `offset` along the face normal `normal` (unit, pointing into the fluid).
//   velocity  Shepard interpolation of the fluid velocity at a point.
//
// Definitions (V_b = m_b / rho_b, W the solver's kernel at the solver's h, sums over the
// particles within the kernel support of the point p, found with spatial::for_each_near):
//   fluid fraction     phi_f(p) = w(p) = sum_f V_f W(|p - x_f|) over fluid particles f only
//                      (walls and fictitious particles never count): ~1 inside water, ~0.5 on
//                      its free surface, 0 in air and in walls. Also the Shepard weight.
//   Shepard mean       <A>(p) = sum_f V_f A_f W / w(p); a point with w(p) < kDryWeight is dry
//                      and reads 0 (pressure and every velocity component).
//   height             scan z_k = z_min + k (z_max - z_min) / n, n = max(1, ceil((z_max -
//                      z_min) / (dr/4))), at (x, y, z_k), from k = n down; the reading is
//                      z_max when phi_f(z_n) >= 0.5, otherwise the linear interpolation of
//                      phi_f = 0.5 between the highest z_k with phi_f(z_k) >= 0.5 and z_{k+1},
//                      and z_min when phi_f(z_k) < 0.5 at every k (dry).
#include "sphworks/core/particle_set.hpp"
#include "sphworks/spatial/cell_grid.hpp"
#include "sphworks/sph/kernels.hpp"

#include <functional>
#include <string>
#include <vector>

namespace sphworks::solver {

enum class ProbeType { Height, Pressure, Velocity };

struct ProbeSpec {
  std::string name;          ///< CSV column prefix, e.g. "H2", "P1"
  ProbeType type = ProbeType::Pressure;
  Vec3 position = Vec3::Zero();  ///< height: (x, y, z_min); others: the sensor point, m
  Vec3 normal = Vec3::Zero();    ///< pressure: unit normal of the face into the fluid
  double offset = 0;             ///< pressure: distance the sensor is moved along normal, m
  double z_max = 0;              ///< height: top of the vertical scan, m
};

/// The level of the fluid fraction phi_f that defines the free surface (design §5b).
inline constexpr double kSurfaceFraction = 0.5;
/// A pressure or velocity sensor whose fluid weight sum_f V_f W is below this is dry and reads
/// 0. The interior lattice value of the weight is 1 within 3.4 % for every kernel and
/// alpha >= 1 (docs/kernels.md), so this is 10 % of a full support of fluid.
inline constexpr double kDryWeight = 0.1;
/// Height scan: the step is at most dr / kHeightStepsPerDr.
inline constexpr int kHeightStepsPerDr = 4;

/// The fluid fraction phi_f(p) = sum_f V_f W(|p - x_f|), V_f = m_f / rho_f, over the fluid
/// particles within the support of p (walls and fictitious particles never count); equal to
/// fluid_sample(...).weight to round-off. `ps` sorted in the order of `grid`, grid's edge >= the
/// kernel support (else sphworks::Error).
double fluid_fraction(const ParticleSet& ps, const spatial::CellGrid& grid,
                      sph::KernelName kernel, double h, const Vec3& p);

/// Shepard interpolation of the fluid at a point (fluid particles only).
struct FluidSample {
  double weight = 0;              ///< w(p) = sum_f V_f W(|p - x_f|)
  double pressure = 0;            ///< sum_f V_f p_f W / w, Pa; 0 when dry
  Vec3 velocity = Vec3::Zero();   ///< sum_f V_f u_f W / w, m/s; 0 when dry
  bool wet() const { return weight >= kDryWeight; }
};
FluidSample fluid_sample(const ParticleSet& ps, const spatial::CellGrid& grid,
                         sph::KernelName kernel, double h, const Vec3& p);

/// The height reading at (x, y) scanning [z_min, z_max] (the definition above), m.
/// Throws sphworks::Error when dr <= 0 or z_max < z_min.
double probe_height(const ParticleSet& ps, const spatial::CellGrid& grid, sph::KernelName kernel,
                    double h, double dr, double x, double y, double z_min, double z_max);

/// Samples a fixed list of probes. Thread-safe for concurrent const use.
class ProbeSampler {
 public:
  /// kernel and h: the solver's; dr: the lattice spacing (scan step and fraction scale).
  /// Throws sphworks::Error for h <= 0 or dr <= 0 (or not finite), an empty name, a height
  /// probe with z_max < z_min, or a pressure probe with a nonzero offset whose normal is not a
  /// unit vector (|n| off 1 by more than 1e-6).
  ProbeSampler(std::vector<ProbeSpec> probes, sph::KernelName kernel, double h, double dr);

  const std::vector<ProbeSpec>& probes() const { return probes_; }
  /// CSV column names with units, in sample() order: "H2 [m]", "P1 [Pa]", "V1_x [m/s]", ...
  std::vector<std::string> columns() const;
  /// One value per column. `ps` must be stored in the order of `grid` (grid.build then
  /// ps.permute(grid.order())); grid's edge >= the kernel support.
  std::vector<double> sample(const ParticleSet& ps, const spatial::CellGrid& grid) const;

  /// Across MPI ranks (docs/parallel.md "Probes"): each rank evaluates the points it owns
  /// (`owns`) and leaves 0 for the others; the element-wise sum of every rank's partial() is
  /// what finish() turns into sample()'s values, bit for bit (one rank holds each point: x +
  /// 0 = x). A height probe contributes its whole scan, phi_f at each z_k.
  std::vector<double> partial(const ParticleSet& ps, const spatial::CellGrid& grid,
                              const std::function<bool(const Vec3&)>& owns) const;
  std::vector<double> finish(const std::vector<double>& summed) const;

 private:
  std::vector<ProbeSpec> probes_;
  sph::KernelName kernel_;
  double h_, dr_;
};

}  // namespace sphworks::solver
