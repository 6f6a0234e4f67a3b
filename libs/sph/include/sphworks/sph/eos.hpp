#pragma once
// Equation of state of WCSPH (design §5, Lee et al. 2010 eq. 3 with its erratum) and the
// hydrostatic initial density (design §5 "Initial state"; docs/wcsph.md).
//
//   Tait:  p = B [(rho/rho0)^gamma - 1],  B = rho0 c0^2 / gamma   (the paper's eq. 3 prints c0
//          without the square; B must have the units of a pressure, so the square is right).
//   inverse: rho = rho0 (1 + p/B)^(1/gamma), defined for p > -B.
//
// Hydrostatic density. The exact still-water state of the continuous equations solves
// dp/dd = rho(p) g with d the depth below the free surface (p = 0 there). With rho(p) from the
// inverse Tait law, P = 1 + p/B obeys P^(-1/gamma) dP = (rho0 g / B) dd, hence
//     rho_H(d) = rho0 [1 + ((gamma-1)/gamma) rho0 g d / B]^(1/(gamma-1))        (exact)
// and p(rho_H(d)) = integral of rho g dd. The common shortcut (DualSPHysics, Fourtakas et al.
// 2019) takes p = rho0 g d and inverts Tait: rho = rho0 (1 + rho0 g d/B)^(1/gamma). The two
// differ by rho0 (g d/c0^2)^2 / 2 to leading order (5e-5 rho0 at the bottom of a tank with
// c0 = 10 sqrt(gH)), far below the weak-compressibility error, but only the exact one balances grad p = rho g
// identically; it is the default here, the shortcut is hydrostatic_density_linear().
#include <cmath>

namespace sphworks::sph {

struct Tait {
  double rho0;       ///< reference density, kg/m^3
  double c0;         ///< numerical speed of sound, m/s
  double gamma = 7;  ///< polytropic exponent

  double B() const { return rho0 * c0 * c0 / gamma; }

  /// p(rho), Pa.
  double pressure(double rho) const { return B() * (power(rho / rho0) - 1.0); }
  /// rho(p), the inverse of pressure(); NaN for p <= -B (no density gives that tension).
  double density(double p) const { return rho0 * std::pow(1.0 + p / B(), 1.0 / gamma); }
  /// Sound speed c(rho) = sqrt(dp/drho) = c0 (rho/rho0)^((gamma-1)/2).
  double sound_speed(double rho) const { return c0 * std::pow(rho / rho0, 0.5 * (gamma - 1.0)); }

 private:
  // gamma = 7 is the only value the presets use: multiply instead of calling pow per particle.
  double power(double x) const {
    if (gamma == 7.0) {
      const double x2 = x * x;
      return x2 * x2 * x2 * x;
    }
    return std::pow(x, gamma);
  }
};

/// Exact hydrostatic density at `depth` (m, positive below the free surface; negative above it)
/// under gravity magnitude g (m/s^2): the solution of dp/dd = rho(p) g, p(0) = 0 (see above).
inline double hydrostatic_density(const Tait& eos, double g, double depth) {
  const double x = (eos.gamma - 1.0) / eos.gamma * eos.rho0 * g * depth / eos.B();
  return eos.rho0 * std::pow(1.0 + x, 1.0 / (eos.gamma - 1.0));
}

/// The shortcut p = rho0 g depth, inverted by Tait (DualSPHysics's initial density).
inline double hydrostatic_density_linear(const Tait& eos, double g, double depth) {
  return eos.density(eos.rho0 * g * depth);
}

}  // namespace sphworks::sph
