// Kernels of design §5 (issue 4, first acceptance item): normalisation by adaptive quadrature,
// interior lattice sums against an independent long-double reference, gradient antisymmetry,
// compact support, continuity at the spline knots, derivative against finite differences.
// The lattice-sum table in docs/kernels.md is what Kernels.LatticeSumsMatchLongDoubleReference
// prints (run: build-kernels/tests/unit/test_sph_kernels --gtest_filter='*LatticeSums*').
#include "sphworks/sph/kernels.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <string>
#include <vector>

namespace sph = sphworks::sph;

namespace {

constexpr std::array<sph::KernelName, 3> kAll{sph::KernelName::Quartic, sph::KernelName::Cubic,
                                              sph::KernelName::Wendland};

std::string nm(sph::KernelName k) { return std::string(sph::kernel_name(k)); }

// Knots of each spline in units of h (0 and the support included): the integrand is one
// polynomial between consecutive knots, so adaptive quadrature splits there.
std::vector<double> knots_q(sph::KernelName k) {
  switch (k) {
    case sph::KernelName::Quartic: return {0.0, 0.5, 1.5, 2.5};
    case sph::KernelName::Cubic: return {0.0, 1.0, 2.0};
    case sph::KernelName::Wendland: return {0.0, 2.0};
  }
  return {};
}

// Adaptive Simpson with Richardson extrapolation (Lyness): a panel is accepted when the two
// half-panel estimates differ from the whole by less than 15 eps. Simpson is not exact for the
// degree-6 integrands, so the recursion really refines; `evals` counts the calls.
template <class F>
double simpson_step(const F& f, double a, double b, double fa, double fm, double fb, double whole,
                    double eps, int depth, long& evals) {
  const double m = 0.5 * (a + b), lm = 0.5 * (a + m), rm = 0.5 * (m + b);
  const double flm = f(lm), frm = f(rm);
  evals += 2;
  const double left = (m - a) / 6 * (fa + 4 * flm + fm), right = (b - m) / 6 * (fm + 4 * frm + fb);
  const double delta = left + right - whole;
  if (depth <= 0 || std::abs(delta) <= 15 * eps) return left + right + delta / 15;
  return simpson_step(f, a, m, fa, flm, fm, left, 0.5 * eps, depth - 1, evals) +
         simpson_step(f, m, b, fm, frm, fb, right, 0.5 * eps, depth - 1, evals);
}

template <class F>
double adaptive_simpson(const F& f, double a, double b, double eps, long& evals) {
  const double fa = f(a), fm = f(0.5 * (a + b)), fb = f(b);
  evals += 3;
  return simpson_step(f, a, b, fa, fm, fb, (b - a) / 6 * (fa + 4 * fm + fb), eps, 40, evals);
}

// ---- Independent long-double reference, written from the closed forms of design §5 (not the
// kernel types, and where possible in another algebraic form: the cubic as the B-spline
// difference (2-q)^3/4 - (1-q)^3). Returns {W, dW/dr} at r for smoothing length h.
using LD = long double;
constexpr LD kPiL = std::numbers::pi_v<long double>;

std::array<LD, 2> ref_kernel(sph::KernelName k, LD r, LD h) {
  const LD q = r / h;
  auto pos = [](LD x) { return x > 0 ? x : LD(0); };  // truncated power base (x)_+
  switch (k) {
    case sph::KernelName::Quartic: {
      const LD s = 1 / (20 * kPiL * h * h * h);
      const LD a = pos(2.5L - q), b = pos(1.5L - q), c = pos(0.5L - q);
      const LD w = a * a * a * a - 5 * b * b * b * b + 10 * c * c * c * c;
      const LD dw = -4 * (a * a * a - 5 * b * b * b + 10 * c * c * c);
      return {s * w, s * dw / h};
    }
    case sph::KernelName::Cubic: {
      const LD s = 1 / (kPiL * h * h * h);
      const LD a = pos(2 - q), b = pos(1 - q);
      return {s * (a * a * a / 4 - b * b * b), s * (-3 * a * a / 4 + 3 * b * b) / h};
    }
    case sph::KernelName::Wendland: {
      const LD s = 21 / (16 * kPiL * h * h * h);
      const LD t = pos(1 - q / 2);
      return {s * t * t * t * t * (2 * q + 1), s * (-5 * q * t * t * t) / h};
    }
  }
  return {0, 0};
}

struct LatticeResult {
  LD sum = 0;               // sum_b W(|x - x_b|) dr^3
  std::array<LD, 3> grad{};  // sum_b grad_x W dr^3
  LD grad_scale = 0;        // sum_b |grad_x W| dr^3, the scale the gradient sum cancels from
};

// Nodes i*dr with |x - node| possibly inside `support`, visited in one fixed order (i, j, k
// ascending); `eval(r)` gives {W, dW}. Both the double and the long-double sums use it.
template <class T, class Eval>
LatticeResult lattice(const std::array<T, 3>& x, T dr, T support, const Eval& eval) {
  std::array<int, 3> lo{}, hi{};
  for (int d = 0; d < 3; ++d) {
    lo[d] = static_cast<int>(std::floor(static_cast<double>((x[d] - support) / dr))) - 1;
    hi[d] = static_cast<int>(std::ceil(static_cast<double>((x[d] + support) / dr))) + 1;
  }
  T s = 0, gs = 0;
  std::array<T, 3> g{};
  for (int i = lo[0]; i <= hi[0]; ++i)
    for (int j = lo[1]; j <= hi[1]; ++j)
      for (int k = lo[2]; k <= hi[2]; ++k) {
        const std::array<T, 3> d{x[0] - i * dr, x[1] - j * dr, x[2] - k * dr};
        const T r = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
        const auto [w, dw] = eval(r);
        s += w;
        if (r > 0) {
          for (int c = 0; c < 3; ++c) g[c] += dw * d[c] / r;
          gs += std::abs(dw);
        }
      }
  const T v = dr * dr * dr;
  return {LD(s * v), {LD(g[0] * v), LD(g[1] * v), LD(g[2] * v)}, LD(gs * v)};
}

// grad_a W_ab = w'(|r_ab|) r_ab / |r_ab|, the form a pair loop uses.
template <class K>
std::array<double, 3> grad_ab(const K& k, const std::array<double, 3>& a,
                              const std::array<double, 3>& b) {
  const std::array<double, 3> d{a[0] - b[0], a[1] - b[1], a[2] - b[2]};
  const double r = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
  const double f = r > 0 ? k.dW(r) / r : 0.0;
  return {f * d[0], f * d[1], f * d[2]};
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

TEST(Kernels, DispatcherPicksTheNamedType) {
  EXPECT_EQ(sph::with_kernel(sph::KernelName::Quartic, 1.0, [](auto k) { return k.name; }),
            sph::KernelName::Quartic);
  EXPECT_EQ(sph::with_kernel(sph::KernelName::Cubic, 1.0, [](auto k) { return k.name; }),
            sph::KernelName::Cubic);
  EXPECT_EQ(sph::with_kernel(sph::KernelName::Wendland, 1.0, [](auto k) { return k.name; }),
            sph::KernelName::Wendland);
}

// The integrator itself first, on integrands with known integrals (one smooth, one a
// polynomial of the kernels' degree), so a wrong quadrature cannot pass the kernel check.
TEST(Kernels, AdaptiveSimpsonIsAccurate) {
  long evals = 0;
  EXPECT_NEAR(adaptive_simpson([](double x) { return std::sin(x); }, 0.0, std::numbers::pi,
                               1e-13, evals),
              2.0, 1e-12);
  EXPECT_NEAR(adaptive_simpson([](double x) { return std::pow(x, 6); }, 0.0, 1.0, 1e-13, evals),
              1.0 / 7.0, 1e-13);
  EXPECT_GT(evals, 100);  // it refined (Simpson alone is wrong for both)
}

// 4 pi int_0^R r^2 W(r) dr = 1 to 1e-10, by adaptive Simpson on each knot interval.
TEST(Kernels, NormalisedByAdaptiveQuadrature) {
  for (double h : {0.5, 1.0, 2.7})
    for (auto name : kAll)
      sph::with_kernel(name, h, [&](const auto& k) {
        const auto kq = knots_q(name);
        ASSERT_DOUBLE_EQ(kq.back() * h, k.support());
        long evals = 0;
        double total = 0;
        for (std::size_t i = 0; i + 1 < kq.size(); ++i)
          total += adaptive_simpson(
              [&](double r) { return 4.0 * std::numbers::pi * r * r * k.W(r); }, kq[i] * h,
              kq[i + 1] * h, 1e-13, evals);
        EXPECT_NEAR(total, 1.0, 1e-10) << nm(name) << " h=" << h << " (" << evals << " evals)";
      });
}

TEST(Kernels, CompactSupportPositiveMonotone) {
  for (auto name : kAll)
    sph::with_kernel(name, 0.5, [&](const auto& k) {
      const double R = k.support();
      EXPECT_EQ(k.W(1.5 * R), 0.0);
      EXPECT_EQ(k.dW(1.5 * R), 0.0);
      EXPECT_LT(k.W(R * (1 - 1e-3)), 1e-8 * k.W(0));  // continuous to zero at the support
      EXPECT_GT(k.W(R * (1 - 1e-3)), 0.0);
      EXPECT_EQ(k.dW(0.0), 0.0);  // smooth at the origin
      double prev = k.W(0);
      for (int i = 1; i < 4000; ++i) {  // open interval (0, R)
        const double r = R * i / 4000.0, w = k.W(r);
        EXPECT_GT(w, 0.0) << nm(name) << " r=" << r;
        EXPECT_LE(w, prev) << nm(name) << " not decreasing at r=" << r;
        EXPECT_LT(k.dW(r), 0.0) << nm(name) << " r=" << r;
        prev = w;
      }
    });
}

// W(support()) and dW(support()) are exactly 0 for any h, including those where
// (factor*h)/h rounds below the factor (about 2% of h values for the quartic's 2.5).
TEST(Kernels, ExactlyZeroAtTheSupportForAnyH) {
  std::mt19937_64 rng(20240604);
  std::uniform_real_distribution<double> u(-8.0, 3.0);
  for (int n = 0; n < 20000; ++n) {
    const double h = std::pow(10.0, u(rng) / 2);
    for (auto name : kAll)
      sph::with_kernel(name, h, [&](const auto& k) {
        ASSERT_EQ(k.W(k.support()), 0.0) << nm(name) << " h=" << h;
        ASSERT_EQ(k.dW(k.support()), 0.0) << nm(name) << " h=" << h;
      });
  }
}

// W and dW are continuous at the interior knots (quartic 0.5h, 1.5h; cubic h): the one-sided
// values a few ulps apart agree to rounding.
TEST(Kernels, ContinuousAtTheKnots) {
  const double h = 0.37;
  for (auto name : kAll)
    sph::with_kernel(name, h, [&](const auto& k) {
      const auto kq = knots_q(name);
      const double w0 = k.W(0), d0 = std::abs(k.dW(0.5 * h));
      for (std::size_t i = 1; i + 1 < kq.size(); ++i) {
        const double r = kq[i] * h, lo = r * (1 - 1e-13), hi = r * (1 + 1e-13);
        EXPECT_NEAR(k.W(lo), k.W(hi), 1e-12 * w0) << nm(name) << " knot q=" << kq[i];
        EXPECT_NEAR(k.dW(lo), k.dW(hi), 1e-12 * d0) << nm(name) << " knot q=" << kq[i];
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
        EXPECT_NEAR(k.dW(r), fd, 1e-6 * scale) << nm(name) << " r=" << r;
      }
    });
}

// grad_a W_ab = -grad_b W_ab bitwise for random pairs inside and across the support.
TEST(Kernels, GradientAntisymmetric) {
  std::mt19937_64 rng(7);
  for (auto name : kAll)
    sph::with_kernel(name, 0.0275, [&](const auto& k) {
      std::uniform_real_distribution<double> u(-k.support(), k.support());
      int inside = 0;
      for (int n = 0; n < 5000; ++n) {
        const std::array<double, 3> a{1.3 + u(rng), -0.2 + u(rng), 0.7 + u(rng)};
        const std::array<double, 3> b{1.3 + u(rng), -0.2 + u(rng), 0.7 + u(rng)};
        const auto ga = grad_ab(k, a, b), gb = grad_ab(k, b, a);
        for (int c = 0; c < 3; ++c) ASSERT_EQ(ga[c], -gb[c]) << nm(name) << " pair " << n;
        if (ga[0] != 0.0) ++inside;
      }
      EXPECT_GT(inside, 500) << "too few pairs inside the support to mean anything";
    });
}

// Interior lattice sums sum_b W dr^3 and sum_b grad W dr^3 at a node, a cell centre and a
// generic point, per kernel and alpha = h/dr: the kernel types in double against the long-double
// reference to 1e-12 relative (the gradient relative to sum |grad W| dr^3, from which it
// cancels). The gradient vanishes at the node and the cell centre by symmetry. The physical
// deviation |sum - 1| is printed (docs/kernels.md) and bounded: within 1.5%, except Wendland at
// alpha = 1, for which h = dr is too narrow (within 4%).
TEST(Kernels, LatticeSumsMatchLongDoubleReference) {
  const double dr = 0.01;
  const std::array<std::array<double, 3>, 3> points{
      {{0, 0, 0}, {0.5 * dr, 0.5 * dr, 0.5 * dr}, {0.3137 * dr, 0.1729 * dr, 0.4471 * dr}}};
  std::printf("| kernel | alpha | node abs(S-1) | cell centre abs(S-1) | generic abs(S-1) | "
              "generic abs(sum grad W)*h | double vs long double |\n"
              "|---|---|---|---|---|---|---|\n");
  for (auto name : kAll)
    for (double alpha : {1.0, 1.3, 1.5, 1.732, 2.0})
      sph::with_kernel(name, alpha * dr, [&](const auto& k) {
        std::array<double, 3> err{};
        double grad_generic = 0, worst_rel = 0;
        for (std::size_t p = 0; p < points.size(); ++p) {
          const auto& x = points[p];
          const auto got = lattice<double>(x, dr, k.support(), [&](double r) {
            return std::array<double, 2>{k.W(r), k.dW(r)};
          });
          const LD hl = LD(alpha) * LD(dr);
          const LD supl = LD(k.kSupportFactor) * hl;
          const auto ref = lattice<LD>({LD(x[0]), LD(x[1]), LD(x[2])}, LD(dr), supl,
                                       [&](LD r) { return ref_kernel(name, r, hl); });
          const std::string what = nm(name) + " alpha=" + std::to_string(alpha) +
                                   " point " + std::to_string(p);
          EXPECT_LE(std::abs(got.sum - ref.sum), 1e-12L * ref.sum) << what;
          worst_rel = std::max(worst_rel, static_cast<double>(std::abs(got.sum - ref.sum) / ref.sum));
          LD gnorm = 0;
          for (int c = 0; c < 3; ++c) {
            EXPECT_LE(std::abs(got.grad[c] - ref.grad[c]), 1e-12L * ref.grad_scale) << what;
            gnorm += got.grad[c] * got.grad[c];
          }
          gnorm = std::sqrt(gnorm);
          if (p < 2) {
            EXPECT_LE(gnorm, 1e-13L * ref.grad_scale) << what << " (symmetry)";
          }
          if (p == 2) grad_generic = static_cast<double>(gnorm) * k.h;
          err[p] = static_cast<double>(std::abs(got.sum - 1));
          const double tol = (name == sph::KernelName::Wendland && alpha < 1.1) ? 0.04 : 0.015;
          EXPECT_LE(err[p], tol) << what;
        }
        std::printf("| %s | %.3f | %.3e | %.3e | %.3e | %.3e | %.1e |\n", nm(name).c_str(),
                    alpha, err[0], err[1], err[2], grad_generic, worst_rel);
      });
}
