// WCSPH pair terms (eos.hpp, wcsph_terms.hpp, density_diffusion.hpp) on cubic lattice blocks
// through the real pair loop of sphworks::spatial: Tait and hydrostatic density; the Fourtakas
// term on an exact hydrostatic field; a density bump under delta-SPH (decay, the conserved
// sum V_a drho_a/dt, the continuum Laplacian); linear and angular momentum of the pressure and
// viscous forces; continuity on uniform and linear velocity fields; the laminar viscosity on a
// linear and a quadratic shear with the 3-D factor 20 and the paper's 16. Numbers: docs/wcsph.md.
#include "sphworks/core/particle_set.hpp"
#include "sphworks/spatial/cell_grid.hpp"
#include "sphworks/spatial/pair_loop.hpp"
#include "sphworks/sph/density_diffusion.hpp"
#include "sphworks/sph/eos.hpp"
#include "sphworks/sph/kernels.hpp"
#include "sphworks/sph/wcsph_terms.hpp"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

namespace {

using sphworks::Kind;
using sphworks::ParticleSet;
using sphworks::Vec3;
using sphworks::spatial::Box;
using sphworks::spatial::CellGrid;
namespace sph = sphworks::sph;

constexpr double kDr = 0.01;
constexpr double kRho0 = 1000.0;
constexpr double kG = 9.81;

// An n^3 lattice of spacing kDr in the box [0, n kDr]^3 (particles at cell centres), optionally
// jittered by up to `jitter` kDr per coordinate, cell-sorted for the pair loops.
struct Block {
  CellGrid grid;
  ParticleSet ps;
  double support;
};

Block make_block(int n, double support, std::array<bool, 3> periodic, double jitter = 0,
                 unsigned seed = 1) {
  Box box;
  box.hi = Vec3::Constant(n * kDr);
  box.periodic = periodic;
  Block blk{CellGrid(box, support), {}, support};
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-jitter, jitter);
  blk.ps.resize(static_cast<std::size_t>(n) * n * n);
  std::size_t i = 0;
  for (int z = 0; z < n; ++z)
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x, ++i) {
        blk.ps.id[i] = i;
        blk.ps.position[i] = Vec3(x + 0.5 + u(rng), y + 0.5 + u(rng), z + 0.5 + u(rng)) * kDr;
        blk.ps.mass[i] = kRho0 * kDr * kDr * kDr;
        blk.ps.density[i] = kRho0;
      }
  const auto res = sphworks::spatial::sort_particles(blk.grid, blk.ps, false);
  EXPECT_TRUE(res.permuted);
  return blk;
}

// More than `margin` from every non-periodic face.
bool interior(const Block& b, std::size_t i, double margin) {
  for (int k = 0; k < 3; ++k) {
    if (b.grid.box().periodic[k]) continue;
    const double x = b.ps.position[i][k];
    if (x < margin || x > b.grid.box().hi[k] - margin) return false;
  }
  return true;
}

// Independent lattice-sum references on the infinite cubic lattice of spacing kDr (long double,
// a plain loop over offsets, not the pair loop): the second moment of the gradient
//   Mxx = sum_s V s_x^2 (-w'/r)                       (continuity: drho/dt = -rho eps Mxx)
// and the fourth moment of the laminar operator
//   Q   = sum_s V s_x^2 s_y^2 (-w'/r)/(r^2 + eta^2)    (a_x = (K a nu/2) Q on u = (a y^2, 0, 0)).
// Their continuum values are 1 and 4/20 (with eta = 0).
template <class K>
std::array<long double, 2> lattice_moments(const K& k) {
  const int n = static_cast<int>(k.support() / kDr) + 1;
  const long double V = static_cast<long double>(kDr) * kDr * kDr, eta2 = sph::eta2_of(k.h);
  long double m = 0, q = 0;
  for (int i = -n; i <= n; ++i)
    for (int j = -n; j <= n; ++j)
      for (int l = -n; l <= n; ++l) {
        const long double x = i * static_cast<long double>(kDr), y = j * static_cast<long double>(kDr),
                          z = l * static_cast<long double>(kDr);
        const long double r2 = x * x + y * y + z * z;
        if (r2 == 0) continue;
        const long double r = std::sqrt(r2);
        const long double g = -k.dW(static_cast<double>(r)) / r;
        m += V * x * x * g;
        q += V * x * x * y * y * g / (r2 + eta2);
      }
  return {m, q};
}

