// Probes of the solver: height, pressure and velocity (design §5b "Probes"; docs/probes.md).
//
// Definitions. V_b = m_b / rho_b; W is the solver's kernel at the solver's h, chosen at run time
// by sph::with_kernel so that every loop below is compiled once per kernel type; the particles
// near a point p are found with spatial::for_each_near (radius = the kernel support), which
// also handles periodic axes and points outside the box.
//
//   fluid fraction     phi_f(p) = sum_f V_f W(|p - x_f|) over FLUID particles f only (walls and
//                      fictitious particles never count). On a lattice it is ~1 inside water
//                      (the interior lattice sum, 1 within 3.4 %, docs/kernels.md), ~0.5 on a
//                      flat free surface, 0 in air and inside walls. It is the Shepard weight
//                      w(p) of the pressure and velocity probes.
//   height probe       at (x, y) over [z_min, z_max]: scan points z_k = z_min + k dz,
//                      k = 0..n, n = max(1, ceil((z_max - z_min) / (dr/4))), dz = (z_max -
//                      z_min)/n (<= dr/4, the last point exactly z_max), visited from the TOP
//                      (k = n) DOWN. The reading is
//                        z_max  when phi_f(z_n) >= 0.5 (full to the top),
//                        else   z_k + dz (phi_k - 0.5) / (phi_k - phi_{k+1}) for the first
//                               (highest) k with phi_k >= 0.5 (phi_{k+1} < 0.5: the highest
//                               crossing of 0.5 coming from above; linear interpolation, no
//                               bisection),
//                        z_min  when phi_f < 0.5 at every scan point (dry).
//                      The reading is an elevation (m). Why fluid only and top-down: a dynamic
//                      boundary (DBC) keeps the flowing fluid ~1.3 h above the floor, and
//                      sph-wall's floor has reduced wall-layer volumes, so the OCCUPIED fraction
//                      (fluid + walls) of the old bottom-up scan fell below 0.5 at z_min = 0 and
//                      the gauge read 0 under 10 cm of water (SPHERIC dam break). With fluid only
//                      a gap of air under the water does not hide it, and a dry floor reads
//                      exactly z_min whatever its volumes. Spray does not count: a lone fluid
//                      particle has phi_f <= V W(0) = 0.068 / 0.094 / 0.124 (V = dr^3) for
//                      quartic / cubic / Wendland at alpha = 1.5 (docs/probes.md: table per
//                      alpha; below 0.5 for alpha > 0.77 / 0.86 / 0.94).
//                      Cost: up to n + 1 point queries, stopping at the first wet point from
//                      the top, so mostly the air column between z_max and the water.
//   pressure probe     sensor s = position + offset * normal. w(s) = sum_f V_f W over fluid
//                      particles f only; the reading is sum_f V_f p_f W / w(s) (Shepard), or 0
//                      when w(s) < kDryWeight = 0.1 (dry sensor). Shepard reproduces a
//                      constant exactly (to round-off) and a linear field to round-off where the
//                      fluid around s is point-symmetric; near a wall the fluid is one-sided and
//                      the reading is the field at the fluid's kernel-weighted centroid, which
//                      is what the offset along the normal is for.
//   velocity probe     the Shepard mean of the fluid velocity at position, three columns; dry
//                      (w < kDryWeight): 0, 0, 0.
// Sums are in double, serial, in the fixed order of for_each_near (cells in linear order,
// storage order within a cell): a reading depends only on the particle set and the grid.
#include "sphworks/solver/probes.hpp"

#include "sphworks/core/error.hpp"
#include "sphworks/spatial/pair_loop.hpp"

#include <cmath>
#include <span>
#include <string>
#include <utility>

