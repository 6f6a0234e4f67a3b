#pragma once
// A plane polygon in 3-D (an inlet, a discharge section): its unit normal by the right-hand rule
// of its winding (Newell's vector area), exact area, in-plane axes, and whether a point of its
// plane lies inside it. Header-only: a few lines of arithmetic shared by the solver's inflow
// zones and sph-post's sections.
#include "sphworks/core/particle_set.hpp"

#include <Eigen/Geometry>

#include <cmath>
#include <vector>

namespace sphworks {

struct PlanePolygon {
  using Vec2 = Eigen::Vector2d;
  Vec3 origin = Vec3::Zero();  ///< the first vertex
  Vec3 normal = Vec3::Zero();  ///< unit; zero when the polygon has no area
  Vec3 e1 = Vec3::Zero(), e2 = Vec3::Zero();  ///< in-plane axes, e1 x e2 = normal
  double area = 0;
  std::vector<Vec2> outline;   ///< the vertices in (e1, e2) coordinates about origin

  /// From the vertices in order; the axes are given or, when e1 is zero, e1 follows the first
  /// edge. No check of planarity here (the callers say what is wrong in their terms).
  static PlanePolygon from(const std::vector<Vec3>& v, Vec3 e1 = Vec3::Zero()) {
    PlanePolygon p;
    if (v.empty()) return p;
    Vec3 twice = Vec3::Zero();
    for (std::size_t i = 0; i < v.size(); ++i) twice += v[i].cross(v[(i + 1) % v.size()]);
    p.area = 0.5 * twice.norm();
    p.origin = v[0];
    if (!(p.area > 0)) return p;
    p.normal = twice.normalized();
    if (e1.squaredNorm() == 0 && v.size() > 1) e1 = v[1] - v[0];
    p.e1 = (e1 - e1.dot(p.normal) * p.normal).normalized();
    p.e2 = p.normal.cross(p.e1);
    for (const Vec3& x : v) p.outline.push_back(in_plane(p, x));
    return p;
  }
  static Vec2 in_plane(const PlanePolygon& p, const Vec3& x) {
    const Vec3 r = x - p.origin;
    return Vec2(r.dot(p.e1), r.dot(p.e2));
  }
  double signed_distance(const Vec3& x) const { return (x - origin).dot(normal); }
  /// Whether the projection of x onto the plane lies inside (even-odd rule).
  bool contains(const Vec3& x) const { return contains(in_plane(*this, x)); }
  bool contains(const Vec2& q) const {
    bool in = false;
    for (std::size_t i = 0, j = outline.size() - 1; i < outline.size(); j = i++) {
      const Vec2 &a = outline[i], &b = outline[j];
      if ((a.y() > q.y()) != (b.y() > q.y()) &&
          q.x() < (b.x() - a.x()) * (q.y() - a.y()) / (b.y() - a.y()) + a.x())
        in = !in;
    }
    return in;
  }
};

}  // namespace sphworks