struct KernelCase {
  sph::KernelName kernel;
  double alpha;
};
const KernelCase kCases[] = {{sph::KernelName::Quartic, 1.5}, {sph::KernelName::Wendland, 2.0}};

// ---------------------------------------------------------------------------------------------
TEST(Wcsph, TaitRoundTripAndHydrostatic) {
  const sph::Tait eos{kRho0, 20.0};
  EXPECT_DOUBLE_EQ(eos.B(), kRho0 * 400.0 / 7.0);
  EXPECT_EQ(eos.pressure(kRho0), 0.0);
  for (double r = 0.9; r <= 1.1; r += 0.01) {
    const double rho = r * kRho0;
    EXPECT_NEAR(eos.density(eos.pressure(rho)), rho, 1e-13 * rho);
    // The gamma = 7 multiplication agrees with pow, and the general branch with its inverse.
    EXPECT_NEAR(eos.pressure(rho), eos.B() * (std::pow(r, 7.0) - 1), 1e-12 * eos.B());
    const sph::Tait e5{kRho0, 20.0, 5.0};
    EXPECT_NEAR(e5.density(e5.pressure(rho)), rho, 1e-13 * rho);
  }
  // dp/drho at rho0 is c0^2 (the square the paper's eq. 3 drops).
  const double e = 1e-6 * kRho0;
  EXPECT_NEAR((eos.pressure(kRho0 + e) - eos.pressure(kRho0 - e)) / (2 * e), 400.0, 1e-5);
  EXPECT_NEAR(eos.sound_speed(kRho0), 20.0, 1e-14);

  // Hydrostatic: the linear shortcut inverts p = rho0 g d exactly; the exact profile satisfies
  // dp/dd = rho g and stays within rho0 (g d/c0^2)^2 of the shortcut.
  for (double d : {-0.05, 0.0, 0.1, 0.5, 1.0}) {
    const double rl = sph::hydrostatic_density_linear(eos, kG, d);
    EXPECT_NEAR(eos.pressure(rl), kRho0 * kG * d, 1e-12 * kRho0 * kG * 1.0);
    const double rh = sph::hydrostatic_density(eos, kG, d);
    const double q = kG * d / 400.0;
    EXPECT_NEAR(rh, rl, kRho0 * q * q) << d;
    if (d != 0) {
      EXPECT_NE(rh, rl);
    }
    const double s = 1e-4;
    const double dpdd = (eos.pressure(sph::hydrostatic_density(eos, kG, d + s)) -
                         eos.pressure(sph::hydrostatic_density(eos, kG, d - s))) / (2 * s);
    EXPECT_NEAR(dpdd, rh * kG, 1e-7 * rh * kG) << d;
  }
  EXPECT_EQ(sph::hydrostatic_density(eos, kG, 0.0), kRho0);
}

// ---------------------------------------------------------------------------------------------
TEST(Wcsph, FourtakasVanishesOnHydrostaticField) {
  for (const auto& kc : kCases) {
    const double h = kc.alpha * kDr;
    sph::with_kernel(kc.kernel, h, [&](auto k) {
      const int n = 16;
      Block b = make_block(n, k.support(), {true, true, false});
      const double level = n * kDr;
      const sph::Tait eos{kRho0, 10.0 * std::sqrt(kG * level)};
      auto& ps = b.ps;
      std::vector<double> rho_h(ps.size());
      for (std::size_t i = 0; i < ps.size(); ++i) {
        rho_h[i] = sph::hydrostatic_density(eos, kG, level - ps.position[i].z());
        ps.density[i] = rho_h[i];
      }
      const sph::DiffusionParams dp{0.1, h, eos.c0};
      std::vector<double> dm(ps.size(), 0.0), df(ps.size(), 0.0);
      sphworks::spatial::for_each_pair_parallel(
          b.grid, ps.position, k.support(),
          sph::DensityDiffusionPass<decltype(k)>{k, dp, ps.density, ps.mass, {}, {}, dm});
      sphworks::spatial::for_each_pair_parallel(
          b.grid, ps.position, k.support(),
          sph::DensityDiffusionPass<decltype(k)>{k, dp, ps.density, ps.mass, rho_h, {}, df});
      double mmax = 0, fmax = 0, mint = 0;
      for (std::size_t i = 0; i < ps.size(); ++i) {
        mmax = std::max(mmax, std::abs(dm[i]));
        fmax = std::max(fmax, std::abs(df[i]));
        if (interior(b, i, k.support())) mint = std::max(mint, std::abs(dm[i]));
      }
      std::printf("[%s a=%.1f] hydrostatic: max|Molteni| %.3e (interior %.3e) kg/m3/s, "
                  "max|Fourtakas| %.3e\n",
                  std::string(sph::kernel_name(kc.kernel)).c_str(), kc.alpha, mmax, mint, fmax);
      // Molteni's term acts on the hydrostatic gradient where the kernel is truncated (the z
      // ends); it is not small there: of order 2 delta c0 (drho/dz) h.
      EXPECT_GT(mmax, 0.1 * 2 * 0.1 * eos.c0 * (kRho0 * kG / (eos.c0 * eos.c0)) * h);
      EXPECT_LE(fmax, 1e-10 * mmax);
    });
  }
}

