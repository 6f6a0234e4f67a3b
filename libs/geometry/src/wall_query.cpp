// Nearest-feature queries on a body's surface for wall generation: nearest points from
// geometry::SurfaceDistance (CGAL's AABB tree, in solid.cpp); which side of the surface a
// point lies on from the angle-weighted pseudo-normal of the nearest face, edge or vertex (Baerentzen & Aanaes 2005, exact for
// closed manifold meshes, and correct away from the borders of open ones).
#include "wall_internal.hpp"

#include "sphworks/geometry/solid.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>

namespace sphworks::geometry::wall {

struct SurfaceQuery::Impl {
  const WeldedMesh* m;
  std::optional<SurfaceDistance> distance;
  std::vector<Vec3> vertex_normal;
  std::vector<char> vertex_border;
};

SurfaceQuery::SurfaceQuery(const WeldedMesh& m) : impl_(std::make_unique<Impl>()) {
  Impl& I = *impl_;
  I.m = &m;
  I.distance.emplace(TriangleMesh{m.vertices, m.triangles});
  I.vertex_normal.assign(m.vertices.size(), Vec3::Zero());
  I.vertex_border.assign(m.vertices.size(), 0);
  for (std::size_t t = 0; t < m.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      const Vec3& p = m.vertices[m.triangles[t][k]];
      const Vec3 a = (m.vertices[m.triangles[t][(k + 1) % 3]] - p).normalized();
      const Vec3 b = (m.vertices[m.triangles[t][(k + 2) % 3]] - p).normalized();
      I.vertex_normal[m.triangles[t][k]] += std::acos(std::clamp(a.dot(b), -1.0, 1.0)) * m.normals[t];
      if (m.neighbours[t][k] == -1) {  // edge k (vertices k, k+1) is an open border
        I.vertex_border[m.triangles[t][k]] = 1;
        I.vertex_border[m.triangles[t][(k + 1) % 3]] = 1;
      }
    }
}

SurfaceQuery::~SurfaceQuery() = default;
SurfaceQuery::SurfaceQuery(SurfaceQuery&&) noexcept = default;

double SurfaceQuery::distance(const Vec3& p) const {
  return std::sqrt(impl_->distance->squared_distance(p));
}

SurfacePoint SurfaceQuery::classify(const Vec3& p) const {
  const Impl& I = *impl_;
  const auto [c, t] = I.distance->closest(p);
  const auto& tri = I.m->triangles[t];
  const Vec3 &a = I.m->vertices[tri[0]], &b = I.m->vertices[tri[1]], &d = I.m->vertices[tri[2]];
  // Barycentric coordinates of the closest point: which feature it lies on.
  const Vec3 n = (b - a).cross(d - a);
  const double n2 = n.squaredNorm();
  const std::array<double, 3> bary{(d - b).cross(c - b).dot(n) / n2, (a - d).cross(c - d).dot(n) / n2,
                                   (b - a).cross(c - a).dot(n) / n2};
  const double tol = 1e-9;
  int zeros = 0, last_zero = -1, nonzero = -1;
  for (int k = 0; k < 3; ++k) {
    if (bary[k] <= tol) ++zeros, last_zero = k;
    else nonzero = k;
  }
  SurfacePoint r;
  r.point = c;
  r.distance = (p - c).norm();
  r.triangle = t;
  Vec3 N = I.m->normals[t];
  if (zeros == 1) {
    const int e = (last_zero + 1) % 3;  // the edge opposite vertex last_zero
    r.feature = 1;
    r.a = tri[e];
    r.b = tri[(e + 1) % 3];
    const auto nb = I.m->neighbours[t][e];
    if (nb >= 0) N += I.m->normals[nb];
    else if (nb == -1) r.on_border = true;
  } else if (zeros >= 2) {
    const auto v = tri[nonzero < 0 ? 0 : nonzero];
    r.feature = 2;
    r.a = v;
    N = I.vertex_normal[v];
    r.on_border = I.vertex_border[v] != 0;
  }
  r.behind = r.distance > 0 && (p - c).dot(N) < 0;
  return r;
}

}  // namespace sphworks::geometry::wall
