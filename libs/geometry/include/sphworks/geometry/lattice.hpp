#pragma once
// The particle lattice of design §5b: cell-centred nodes origin + (i + 1/2) dr for every
// integer i (negative too), so a node never sits on a face that lies on the origin's grid.
#include "sphworks/core/particle_set.hpp"

#include <array>
#include <cstdint>

namespace sphworks::geometry {

struct Lattice {
  Vec3 origin = Vec3::Zero();
  double dr = 0.0;

  /// Position of node (i, j, k).
  Vec3 node(std::int64_t i, std::int64_t j, std::int64_t k) const {
    return origin + dr * Vec3(i + 0.5, j + 0.5, k + 0.5);
  }
  /// Coordinate of node index i along one axis.
  double coord(int axis, std::int64_t i) const { return origin[axis] + dr * (i + 0.5); }
  /// Smallest index whose node coordinate is >= x along `axis`.
  std::int64_t first_at_or_above(int axis, double x) const;
  /// Largest index whose node coordinate is <= x along `axis`.
  std::int64_t last_at_or_below(int axis, double x) const;
};

/// Index range [lo, hi] (inclusive) per axis of the nodes inside the box [min, max].
struct NodeRange {
  std::array<std::int64_t, 3> lo{0, 0, 0}, hi{-1, -1, -1};
  std::uint64_t count() const;
};
NodeRange nodes_in_box(const Lattice& l, const Vec3& min, const Vec3& max);

}  // namespace sphworks::geometry