// ---------------------------------------------------------------------------------------------
TEST(Wcsph, DensityBumpDiffusesAndConservesVolumeWeightedRate) {
  for (const auto& kc : kCases) {
    const double h = kc.alpha * kDr;
    sph::with_kernel(kc.kernel, h, [&](auto k) {
      const int n = 16;
      Block b = make_block(n, k.support(), {true, true, true});
      auto& ps = b.ps;
      const double L = n * kDr, sigma = 3 * kDr, A = 0.01;
      const Vec3 c = Vec3::Constant(0.5 * L);
      std::size_t centre = 0;
      double best = 1e300;
      for (std::size_t i = 0; i < ps.size(); ++i) {
        const double r2 = (ps.position[i] - c).squaredNorm();
        ps.density[i] = kRho0 * (1 + A * std::exp(-r2 / (2 * sigma * sigma)));
        if (r2 < best) best = r2, centre = i;
      }
      const double c0 = 20.0;
      const sph::DiffusionParams dp{0.1, h, c0};
      std::vector<double> d(ps.size(), 0.0);
      sphworks::spatial::for_each_pair_parallel(
          b.grid, ps.position, k.support(),
          sph::DensityDiffusionPass<decltype(k)>{k, dp, ps.density, ps.mass, {}, {}, d});
      double mean = 0;
      for (double r : ps.density) mean += r;
      mean /= ps.size();
      double var_rate = 0, vsum = 0, vabs = 0;
      for (std::size_t i = 0; i < ps.size(); ++i) {
        var_rate += 2 * (ps.density[i] - mean) * d[i];
        const double v = ps.mass[i] / ps.density[i] * d[i];
        vsum += v;
        vabs += std::abs(v);
      }
      // Continuum: delta h c0 lap(rho); at the centre (|x - c| = sqrt(3)/2 dr off the lattice
      // point) lap = rho0 A e^{-r^2/2s^2} (r^2/s^4 - 3/s^2).
      const double r2c = best;
      const double lap = kRho0 * A * std::exp(-r2c / (2 * sigma * sigma)) *
                         (r2c / std::pow(sigma, 4) - 3 / (sigma * sigma));
      const double expect = 0.1 * h * c0 * lap;
      std::printf("[%s a=%.1f] bump: d/dt sum(rho-mean)^2 = %.4e, sum V drho/dt = %.2e "
                  "(rel %.2e), centre rate %.5e vs continuum %.5e (ratio %.4f)\n",
                  std::string(sph::kernel_name(kc.kernel)).c_str(), kc.alpha, var_rate, vsum,
                  vsum / vabs, d[centre], expect, d[centre] / expect);
      EXPECT_LT(var_rate, 0);
      EXPECT_LT(d[centre], 0);
      EXPECT_LE(std::abs(vsum), 1e-13 * vabs);
      // The SPH sum smooths the Laplacian over ~h (sigma/h = 2 and 1.5 here): within 15 %.
      EXPECT_NEAR(d[centre] / expect, 1.0, 0.15);
    });
  }
}

// ---------------------------------------------------------------------------------------------
// Pressure + laminar + artificial viscosity forces with random fields.
template <class K>
std::vector<Vec3> forces(const K& k, Block& b, const sph::MomentumParams& mp) {
  std::vector<Vec3> f(b.ps.size(), Vec3::Zero());
  sphworks::spatial::for_each_pair_parallel(
      b.grid, b.ps.position, k.support(),
      sph::MomentumPass<K>{k, mp, b.ps.velocity, b.ps.density, b.ps.pressure, b.ps.mass, f});
  return f;
}

