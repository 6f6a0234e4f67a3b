// The lattice layout's nodes (WallLayout::Lattice, docs/walls.md "Lattice layout"): the fluid
// lattice continued behind a body's surface, what the Adami boundary needs for a hydrostatic
// field to be in equilibrium (Sum_b V_b grad W_ab = 0 for the first fluid layers).
#include "wall_internal.hpp"

#include <cmath>

namespace sphworks::geometry::wall {

std::vector<LatticeNode> lattice_nodes(const WeldedMesh& m, const SurfaceQuery& q,
                                       const AnalysisOptions& o, double reach) {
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
        // A node on the surface (depth 0) belongs to neither side: the fluid lattice's nodes
        // are taken in front of surfaces, so it is left out here too.
        if (!c.behind || c.on_border || !(c.distance > 1e-9 * dr) || c.distance >= reach) continue;
        LatticeNode n;
        n.position = x;
        n.normal = (c.point - x) / c.distance;
        n.depth = c.distance;
        n.index = {i, j, k};
        out.push_back(n);
      }
  return out;
}

}  // namespace sphworks::geometry::wall
