#pragma once
// Free-surface detection by the divergence of position (design §5 ISPH eq. 27, Lee et al. 2010;
// docs/wcsph.md "Free-surface detection"):
//
//   div r_a = -sum_b V_b r_ab . grad_a W_ab,   V_b = m_b / rho_b,
//
// for each fluid particle a, the sum over all neighbours b (fluid, wall and fictitious: a wall
// closes the kernel support just like fluid does). In the continuum it is 3; on a lattice it is
// the lattice value interior_divergence(kernel, dr), and it drops to about half of that on a flat
// free surface, where the support is truncated. A fluid particle is flagged as free surface when
//
//   div r_a < fraction * interior_divergence(kernel, dr).
//
// The paper's 2.4 is 0.8 of 3. A fixed 0.8 does not flag exactly one layer for every kernel and
// alpha (design §5): the second layer's edges and corners of a block also fall below it when the
// support is wide (quartic alpha = 1.5, Wendland alpha = 2), and no single fraction works for
// every kernel (cubic alpha = 1 needs > 0.732, quartic alpha = 1.5 < 0.692). The default
// (fraction = 0) is therefore the per-kernel value of surface_fraction(): the midpoint between the
// outer layer's largest ratio (a flat face) and the second layer's smallest (the corner of a
// block, three truncated faces; or its edge where even that window is empty, Wendland alpha = 2).
// Numbers in docs/wcsph.md.
//
// Gather (spatial::for_each_neighbour): bit-identical for any thread count.
#include "sphworks/core/error.hpp"
#include "sphworks/core/particle_set.hpp"
#include "sphworks/spatial/cell_grid.hpp"
#include "sphworks/spatial/pair_loop.hpp"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

