// Kernel-gradient correction (kernel_correction.hpp): on a uniform periodic lattice L is the
// inverse of the lattice second moment (an independent long-double sum), i.e. I/(1 - eps), not I;
// on a jittered block with free faces the corrected gradient of a linear field is exact; the
// symmetrised pair form is antisymmetric and conserves linear momentum; an ill-conditioned
// particle falls back to the identity.
#include "sphworks/core/particle_set.hpp"
#include "sphworks/spatial/cell_grid.hpp"
#include "sphworks/spatial/pair_loop.hpp"
#include "sphworks/sph/free_surface_marrone.hpp"
#include "sphworks/sph/kernel_correction.hpp"
#include "sphworks/sph/kernels.hpp"
#include "sphworks/sph/wcsph_terms.hpp"

#include "operator_fixture.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

namespace {

using namespace sphworks::test;

constexpr int kN = 12;

// M_xx = sum over the infinite lattice of V (-w'/r) x^2 (long double, plain offset loop).
template <class K>
long double lattice_moment(const K& kernel) {
  const int R = static_cast<int>(std::ceil(kernel.support() / kDr)) + 1;
  long double s = 0;
  for (int i = -R; i <= R; ++i)
    for (int j = -R; j <= R; ++j)
      for (int k = -R; k <= R; ++k) {
        if (i == 0 && j == 0 && k == 0) continue;
        const long double r = kDr * std::sqrt(static_cast<long double>(i * i + j * j + k * k));
        s += -static_cast<long double>(kernel.dW(static_cast<double>(r))) / r *
             (i * kDr) * (i * kDr);
      }
  return s * kDr * kDr * kDr;
}

TEST(SphKernelCorrection, UniformLatticeIsInverseLatticeMoment) {
  for_each_test_kernel([](const auto& kernel, const char* name) {
    ParticleSet ps;
    add_block(ps, 0, kN, 0, kN, 0, kN, Kind::Fluid);
    Lattice s = make_setup(std::move(ps), Vec3::Zero(), Vec3::Constant(kN), {true, true, true},
                         kernel.support());
    std::vector<sph::Mat3> L(s.ps.size());
    EXPECT_EQ(sph::kernel_correction(kernel, s.grid, s.ps, L), 0u);
    const double mxx = static_cast<double>(lattice_moment(kernel));
    const sph::Mat3 expect = sph::Mat3::Identity() / mxx;
    double err = 0, dev = 0;
    for (const auto& l : L) {
      err = std::max(err, (l - expect).cwiseAbs().maxCoeff());
      dev = std::max(dev, (l - sph::Mat3::Identity()).cwiseAbs().maxCoeff());
    }
    std::printf("  %-15s periodic lattice: M_xx = %.8f, max|L - I/M_xx| = %.1e, |L - I| = %.3e\n",
                name, mxx, err, dev);
    EXPECT_LT(err, 1e-12) << name;
  });
}

TEST(SphKernelCorrection, LinearFieldExactNearFreeSurface) {
  for_each_test_kernel([](const auto& kernel, const char* name) {
    ParticleSet ps;
    add_block(ps, 0, kN, 0, kN, 0, kN, Kind::Fluid);
    add_block(ps, 0, kN, 0, kN, -2, 0, Kind::Wall);  // walls count as neighbours
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> u(-0.2, 0.2), dr(0.98, 1.02);
    for (std::size_t i = 0; i < ps.size(); ++i) {
      if (ps.kind[i] == Kind::Fluid) ps.position[i] += Vec3(u(rng), u(rng), u(rng)) * kDr;
      ps.density[i] = kRho0 * dr(rng);
    }
    Lattice s = make_setup(std::move(ps), Vec3(-1, -1, -3), Vec3(kN + 1, kN + 1, kN + 1),
                         {false, false, false}, kernel.support());
    const std::size_t n = s.ps.size();
    std::vector<sph::Mat3> L(n);
    const std::size_t fallback = sph::kernel_correction(kernel, s.grid, s.ps, L);
    const Vec3 c(1.5, -0.7, 2.0);  // f = f0 + c . x
    auto f = [&](const Vec3& x) { return 3.0 + c.dot(x); };
    std::vector<Vec3> grad(n, Vec3::Zero()), plain(n, Vec3::Zero());
    sphworks::spatial::for_each_neighbour(
        s.grid, std::span<const Vec3>(s.ps.position), kernel.support(),
        [&](std::size_t a, std::size_t b, const Vec3& r_ab, double r2) {
          const Vec3 gw = sph::grad_W(kernel, r_ab, r2);
          const double v = s.ps.mass[b] / s.ps.density[b] * (f(s.ps.position[b]) - f(s.ps.position[a]));
          grad[a] += v * sph::corrected_grad_W(L[a], gw);
          plain[a] += v * gw;
        });
    double err = 0, err_plain = 0;
    for (std::size_t a = 0; a < n; ++a) {
      if (s.ps.kind[a] != Kind::Fluid) {
        EXPECT_EQ(L[a], sph::Mat3::Identity());
        continue;
      }
      if (L[a] == sph::Mat3::Identity()) continue;  // fell back
      err = std::max(err, (grad[a] - c).norm() / c.norm());
      err_plain = std::max(err_plain, (plain[a] - c).norm() / c.norm());
    }
    std::printf("  %-15s jittered block, free faces: corrected max rel err %.1e (uncorrected "
                "%.2f), %zu fell back to I\n",
                name, err, err_plain, fallback);
    EXPECT_LT(err, 1e-10) << name;
    EXPECT_GT(err_plain, 0.1) << name;
    EXPECT_EQ(fallback, 0u) << name;
  });
}

// ISPH runs Marrone's detection and the correction on the same matrix M: the moments Marrone
// hands out give the correction bit for bit (and Marrone's own flags do not change).
TEST(SphKernelCorrection, MarroneMomentsGiveTheSameCorrection) {
  for_each_test_kernel([](const auto& kernel, const char* name) {
    ParticleSet ps;
    add_block(ps, 0, kN, 0, kN, 0, kN, Kind::Fluid);
    add_block(ps, 0, kN, 0, kN, -2, 0, Kind::Wall);
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> u(-0.2, 0.2);
    for (std::size_t i = 0; i < ps.size(); ++i)
      if (ps.kind[i] == Kind::Fluid) ps.position[i] += Vec3(u(rng), u(rng), u(rng)) * kDr;
    Lattice s = make_setup(std::move(ps), Vec3(-1, -1, -3), Vec3(kN + 1, kN + 1, kN + 1),
                           {false, false, false}, kernel.support());
    const std::size_t n = s.ps.size();
    std::vector<sph::Mat3> L(n), M(n, sph::Mat3::Constant(7.0));  // garbage: must be reset
    sph::kernel_correction(kernel, s.grid, s.ps, L);
    std::vector<double> lambda(n), lambda2(n);
    std::vector<Vec3> normal(n), normal2(n);
    std::vector<std::uint8_t> flags(n), flags2(n);
    const std::size_t k1 = sph::marrone_surface_flags(kernel, s.grid, s.ps, {}, lambda, normal, flags);
    const std::size_t k2 =
        sph::marrone_surface_flags(kernel, s.grid, s.ps, {}, lambda2, normal2, flags2, 0, M);
    EXPECT_EQ(k1, k2) << name;
    EXPECT_EQ(flags, flags2) << name;
    EXPECT_GT(k1, 0u) << name;  // the block's free faces
    const std::size_t fallback = sph::correction_from_moments(s.ps, M);
    EXPECT_EQ(fallback, 0u) << name;
    for (std::size_t a = 0; a < n; ++a) ASSERT_EQ(M[a], L[a]) << name << " particle " << a;
  });
}

TEST(SphKernelCorrection, SymmetricFormConservesMomentum) {
  const sph::QuarticKernel kernel(1.5 * kDr);
  ParticleSet ps;
  add_block(ps, 0, kN, 0, kN, 0, kN, Kind::Fluid);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-0.2, 0.2);
  for (std::size_t i = 0; i < ps.size(); ++i) {
    ps.position[i] += Vec3(u(rng), u(rng), u(rng)) * kDr;
    ps.pressure[i] = 1000.0 * (1 + u(rng));
    ps.velocity[i] = Vec3(u(rng), u(rng), u(rng));
  }
  Lattice s = make_setup(std::move(ps), Vec3(-1, -1, -1), Vec3(kN + 1, kN + 1, kN + 1),
                       {false, false, false}, kernel.support());
  const std::size_t n = s.ps.size();
  std::vector<sph::Mat3> L(n);
  sph::kernel_correction(kernel, s.grid, s.ps, L);
  // Antisymmetry, bitwise.
  int checked = 0;
  sphworks::spatial::for_each_pair(
      s.grid, std::span<const Vec3>(s.ps.position), kernel.support(),
      [&](std::size_t a, std::size_t b, const Vec3& r_ab, double r2) {
        const Vec3 gab = sph::symmetric_corrected_grad_W(L[a], L[b], sph::grad_W(kernel, r_ab, r2));
        const Vec3 gba =
            sph::symmetric_corrected_grad_W(L[b], L[a], sph::grad_W(kernel, Vec3(-r_ab), r2));
        if (gab != Vec3(-gba)) ++checked;
      });
  EXPECT_EQ(checked, 0);
  std::vector<Vec3> force(n, Vec3::Zero());
  sph::MomentumParams mp;
  mp.h = kernel.h;
  mp.nu = 1e-2;
  mp.alpha_av = 0.1;
  mp.c0 = 20;
  sph::CorrectedMomentumPass<sph::QuarticKernel> pass{kernel, mp, s.ps.velocity, s.ps.density,
                                                      s.ps.pressure, s.ps.mass, L, force};
  sphworks::spatial::for_each_pair_parallel(s.grid, std::span<const Vec3>(s.ps.position),
                                            kernel.support(), pass);
  Vec3 sum = Vec3::Zero();
  double mag = 0;
  for (const Vec3& F : force) {
    sum += F;
    mag += F.norm();
  }
  std::printf("  corrected momentum pass, jittered 12^3: |sum F| / sum |F| = %.1e\n",
              sum.norm() / mag);
  EXPECT_LT(sum.norm(), 1e-12 * mag);
}

TEST(SphKernelCorrection, IllConditionedFallsBackToIdentity) {
  const sph::WendlandKernel kernel(1.3 * kDr);
  ParticleSet ps;
  add(ps, 2, 2, 2, Kind::Fluid);
  add(ps, 3, 2, 2, Kind::Fluid);  // a pair: M has rank 1
  add(ps, 2, 2, 0, Kind::Wall);
  Lattice s = make_setup(std::move(ps), Vec3::Zero(), Vec3(6, 6, 6), {false, false, false},
                       kernel.support());
  std::vector<sph::Mat3> L(s.ps.size());
  EXPECT_EQ(sph::kernel_correction(kernel, s.grid, s.ps, L), 2u);
  for (const auto& l : L) EXPECT_EQ(l, sph::Mat3::Identity());
}

}  // namespace
