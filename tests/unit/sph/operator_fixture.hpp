#pragma once
// Set-up shared by the SPH operator tests (test_sph_operators): particles on a cubic lattice of
// spacing kDr (nodes at (i + 0.5) kDr, mass rho0 kDr^3, density rho0, at rest), lattice blocks of
// them, a box with its cell grid (cell edge = kernel support) holding the cell-sorted particles,
// and the kernels and alphas the checks run over. The tests pull it in with
// `using namespace sphworks::test;`.
#include "sphworks/core/particle_set.hpp"
#include "sphworks/spatial/cell_grid.hpp"
#include "sphworks/sph/kernels.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstddef>
#include <utility>

namespace sphworks::test {

using sphworks::Kind;
using sphworks::ParticleSet;
using sphworks::Vec3;
using sphworks::spatial::Box;
using sphworks::spatial::CellGrid;
namespace sph = sphworks::sph;

inline constexpr double kDr = 0.01;
inline constexpr double kRho0 = 1000.0;

// Appends one particle at lattice node (i, j, k) + offset (in units of kDr): position
// (i + 0.5, j + 0.5, k + 0.5) kDr, mass rho0 kDr^3, density rho0, at rest.
inline void add(ParticleSet& ps, int i, int j, int k, Kind kind,
                const Vec3& offset = Vec3::Zero()) {
  const std::size_t n = ps.size();
  ps.resize(n + 1);
  ps.id[n] = n;
  ps.kind[n] = kind;
  ps.position[n] = (Vec3(i + 0.5, j + 0.5, k + 0.5) + offset) * kDr;
  ps.velocity[n] = Vec3::Zero();
  ps.mass[n] = kRho0 * kDr * kDr * kDr;
  ps.density[n] = kRho0;
  ps.pressure[n] = 0;
}

// Lattice block of nodes [x0, x1) x [y0, y1) x [z0, z1).
inline void add_block(ParticleSet& ps, int x0, int x1, int y0, int y1, int z0, int z1,
                      Kind kind) {
  for (int k = z0; k < z1; ++k)
    for (int j = y0; j < y1; ++j)
      for (int i = x0; i < x1; ++i) add(ps, i, j, k, kind);
}

// An n x n x n block of fluid over a floor: one wall layer (z in [-dr, 0]) and two fictitious
// layers under it, all on the lattice.
inline void add_block_over_floor(ParticleSet& ps, int n) {
  add_block(ps, 0, n, 0, n, 0, n, Kind::Fluid);
  add_block(ps, 0, n, 0, n, -1, 0, Kind::Wall);
  add_block(ps, 0, n, 0, n, -3, -1, Kind::Fictitious);
}

// A cell grid and the particles sorted into it.
struct Lattice {
  CellGrid grid;
  ParticleSet ps;
};

// Box [lo, hi] kDr per axis, cell edge = support, particles cell-sorted.
inline Lattice make_setup(ParticleSet ps, const Vec3& lo, const Vec3& hi,
                          std::array<bool, 3> periodic, double support) {
  Box box;
  box.lo = lo * kDr;
  box.hi = hi * kDr;
  box.periodic = periodic;
  Lattice s{CellGrid(box, support), std::move(ps)};
  const auto res = sphworks::spatial::sort_particles(s.grid, s.ps, false);
  EXPECT_TRUE(res.permuted);
  EXPECT_TRUE(res.outside_ids.empty());
  return s;
}

// Lattice index of a coordinate (nodes at (i + 0.5) kDr).
inline int node(double x) { return static_cast<int>(std::floor(x / kDr)); }

// The kernels and alphas of the design's checks (h = alpha kDr).
template <class F>
void for_each_test_kernel(F&& f) {
  f(sph::QuarticKernel(1.5 * kDr), "quartic a=1.5");
  f(sph::CubicKernel(1.0 * kDr), "cubic a=1.0");
  f(sph::CubicKernel(1.3 * kDr), "cubic a=1.3");
  f(sph::WendlandKernel(1.3 * kDr), "wendland a=1.3");
  f(sph::WendlandKernel(2.0 * kDr), "wendland a=2.0");
}

}  // namespace sphworks::test
