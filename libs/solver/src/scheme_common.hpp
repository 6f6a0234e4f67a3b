#pragma once
// Pieces both schemes (wcsph.cpp, isph.cpp) build on: the grid's box, the hydrostatic part of
// gravity, side-array gathers.
#include "sphworks/solver/settings.hpp"
#include "sphworks/solver/state.hpp"
#include "sphworks/spatial/cell_grid.hpp"
#include "sphworks/sph/kernels.hpp"

#include <algorithm>
#include <span>
#include <vector>

namespace sphworks::solver::detail {

// v[i] = v[order[i]] for every i of order (the particles' permute, for a side array); tmp is
// reused storage.
template <class T>
void gather(std::vector<T>& v, std::span<const std::size_t> order, std::vector<T>& tmp) {
  tmp.resize(order.size());
  for (std::size_t i = 0; i < order.size(); ++i) tmp[i] = v[order[i]];
  v.swap(tmp);
}

inline double support_of(const Settings& s) {
  return sph::with_kernel(s.physics.kernel, s.h(), [](const auto& k) { return k.support(); });
}

// The domain, grown on non-periodic axes to hold the boundary particles (which never move)
// plus one kernel support. It depends on the domain and the walls only, not on where the fluid
// is: a run resumed from a checkpoint gets the same grid, hence the same pair order, bit for bit.
inline spatial::Box grid_box(const Settings& s, const SimState& st) {
  spatial::Box box;
  box.lo = s.domain.min;
  box.hi = s.domain.max;
  const double margin = support_of(s);
  for (int k = 0; k < 3; ++k) {
    box.periodic[k] = s.domain.periodic(k);
    if (box.periodic[k]) continue;
    for (std::size_t i = 0; i < st.particles.size(); ++i) {
      if (st.particles.kind[i] == Kind::Fluid) continue;
      box.lo[k] = std::min(box.lo[k], st.particles.position[i][k]);
      box.hi[k] = std::max(box.hi[k], st.particles.position[i][k]);
    }
    box.lo[k] -= margin;
    box.hi[k] += margin;
  }
  return box;
}

// The part of gravity that a still state balances: components along periodic axes drive a
// flow (a Poiseuille channel) and have no hydrostatic pressure.
inline Vec3 hydrostatic_gravity(const Settings& s) {
  Vec3 g = s.physics.gravity;
  for (int k = 0; k < 3; ++k)
    if (s.domain.periodic(k)) g[k] = 0;
  return g;
}

// Elevation along -g (z for the usual gravity); z when there is no gravity.
inline Vec3 up_direction(const Vec3& g) {
  const double n = g.norm();
  return n > 0 ? Vec3(-g / n) : Vec3(0, 0, 1);
}


}  // namespace sphworks::solver::detail
