// Settings for the small in-process WCSPH cases of the validation tests (conservation, the
// dynamic boundary): no preset, Wendland alpha 1.5, c0 = 10 m/s, no gravity, open faces, one
// thread (a thousand particles: threads would only wait on each other).
#pragma once

#include "sphworks/solver/settings.hpp"

namespace sphworks::solver {

inline Settings small_wcsph_settings(double dr, const Vec3& lo, const Vec3& hi) {
  Settings s;
  s.dr = dr;
  s.physics.preset = "none";
  s.physics.kernel = sph::KernelName::Wendland;
  s.physics.alpha = 1.5;
  s.physics.c0 = 10;
  s.physics.gravity = Vec3::Zero();
  s.physics.nu = 1e-6;
  s.physics.laminar_factor = 20;
  s.domain.min = lo;
  s.domain.max = hi;
  s.domain.faces.fill(FacePolicy::Open);
  s.threads = 1;
  return s;
}

}  // namespace sphworks::solver