void randomise(Block& b, const sph::Tait& eos, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  for (std::size_t i = 0; i < b.ps.size(); ++i) {
    b.ps.velocity[i] = Vec3(u(rng), u(rng), u(rng));
    b.ps.density[i] = kRho0 * (1 + 0.02 * u(rng));
    b.ps.pressure[i] = eos.pressure(b.ps.density[i]);
    b.ps.mass[i] *= 1 + 0.1 * u(rng);
  }
}

TEST(Wcsph, LinearAndAngularMomentumConserved) {
  const sph::Tait eos{kRho0, 20.0};
  for (const auto& kc : kCases) {
    const double h = kc.alpha * kDr;
    sph::with_kernel(kc.kernel, h, [&](auto k) {
      const sph::MomentumParams mp{h, 1e-2, 20.0, 0.1, eos.c0};
      for (int periodic = 1; periodic >= 0; --periodic) {
        const bool p = periodic != 0;
        Block b = make_block(14, k.support(), {p, p, p}, 0.2, 7);
        randomise(b, eos, 11);
        const auto f = forces(k, b, mp);
        Vec3 sum = Vec3::Zero(), L = Vec3::Zero();
        double fabs_sum = 0, labs = 0;
        for (std::size_t i = 0; i < f.size(); ++i) {
          sum += f[i];
          fabs_sum += f[i].norm();
          const Vec3 t = b.ps.position[i].cross(f[i]);
          L += t;
          labs += t.norm();
        }
        std::printf("[%s a=%.1f %s] |sum F|/sum|F| = %.2e, |sum x x F|/sum|x x F| = %.2e\n",
                    std::string(sph::kernel_name(kc.kernel)).c_str(), kc.alpha,
                    p ? "periodic" : "open", sum.norm() / fabs_sum, L.norm() / labs);
        EXPECT_GT(fabs_sum, 0);
        EXPECT_LE(sum.norm(), 1e-12 * fabs_sum);
        // Angular momentum only without periodic images (r_ab is then x_a - x_b).
        if (!p) {
          EXPECT_LE(L.norm(), 1e-12 * labs);
        }
      }
    });
  }
}

TEST(Wcsph, ArtificialViscosityActsOnApproachingPairsOnly) {
  const sph::MomentumParams mp{0.015, 0, 20, 0.1, 20.0};
  const Vec3 r(0.01, 0, 0);
  EXPECT_EQ(sph::artificial_pair(mp, kRho0, kRho0, Vec3(1, 0, 0).dot(r), 1e-4), 0.0);
  const double pi = sph::artificial_pair(mp, kRho0, kRho0, Vec3(-1, 0, 0).dot(r), 1e-4);
  // -alpha c0 h (u.r)/(r^2 + eta^2) / rho: positive (repulsive for approaching particles).
  EXPECT_NEAR(pi, 0.1 * 20.0 * 0.015 * 0.01 / (1e-4 + 0.01 * 0.015 * 0.015) / kRho0, 1e-15);
}

