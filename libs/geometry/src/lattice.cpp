#include "sphworks/geometry/lattice.hpp"

#include <cmath>

namespace sphworks::geometry {

std::int64_t Lattice::first_at_or_above(int axis, double x) const {
  auto i = static_cast<std::int64_t>(std::ceil((x - origin[axis]) / dr - 0.5));
  // Guard the rounding of the division: step until the node condition holds exactly.
  while (coord(axis, i) < x) ++i;
  while (coord(axis, i - 1) >= x) --i;
  return i;
}

std::int64_t Lattice::last_at_or_below(int axis, double x) const {
  auto i = static_cast<std::int64_t>(std::floor((x - origin[axis]) / dr - 0.5));
  while (coord(axis, i) > x) --i;
  while (coord(axis, i + 1) <= x) ++i;
  return i;
}

std::uint64_t NodeRange::count() const {
  std::uint64_t n = 1;
  for (int a = 0; a < 3; ++a) {
    if (hi[a] < lo[a]) return 0;
    n *= static_cast<std::uint64_t>(hi[a] - lo[a] + 1);
  }
  return n;
}

NodeRange nodes_in_box(const Lattice& l, const Vec3& min, const Vec3& max) {
  NodeRange r;
  for (int a = 0; a < 3; ++a) {
    r.lo[a] = l.first_at_or_above(a, min[a]);
    r.hi[a] = l.last_at_or_below(a, max[a]);
  }
  return r;
}

}  // namespace sphworks::geometry
