// The lattice layout's nodes (WallLayout::Lattice, docs/walls.md "Lattice layout"): the fluid
// lattice continued behind a body's surface, what the Adami boundary needs for a hydrostatic
// field to be in equilibrium (Sum_b V_b grad W_ab = 0 for the first fluid layers).
#include "wall_internal.hpp"

#include <cmath>

namespace sphworks::geometry::wall {

std::vector<LatticeNode> lattice_nodes(const WeldedMesh& m, const SurfaceQuery& q,
                                       const AnalysisOptions& o, double reach, double front) {
  std::vector<LatticeNode> out;
  if (m.vertices.empty()) return out;
  const double dr = o.dr;
  Vec3 lo = m.vertices.front(), hi = lo;
  for (const Vec3& v : m.vertices) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  lo.array() -= reach;
  hi.array() += reach;
  std::array<std::int64_t, 3> first{}, last{};
  for (int a = 0; a < 3; ++a) {
    double l = lo[a], h = hi[a];
    for (int p : o.periodic_axes)
      if (p == a) l = std::max(l, o.domain_min[a]), h = std::min(h, o.domain_max[a]);
    first[a] = static_cast<std::int64_t>(std::ceil((l - o.lattice_origin[a]) / dr - 0.5));
    last[a] = static_cast<std::int64_t>(std::floor((h - o.lattice_origin[a]) / dr - 0.5));
  }
  auto in_period = [&](const Vec3& x) {
    for (int a : o.periodic_axes)
      if (x[a] < o.domain_min[a] || x[a] >= o.domain_max[a]) return false;
    return true;
  };
  for (std::int64_t i = first[0]; i <= last[0]; ++i)
    for (std::int64_t j = first[1]; j <= last[1]; ++j)
      for (std::int64_t k = first[2]; k <= last[2]; ++k) {
        const Vec3 x = o.lattice_origin + dr * Vec3(i + 0.5, j + 0.5, k + 0.5);
        if (!in_period(x)) continue;
        const SurfacePoint c = q.classify(x);
        if (c.on_border) continue;
        LatticeNode n;
        n.position = x;
        if (c.behind && c.distance > 1e-9 * dr) {
          if (c.distance >= reach) continue;
          n.normal = (c.point - x) / c.distance;
          n.depth = c.distance;
        } else {
          // In front of the surface or on it: stage 1 drops the fluid nodes within its
          // clearance, so they are boundary nodes here, or the lattice would have a hole
          // between the fluid and the walls (a kernel sum short by up to 70 % above an
          // off-lattice face, docs/walls.md). `front` is the clearance less a margin: a node at
          // the clearance itself, which stage 1 may have kept, must not be taken twice.
          if (c.distance > front) continue;
          n.normal = c.distance > 1e-9 * dr ? Vec3((x - c.point) / c.distance) : m.normals[c.triangle];
          n.depth = -c.distance;
        }
        n.index = {i, j, k};
        out.push_back(n);
      }
  return out;
}

}  // namespace sphworks::geometry::wall