namespace sphworks::solver {
namespace {

std::span<const Vec3> positions(const ParticleSet& ps) { return ps.position; }

// phi_f(p): the same terms in the same order as fluid_at's weight (equal to round-off).
template <class K>
double phi_f_at(const ParticleSet& ps, const spatial::CellGrid& grid, const K& kernel,
                const Vec3& p) {
  double phi = 0;
  const Kind* kind = ps.kind.data();
  const double* m = ps.mass.data();
  const double* rho = ps.density.data();
  spatial::for_each_near(grid, positions(ps), p, kernel.support(),
                         [&](std::size_t b, const Vec3&, double r2) {
                           if (kind[b] != Kind::Fluid) return;
                           const double vw = m[b] / rho[b] * kernel.W(std::sqrt(r2));
                           phi += vw;
                         });
  return phi;
}

template <class K>
FluidSample fluid_at(const ParticleSet& ps, const spatial::CellGrid& grid, const K& kernel,
                     const Vec3& p) {
  double w = 0, pw = 0;
  Vec3 uw = Vec3::Zero();
  const Kind* kind = ps.kind.data();
  const double* m = ps.mass.data();
  const double* rho = ps.density.data();
  const double* pr = ps.pressure.data();
  const Vec3* u = ps.velocity.data();
  spatial::for_each_near(grid, positions(ps), p, kernel.support(),
                         [&](std::size_t b, const Vec3&, double r2) {
                           if (kind[b] != Kind::Fluid) return;
                           const double vw = m[b] / rho[b] * kernel.W(std::sqrt(r2));
                           w += vw;
                           pw += vw * pr[b];
                           uw += vw * u[b];
                         });
  FluidSample s;
  s.weight = w;
  if (s.wet()) {
    s.pressure = pw / w;
    s.velocity = uw / w;
  }
  return s;
}

void check_scan(double dr, double z_min, double z_max) {
  if (!(dr > 0) || !std::isfinite(dr))
    throw Error("probe_height: dr " + std::to_string(dr) + " must be positive and finite");
  if (!std::isfinite(z_min) || !std::isfinite(z_max) || z_max < z_min)
    throw Error("probe_height: the scan [" + std::to_string(z_min) + ", " +
                std::to_string(z_max) + "] needs finite z_min <= z_max");
}

// The scan points of a height probe: z_k, k = 0..n.
struct Scan {
  long n;
  double dz, z_min, z_max;
  double z(long k) const { return k == n ? z_max : z_min + static_cast<double>(k) * dz; }
};

Scan scan_of(double dr, double z_min, double z_max) {
  const double span = z_max - z_min;
  const double steps = std::ceil(span / (dr / kHeightStepsPerDr));
  const long n = steps < 1 ? 1 : static_cast<long>(steps);
  return {n, span / static_cast<double>(n), z_min, z_max};
}

// The reading from phi_f at the scan points (phi(k) for k = n down to 0, evaluated lazily).
template <class Phi>
double height_from(const Scan& s, Phi&& phi) {
  double above = phi(s.n);  // phi_f(z_{k+1})
  if (above >= kSurfaceFraction) return s.z_max;
  for (long k = s.n - 1; k >= 0; --k) {
    const double zk = s.z(k);
    const double cur = phi(k);
    if (cur >= kSurfaceFraction)
      return zk + (s.z(k + 1) - zk) * (cur - kSurfaceFraction) / (cur - above);
    above = cur;
  }
  return s.z_min;
}

template <class K>
double height_at(const ParticleSet& ps, const spatial::CellGrid& grid, const K& kernel,
                 double dr, double x, double y, double z_min, double z_max) {
  const Scan s = scan_of(dr, z_min, z_max);
  return height_from(s, [&](long k) { return phi_f_at(ps, grid, kernel, Vec3(x, y, s.z(k))); });
}

}  // namespace

double fluid_fraction(const ParticleSet& ps, const spatial::CellGrid& grid,
                      sph::KernelName kernel, double h, const Vec3& p) {
  return sph::with_kernel(kernel, h, [&](const auto& k) { return phi_f_at(ps, grid, k, p); });
}

FluidSample fluid_sample(const ParticleSet& ps, const spatial::CellGrid& grid,
                         sph::KernelName kernel, double h, const Vec3& p) {
  return sph::with_kernel(kernel, h, [&](const auto& k) { return fluid_at(ps, grid, k, p); });
}

double probe_height(const ParticleSet& ps, const spatial::CellGrid& grid, sph::KernelName kernel,
                    double h, double dr, double x, double y, double z_min, double z_max) {
  check_scan(dr, z_min, z_max);
  return sph::with_kernel(kernel, h, [&](const auto& k) {
    return height_at(ps, grid, k, dr, x, y, z_min, z_max);
  });
}

ProbeSampler::ProbeSampler(std::vector<ProbeSpec> probes, sph::KernelName kernel, double h,
                           double dr)
    : probes_(std::move(probes)), kernel_(kernel), h_(h), dr_(dr) {
  if (!(h > 0) || !std::isfinite(h))
    throw Error("ProbeSampler: h " + std::to_string(h) + " must be positive and finite");
  if (!(dr > 0) || !std::isfinite(dr))
    throw Error("ProbeSampler: dr " + std::to_string(dr) + " must be positive and finite");
  for (const ProbeSpec& p : probes_) {
    if (p.name.empty()) throw Error("ProbeSampler: a probe has an empty name");
    if (!p.position.allFinite())
      throw Error("ProbeSampler: probe " + p.name + " has a non-finite position");
    if (p.type == ProbeType::Height && (!std::isfinite(p.z_max) || p.z_max < p.position.z()))
      throw Error("ProbeSampler: height probe " + p.name + " has z_max " +
                  std::to_string(p.z_max) + " below its z_min " +
                  std::to_string(p.position.z()));
    if (p.type == ProbeType::Pressure && p.offset != 0 &&
        (!std::isfinite(p.offset) || !p.normal.allFinite() ||
         std::abs(p.normal.norm() - 1) > 1e-6))
      throw Error("ProbeSampler: pressure probe " + p.name + " has offset " +
                  std::to_string(p.offset) + " but its normal is not a unit vector");
  }
}

std::vector<std::string> ProbeSampler::columns() const {
  std::vector<std::string> c;
  for (const ProbeSpec& p : probes_) {
    switch (p.type) {
      case ProbeType::Height: c.push_back(p.name + " [m]"); break;
      case ProbeType::Pressure: c.push_back(p.name + " [Pa]"); break;
      case ProbeType::Velocity:
        c.push_back(p.name + "_x [m/s]");
        c.push_back(p.name + "_y [m/s]");
        c.push_back(p.name + "_z [m/s]");
        break;
    }
  }
  return c;
}

std::vector<double> ProbeSampler::sample(const ParticleSet& ps,
                                         const spatial::CellGrid& grid) const {
  std::vector<double> out;
  out.reserve(probes_.size() + 2 * probes_.size());
  sph::with_kernel(kernel_, h_, [&](const auto& k) {
    for (const ProbeSpec& p : probes_) {
      switch (p.type) {
        case ProbeType::Height:
          out.push_back(height_at(ps, grid, k, dr_, p.position.x(), p.position.y(),
                                  p.position.z(), p.z_max));
          break;
        case ProbeType::Pressure: {
          const Vec3 s = p.offset != 0 ? Vec3(p.position + p.offset * p.normal) : p.position;
          out.push_back(fluid_at(ps, grid, k, s).pressure);
          break;
        }
        case ProbeType::Velocity: {
          const Vec3 u = fluid_at(ps, grid, k, p.position).velocity;
          out.push_back(u.x());
          out.push_back(u.y());
          out.push_back(u.z());
          break;
        }
      }
    }
  });
  return out;
}

std::vector<double> ProbeSampler::partial(const ParticleSet& ps, const spatial::CellGrid& grid,
                                          const std::function<bool(const Vec3&)>& owns) const {
  std::vector<double> out;
  sph::with_kernel(kernel_, h_, [&](const auto& k) {
    for (const ProbeSpec& p : probes_) {
      switch (p.type) {
        case ProbeType::Height: {
          const Scan s = scan_of(dr_, p.position.z(), p.z_max);
          for (long j = 0; j <= s.n; ++j) {
            const Vec3 x(p.position.x(), p.position.y(), s.z(j));
            out.push_back(owns(x) ? phi_f_at(ps, grid, k, x) : 0.0);
          }
          break;
        }
        case ProbeType::Pressure: {
          const Vec3 s = p.offset != 0 ? Vec3(p.position + p.offset * p.normal) : p.position;
          out.push_back(owns(s) ? fluid_at(ps, grid, k, s).pressure : 0.0);
          break;
        }
        case ProbeType::Velocity: {
          const Vec3 u = owns(p.position) ? fluid_at(ps, grid, k, p.position).velocity
                                          : Vec3(Vec3::Zero());
          out.insert(out.end(), {u.x(), u.y(), u.z()});
          break;
        }
      }
    }
  });
  return out;
}

std::vector<double> ProbeSampler::finish(const std::vector<double>& summed) const {
  std::vector<double> out;
  std::size_t at = 0;
  auto next = [&]() {
    if (at >= summed.size()) throw Error("ProbeSampler::finish: fewer values than partial() gives");
    return summed[at++];
  };
  for (const ProbeSpec& p : probes_) {
    switch (p.type) {
      case ProbeType::Height: {
        const Scan s = scan_of(dr_, p.position.z(), p.z_max);
        const std::size_t base = at;
        at += static_cast<std::size_t>(s.n) + 1;
        if (at > summed.size()) throw Error("ProbeSampler::finish: fewer values than partial() gives");
        out.push_back(height_from(s, [&](long j) { return summed[base + static_cast<std::size_t>(j)]; }));
        break;
      }
      case ProbeType::Pressure: out.push_back(next()); break;
      case ProbeType::Velocity:
        for (int c = 0; c < 3; ++c) out.push_back(next());
        break;
    }
  }
  return out;
}

}  // namespace sphworks::solver