// ---------------------------------------------------------------------------------------------
TEST(Wcsph, ContinuityUniformAndLinearVelocity) {
  for (const auto& kc : kCases) {
    const double h = kc.alpha * kDr;
    sph::with_kernel(kc.kernel, h, [&](auto k) {
      {
        Block b = make_block(16, k.support(), {true, true, true}, 0.2, 3);
        for (auto& u : b.ps.velocity) u = Vec3(0.3, -1.2, 0.7);
        std::vector<double> d(b.ps.size(), 0.0);
        sphworks::spatial::for_each_pair_parallel(
            b.grid, b.ps.position, k.support(),
            sph::ContinuityPass<decltype(k)>{k, b.ps.velocity, b.ps.mass, d});
        for (double v : d) ASSERT_EQ(v, 0.0);
      }
      Block b = make_block(16, k.support(), {false, false, false});
      const double eps = 0.5;
      for (std::size_t i = 0; i < b.ps.size(); ++i)
        b.ps.velocity[i] = Vec3(eps * b.ps.position[i].x(), 0, 0);
      std::vector<double> d(b.ps.size(), 0.0);
      sphworks::spatial::for_each_pair_parallel(
          b.grid, b.ps.position, k.support(),
          sph::ContinuityPass<decltype(k)>{k, b.ps.velocity, b.ps.mass, d});
      double worst = 0;
      int count = 0;
      for (std::size_t i = 0; i < b.ps.size(); ++i) {
        if (!interior(b, i, k.support())) continue;
        worst = std::max(worst, std::abs(d[i] / (-kRho0 * eps) - 1));
        ++count;
      }
      std::printf("[%s a=%.1f] continuity u=(eps x,0,0): %d interior particles, "
                  "max |drho/dt / (-rho eps) - 1| = %.3e\n",
                  std::string(sph::kernel_name(kc.kernel)).c_str(), kc.alpha, count, worst);
      const double mxx = static_cast<double>(lattice_moments(k)[0]);
      std::printf("    lattice reference 1 - Mxx = %.3e\n", 1 - mxx);
      ASSERT_GT(count, 0);
      // Exactly the lattice-sum error: the rate equals -rho eps Mxx to round-off ...
      EXPECT_NEAR(worst, std::abs(mxx - 1), 1e-10);
      // ... and Mxx is within the documented lattice error of the kernel (docs/kernels.md).
      EXPECT_LE(std::abs(mxx - 1), 2.5e-3);
    });
  }
}

// ---------------------------------------------------------------------------------------------
TEST(Wcsph, LaminarViscosityOnShearFlows) {
  for (const auto& kc : kCases) {
    const double h = kc.alpha * kDr;
    sph::with_kernel(kc.kernel, h, [&](auto k) {
      const double nu = 1e-3, a = 3.0;
      Block b = make_block(16, k.support(), {true, false, true});
      auto& ps = b.ps;  // density rho0, pressure 0: the viscous term alone
      auto accel_x = [&](double factor, auto profile) {
        for (std::size_t i = 0; i < ps.size(); ++i)
          ps.velocity[i] = Vec3(profile(ps.position[i].y()), 0, 0);
        const auto f = forces(k, b, sph::MomentumParams{h, nu, factor, 0, 0});
        double lo = 1e300, hi = -1e300, other = 0;
        for (std::size_t i = 0; i < ps.size(); ++i) {
          if (!interior(b, i, k.support())) continue;
          const Vec3 acc = f[i] / ps.mass[i];
          lo = std::min(lo, acc.x());
          hi = std::max(hi, acc.x());
          other = std::max(other, std::abs(acc.y()) + std::abs(acc.z()));
        }
        return std::array<double, 3>{lo, hi, other};
      };
      const double scale = 2 * a * nu;  // nu lap u of the quadratic profile
      const auto lin = accel_x(20, [&](double y) { return a * kDr * 16 * y; });
      const auto q20 = accel_x(20, [&](double y) { return a * y * y; });
      const auto q16 = accel_x(16, [&](double y) { return a * y * y; });
      std::printf("[%s a=%.1f] laminar: linear shear max|a_x| %.2e (of 2 a nu = %.2e); "
                  "quadratic: a_x/(2 a nu) in [%.5f, %.5f] factor 20, [%.5f, %.5f] factor 16\n",
                  std::string(sph::kernel_name(kc.kernel)).c_str(), kc.alpha,
                  std::max(std::abs(lin[0]), std::abs(lin[1])), scale, q20[0] / scale,
                  q20[1] / scale, q16[0] / scale, q16[1] / scale);
      const double ref = static_cast<double>(20.0L / 4 * lattice_moments(k)[1]);
      std::printf("    lattice reference (K/4) Q = %.5f (factor 20)\n", ref);
      EXPECT_LE(std::max(std::abs(lin[0]), std::abs(lin[1])), 1e-9 * scale);
      EXPECT_LE(q20[2], 1e-9 * scale);
      // The pair loop gives the lattice sum to round-off, on every interior particle ...
      EXPECT_NEAR(q20[0] / scale, ref, 1e-10);
      EXPECT_NEAR(q20[1] / scale, ref, 1e-10);
      // ... which is nu lap u within a few % (eta^2 and the lattice's fourth moment, see docs).
      EXPECT_NEAR(ref, 1.0, 0.04);
      // The paper's 2-D factor in 3-D: 16/20 of the viscous stress.
      EXPECT_NEAR(q16[0] / q20[0], 0.8, 1e-12);
    });
  }
}

}  // namespace
