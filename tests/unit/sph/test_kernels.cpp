// Kernels of design §5: normalisation, compact support, derivative, positivity, and the
// interior lattice sum sum_b W(x - r_b) dr^3 (recorded per kernel and alpha).
#include "sphworks/sph/kernels.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

namespace sph = sphworks::sph;

namespace {

constexpr std::array<sph::KernelName, 3> kAll{sph::KernelName::Quartic, sph::KernelName::Cubic,
                                              sph::KernelName::Wendland};

// 4 pi int_0^R W(r) r^2 dr by composite 5-point Gauss-Legendre. Panels end at the kernel's
// breakpoints (multiples of h/2), so each panel integrates a polynomial exactly.
template <class K>
double radial_integral(const K& k) {
  static constexpr std::array<double, 5> x{0.0, -0.5384693101056831, 0.5384693101056831,
                                           -0.9061798459386640, 0.9061798459386640};
  static constexpr std::array<double, 5> w{0.5688888888888889, 0.4786286704993665,
                                           0.4786286704993665, 0.2369268850561891,
                                           0.2369268850561891};
  const int panels = 400;  // support / panels is a multiple of h/2 for all three kernels
  const double len = k.support() / panels;
  double sum = 0;
  for (int p = 0; p < panels; ++p) {
    const double a = p * len, mid = a + 0.5 * len;
    for (int i = 0; i < 5; ++i) {
      const double r = mid + 0.5 * len * x[i];
      sum += w[i] * 0.5 * len * k.W(r) * r * r;
    }
  }
  return 4.0 * std::numbers::pi * sum;
}

// Sum over a cubic lattice of spacing dr around a point x0 (offset from the nodes).
template <class K>
double lattice_sum(const K& k, double dr, double ox, double oy, double oz) {
  const int n = static_cast<int>(std::ceil(k.support() / dr)) + 1;
  double s = 0;
  for (int i = -n; i <= n; ++i)
    for (int j = -n; j <= n; ++j)
      for (int l = -n; l <= n; ++l) {
        const double dx = i * dr - ox, dy = j * dr - oy, dz = l * dr - oz;
        s += k.W(std::sqrt(dx * dx + dy * dy + dz * dz));
      }
  return s * dr * dr * dr;
}

}  // namespace

TEST(Kernels, NamesRoundTrip) {
  for (auto k : kAll) EXPECT_EQ(sph::parse_kernel_name(sph::kernel_name(k)), k);
  EXPECT_FALSE(sph::parse_kernel_name("gaussian").has_value());
  EXPECT_FALSE(sph::parse_kernel_name("Quartic").has_value());
}

TEST(Kernels, SupportRadii) {
  EXPECT_DOUBLE_EQ(sph::QuarticKernel(0.1).support(), 0.25);
  EXPECT_DOUBLE_EQ(sph::CubicKernel(0.1).support(), 0.2);
  EXPECT_DOUBLE_EQ(sph::WendlandKernel(0.1).support(), 0.2);
}

TEST(Kernels, NormalisedToOne) {
  for (double h : {0.0275, 1.0, 3.7})
    for (auto name : kAll)
      sph::with_kernel(name, h, [&](const auto& k) {
        EXPECT_NEAR(radial_integral(k), 1.0, 1e-10) << sph::kernel_name(name) << " h=" << h;
      });
}

TEST(Kernels, CompactSupportAndPositive) {
  for (auto name : kAll)
    sph::with_kernel(name, 0.5, [&](const auto& k) {
      const double R = k.support();
      EXPECT_EQ(k.W(R), 0.0);
      EXPECT_EQ(k.dW(R), 0.0);
      EXPECT_EQ(k.W(1.5 * R), 0.0);
      EXPECT_EQ(k.dW(1.5 * R), 0.0);
      EXPECT_LT(k.W(R * (1 - 1e-3)), 1e-8 * k.W(0));  // continuous to zero at the support
      EXPECT_GT(k.W(R * (1 - 1e-3)), 0.0);
      double prev = k.W(0);
      for (int i = 1; i <= 2000; ++i) {
        const double r = R * i / 2000.0, w = k.W(r);
        EXPECT_GE(w, 0.0) << sph::kernel_name(name) << " r=" << r;
        EXPECT_LE(w, prev + 1e-15) << "not decreasing at r=" << r;  // radially monotone
        EXPECT_LE(k.dW(r), 0.0);
        prev = w;
      }
    });
}

TEST(Kernels, DerivativeMatchesFiniteDifferences) {
  for (auto name : kAll)
    sph::with_kernel(name, 0.3, [&](const auto& k) {
      const double R = k.support(), eps = 1e-6 * k.h;
      double scale = 0;
      for (int i = 0; i <= 500; ++i) scale = std::max(scale, std::abs(k.dW(R * i / 500.0)));
      for (int i = 1; i < 500; ++i) {
        const double r = R * (i + 0.37) / 500.0;
        if (r + eps >= R) continue;
        const double fd = (k.W(r + eps) - k.W(r - eps)) / (2 * eps);
        EXPECT_NEAR(k.dW(r), fd, 1e-6 * scale) << sph::kernel_name(name) << " r=" << r;
      }
      EXPECT_EQ(k.dW(0.0), 0.0);  // smooth at the origin
    });
}

TEST(Kernels, DispatcherPicksTheNamedType) {
  EXPECT_EQ(sph::with_kernel(sph::KernelName::Quartic, 1.0, [](auto k) { return k.name; }),
            sph::KernelName::Quartic);
  EXPECT_EQ(sph::with_kernel(sph::KernelName::Cubic, 1.0, [](auto k) { return k.name; }),
            sph::KernelName::Cubic);
  EXPECT_EQ(sph::with_kernel(sph::KernelName::Wendland, 1.0, [](auto k) { return k.name; }),
            sph::KernelName::Wendland);
}

// Interior lattice sum: sum_b W dr^3 at a node and at the cell centre. Printed for
// docs/walls.md; asserted within 1.5%, except Wendland at alpha = 1 (h = dr is too narrow for
// it: 1.034 at a node, 0.981 at a cell centre, asserted within 4%).
TEST(Kernels, InteriorLatticeSum) {
  const double dr = 0.01;
  for (auto name : kAll)
    for (double alpha : {1.0, 1.3, 1.5, 1.732, 2.0})
      sph::with_kernel(name, alpha * dr, [&](const auto& k) {
        const double at_node = lattice_sum(k, dr, 0, 0, 0);
        const double at_centre = lattice_sum(k, dr, 0.5 * dr, 0.5 * dr, 0.5 * dr);
        std::printf("lattice sum %-8s alpha=%.3f: node %.6f  cell centre %.6f\n",
                    std::string(sph::kernel_name(name)).c_str(), alpha, at_node, at_centre);
        const double tol = (name == sph::KernelName::Wendland && alpha < 1.1) ? 0.04 : 0.015;
        EXPECT_NEAR(at_node, 1.0, tol);
        EXPECT_NEAR(at_centre, 1.0, tol);
      });
}