namespace sphworks::sph {

namespace detail {

/// -sum over the simple-cubic lattice of spacing dr (volume dr^3) of r_ab . grad_a W_ab for the
/// particle at the origin, with the lattice truncated per axis k: t[k] < 0 keeps the whole axis,
/// t[k] >= 0 keeps the offsets i >= -t[k] only (the particle then sits in layer t[k] of a free
/// face normal to axis k). Direct sum over the support, no grid.
template <class K>
double lattice_divergence(const K& kernel, double dr, const int (&t)[3]) {
  const int R = static_cast<int>(std::ceil(kernel.support() / dr)) + 1;
  double s = 0;
  for (int i = -R; i <= R; ++i)
    for (int j = -R; j <= R; ++j)
      for (int k = -R; k <= R; ++k) {
        if (i == 0 && j == 0 && k == 0) continue;
        if ((t[0] >= 0 && i < -t[0]) || (t[1] >= 0 && j < -t[1]) || (t[2] >= 0 && k < -t[2]))
          continue;
        const double r = dr * std::sqrt(static_cast<double>(i * i + j * j + k * k));
        s += r * kernel.dW(r);  // r_ab . grad_a W_ab = r w'(r)
      }
  return -dr * dr * dr * s;
}

}  // namespace detail

/// div r on the infinite simple-cubic lattice of spacing dr with V = dr^3 (direct lattice sum).
template <class K>
double interior_divergence(const K& kernel, double dr) {
  return detail::lattice_divergence(kernel, dr, {-1, -1, -1});
}

/// The ratios div r / interior of a still lattice near a free face that decide the fraction.
struct SurfaceWindow {
  double outer_face;    ///< layer 0 of a flat face (the largest ratio of the outer layer)
  double second_face;   ///< layer 1 under a flat face
  double second_edge;   ///< layer 1 at an edge (two faces)
  double second_corner; ///< layer 1 at a corner (three faces; the smallest of the second layer)
};

template <class K>
SurfaceWindow surface_window(const K& kernel, double dr) {
  const double d = interior_divergence(kernel, dr);
  return {detail::lattice_divergence(kernel, dr, {0, -1, -1}) / d,
          detail::lattice_divergence(kernel, dr, {1, -1, -1}) / d,
          detail::lattice_divergence(kernel, dr, {1, 1, -1}) / d,
          detail::lattice_divergence(kernel, dr, {1, 1, 1}) / d};
}

/// The default fraction for this kernel and spacing: the midpoint of (outer_face, second_corner)
/// when that window is open (a still block then flags exactly its outer layer), else of
/// (outer_face, second_edge) (the 8 second-layer corners of a block are flagged too), else of
/// (outer_face, second_face).
template <class K>
double surface_fraction(const K& kernel, double dr) {
  const SurfaceWindow w = surface_window(kernel, dr);
  if (w.second_corner > w.outer_face) return 0.5 * (w.outer_face + w.second_corner);
  if (w.second_edge > w.outer_face) return 0.5 * (w.outer_face + w.second_edge);
  return 0.5 * (w.outer_face + w.second_face);
}

struct FreeSurfaceParams {
  double dr = 0;        ///< lattice spacing of the particles, m (required)
  double fraction = 0;  ///< threshold relative to interior_divergence; 0: surface_fraction()
  /// The absolute threshold on div r used with this kernel.
  template <class K>
  double threshold(const K& kernel) const {
    const double f = fraction > 0 ? fraction : surface_fraction(kernel, dr);
    return f * interior_divergence(kernel, dr);
  }
};

/// div r of every fluid particle into div_out (size ps.size(); 0 for non-fluid particles), summed
/// over all neighbours (fluid and boundary). The grid must be built on ps.position. wet_fluid:
/// the grid's cells wet where they hold a fluid particle, or null (the same results).
template <class K>
void position_divergence(const K& kernel, const spatial::CellGrid& grid, const ParticleSet& ps,
                         std::span<double> div_out, int threads = 0,
                         const spatial::ActiveCells* wet_fluid = nullptr) {
  const std::size_t n = ps.size();
  if (div_out.size() != n)
    throw Error("position_divergence: div_out has " + std::to_string(div_out.size()) +
                " entries for " + std::to_string(n) + " particles");
  const Kind* kind = ps.kind.data();
  const double* m = ps.mass.data();
  const double* rho = ps.density.data();
  double* div = div_out.data();
  for (std::size_t i = 0; i < n; ++i) div[i] = 0.0;
  spatial::for_each_neighbour(
      grid, std::span<const Vec3>(ps.position), kernel.support(),
      [&](std::size_t a, std::size_t b, const Vec3&, double r2) {
        if (kind[a] != Kind::Fluid) return;
        const double r = std::sqrt(r2);
        div[a] -= (m[b] / rho[b]) * r * kernel.dW(r);
      },
      threads, wet_fluid, spatial::Gather::OfWet);
}

/// div r (into div_out, as position_divergence) and the free-surface flags: flags_out[a] = 1 for
/// a fluid particle with div r_a < params.threshold(kernel), else 0 (non-fluid: 0). Returns the
/// number of flagged particles.
template <class K>
std::size_t free_surface_flags(const K& kernel, const spatial::CellGrid& grid,
                               const ParticleSet& ps, const FreeSurfaceParams& params,
                               std::span<double> div_out, std::span<std::uint8_t> flags_out,
                               int threads = 0, const spatial::ActiveCells* wet_fluid = nullptr) {
  if (!(params.dr > 0)) throw Error("free_surface_flags: FreeSurfaceParams::dr must be positive");
  if (flags_out.size() != ps.size())
    throw Error("free_surface_flags: flags_out has " + std::to_string(flags_out.size()) +
                " entries for " + std::to_string(ps.size()) + " particles");
  position_divergence(kernel, grid, ps, div_out, threads, wet_fluid);
  const double thr = params.threshold(kernel);
  std::size_t count = 0;
  for (std::size_t a = 0; a < ps.size(); ++a) {
    const bool s = ps.kind[a] == Kind::Fluid && div_out[a] < thr;
    flags_out[a] = s ? 1 : 0;
    count += s;
  }
  return count;
}

}  // namespace sphworks::sph
