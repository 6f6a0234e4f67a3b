#pragma once
// SPH smoothing kernels in 3-D (design §5), as small value types: W(r) and its radial
// derivative w'(r) = dW/dr, so that grad_a W_ab = w'(r_ab) e_ab. No virtual call per pair: a
// pair loop is instantiated once per kernel type through with_kernel().
//
//   quartic spline ("4th order" of Lee et al. 2010), support 2.5h, sigma = 1/(20 pi h^3):
//     W = sigma [(2.5-q)^4 - 5(1.5-q)^4 + 10(0.5-q)^4], each bracket term dropped where its
//     base is negative; w' = -(1/(5 pi h^4)) [(2.5-q)^3 - 5(1.5-q)^3 + 10(0.5-q)^3] (eq. 15).
//   cubic spline (M4, "3rd order"), support 2h, sigma = 1/(pi h^3):
//     W = sigma (1 - 1.5q^2 + 0.75q^3) for q < 1, sigma 0.25(2-q)^3 for 1 <= q < 2.
//   Wendland C2, support 2h, sigma = 21/(16 pi h^3): W = sigma (1-q/2)^4 (2q+1).
// Each integrates to 1 over R^3 and vanishes (with its derivative) at the support radius.
#include <algorithm>
#include <numbers>
#include <optional>
#include <string_view>
#include <utility>

namespace sphworks::sph {

enum class KernelName { Quartic, Cubic, Wendland };

inline constexpr std::string_view kernel_name(KernelName k) {
  switch (k) {
    case KernelName::Quartic: return "quartic";
    case KernelName::Cubic: return "cubic";
    case KernelName::Wendland: return "wendland";
  }
  return "unknown";
}

/// "quartic", "cubic" or "wendland" (the case-file spelling); nullopt for anything else, so
/// the caller can name the file and the key in its error message.
inline constexpr std::optional<KernelName> parse_kernel_name(std::string_view s) {
  if (s == "quartic") return KernelName::Quartic;
  if (s == "cubic") return KernelName::Cubic;
  if (s == "wendland") return KernelName::Wendland;
  return std::nullopt;
}

/// Quartic spline, support 2.5h.
struct QuarticKernel {
  static constexpr KernelName name = KernelName::Quartic;
  static constexpr double kSupportFactor = 2.5;  ///< support radius / h
  double h;
  double sigma;      ///< 1/(20 pi h^3)
  double dw_factor;  ///< -4 sigma / h, once: a pair loop would divide again for every pair

  explicit constexpr QuarticKernel(double h_)
      : h(h_), sigma(1.0 / (20.0 * std::numbers::pi * h_ * h_ * h_)), dw_factor(-4.0 * sigma / h) {}
  constexpr double support() const { return kSupportFactor * h; }

  // The cut-off also tests r against support(): (2.5h)/h rounds below 2.5 for about 2% of h
  // values, which left W(support()) and dW(support()) at ~1e-55 instead of exactly 0.
  constexpr double W(double r) const {
    const double q = r / h;
    if (q >= 2.5 || r >= support()) return 0.0;
    double s = p4(2.5 - q);
    if (q < 1.5) s -= 5.0 * p4(1.5 - q);
    if (q < 0.5) s += 10.0 * p4(0.5 - q);
    return sigma * s;
  }
  /// dW/dr (<= 0).
  constexpr double dW(double r) const {
    if (r / h >= 2.5 || r >= support()) return 0.0;
    return dW_lanes(r);
  }
  /// dW inside the support, without branches (SIMD pair loops take it directly): the inner
  /// pieces enter through max(., 0), so a piece that is off adds an exact zero.
  constexpr double dW_lanes(double r) const {
    const double q = r / h;
    double s = p3(2.5 - q);
    s -= 5.0 * p3(std::max(1.5 - q, 0.0));
    s += 10.0 * p3(std::max(0.5 - q, 0.0));
    return dw_factor * s;
  }

 private:
  static constexpr double p3(double x) { return x * x * x; }
  static constexpr double p4(double x) { return (x * x) * (x * x); }
};

/// Cubic spline (M4), support 2h.
struct CubicKernel {
  static constexpr KernelName name = KernelName::Cubic;
  static constexpr double kSupportFactor = 2.0;
  double h;
  double sigma;  ///< 1/(pi h^3)

  explicit constexpr CubicKernel(double h_) : h(h_), sigma(1.0 / (std::numbers::pi * h_ * h_ * h_)) {}
  constexpr double support() const { return kSupportFactor * h; }

  constexpr double W(double r) const {
    const double q = r / h;
    if (q >= 2.0) return 0.0;
    if (q < 1.0) return sigma * (1.0 - 1.5 * q * q + 0.75 * q * q * q);
    const double t = 2.0 - q;
    return sigma * 0.25 * t * t * t;
  }
  constexpr double dW(double r) const { return r / h >= 2.0 ? 0.0 : dW_lanes(r); }
  /// dW inside the support, without branches (SIMD pair loops take it directly).
  constexpr double dW_lanes(double r) const {
    const double q = r / h;
    const double t = 2.0 - q;
    const double inner = sigma / h * (-3.0 * q + 2.25 * q * q), outer = -0.75 * sigma / h * t * t;
    return q < 1.0 ? inner : outer;
  }
};

/// Wendland C2, support 2h.
struct WendlandKernel {
  static constexpr KernelName name = KernelName::Wendland;
  static constexpr double kSupportFactor = 2.0;
  double h;
  double sigma;  ///< 21/(16 pi h^3)

  explicit constexpr WendlandKernel(double h_)
      : h(h_), sigma(21.0 / (16.0 * std::numbers::pi * h_ * h_ * h_)) {}
  constexpr double support() const { return kSupportFactor * h; }

  constexpr double W(double r) const {
    const double q = r / h;
    if (q >= 2.0) return 0.0;
    const double t = 1.0 - 0.5 * q;
    return sigma * (t * t) * (t * t) * (2.0 * q + 1.0);
  }
  /// d/dq [(1-q/2)^4 (2q+1)] = -5 q (1-q/2)^3.
  constexpr double dW(double r) const { return r / h >= 2.0 ? 0.0 : dW_lanes(r); }
  /// dW inside the support, without branches (SIMD pair loops take it directly).
  constexpr double dW_lanes(double r) const {
    const double q = r / h;
    const double t = 1.0 - 0.5 * q;
    return -5.0 * sigma / h * q * t * t * t;
  }
};

/// Calls f(kernel) with the kernel value type named by `k` at smoothing length h, so the body
/// of f is compiled once per kernel type (the dispatch happens once, not per pair).
template <class F>
decltype(auto) with_kernel(KernelName k, double h, F&& f) {
  switch (k) {
    case KernelName::Cubic: return std::forward<F>(f)(CubicKernel(h));
    case KernelName::Wendland: return std::forward<F>(f)(WendlandKernel(h));
    case KernelName::Quartic: break;
  }
  return std::forward<F>(f)(QuarticKernel(h));
}

}  // namespace sphworks::sph
