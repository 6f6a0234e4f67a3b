// The wall-crossing check: geometry::SurfaceDistance (CGAL AABB trees) for nearest points
// (open surfaces, features) and geometry::Solid for the exact inside test of closed bodies.
// See wall_crossing.hpp.
#include "sphworks/post/wall_crossing.hpp"

#include "sphworks/core/error.hpp"
#include "sphworks/geometry/primitives.hpp"
#include "sphworks/geometry/solid.hpp"

#include <Eigen/Geometry>
#include <Eigen/LU>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <optional>
#include <utility>

namespace sphworks::post {
namespace {

// Barycentric coordinates below this count as zero: the nearest point lies on an edge or at a
// vertex (the projection puts it there up to rounding, far below this).
constexpr double kOnFeature = 1e-9;
// Triangles whose unit normals agree this closely lie in one plane (the two halves of a box face).
constexpr double kSamePlane = 1e-8;

/// One body's surface with the adjacency the pseudo-normals need. Vertices are merged by exact
/// position first, so a soup (no shared indices) gets the same edges as an indexed mesh.
class BodySurface {
 public:
  explicit BodySurface(const TriangleMesh& mesh) {
    std::map<std::array<double, 3>, std::uint32_t> index;
    std::vector<std::uint32_t> canon(mesh.vertices.size());
    for (std::size_t v = 0; v < mesh.vertices.size(); ++v) {
      const auto& x = mesh.vertices[v];
      const auto [it, added] = index.try_emplace({x.x(), x.y(), x.z()},
                                                 static_cast<std::uint32_t>(vertices_.size()));
      if (added) vertices_.push_back(x);
      canon[v] = it->second;
    }
    vertex_normal_.assign(vertices_.size(), Vec3::Zero());
    border_vertex_.assign(vertices_.size(), 0);
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
      const std::array<std::uint32_t, 3> c{canon[mesh.triangles[t][0]], canon[mesh.triangles[t][1]],
                                           canon[mesh.triangles[t][2]]};
      const Vec3 &a = vertices_[c[0]], &b = vertices_[c[1]], &d = vertices_[c[2]];
      const Vec3 n = (b - a).cross(d - a);
      if (!(n.norm() > 0)) continue;  // degenerate: its points lie on its neighbours' edges
      tri_.push_back(c);
      normal_.push_back(n.normalized());
    }
    for (std::size_t t = 0; t < tri_.size(); ++t)
      for (int k = 0; k < 3; ++k) {
        const auto v = tri_[t][k], w = tri_[t][(k + 1) % 3], u = tri_[t][(k + 2) % 3];
        // try_emplace with an explicit zero: operator[] would value-initialise the Vec3, and an
        // Eigen vector's default constructor leaves it uninitialised (a garbage pseudo-normal
        // flagged fluid above a terrain as crossed).
        auto& e = edges_.try_emplace(std::minmax(v, w), Vec3::Zero(), 0).first->second;
        e.first += normal_[t];
        ++e.second;
        // Angle-weighted vertex pseudo-normal (Bærentzen & Aanæs 2005).
        const Vec3 e1 = vertices_[w] - vertices_[v], e2 = vertices_[u] - vertices_[v];
        const double angle = std::atan2(e1.cross(e2).norm(), e1.dot(e2));
        vertex_normal_[v] += angle * normal_[t];
      }
    for (const auto& [key, e] : edges_)
      if (e.second == 1) border_vertex_[key.first] = border_vertex_[key.second] = 1;
    if (tri_.empty()) return;
    // Built now (tree and distance acceleration): const queries from many threads later.
    distance_.emplace(TriangleMesh{vertices_, tri_});
  }

  bool empty() const { return tri_.empty(); }

  /// Nearest point and triangle.
  std::pair<Vec3, std::size_t> nearest(const Vec3& p) const {
    const auto c = distance_->closest(p);
    return {c.point, c.triangle};
  }

  /// Signed distance sign from the pseudo-normal at the nearest point: +1 fluid side, -1 the
  /// other side, 0 when the nearest point is on the open border (no side: beyond the opening).
  int side(const Vec3& p, double& distance) const {
    const auto [q, t] = nearest(p);
    distance = (p - q).norm();
    const auto& c = tri_[t];
    const Vec3 &a = vertices_[c[0]], &b = vertices_[c[1]], &d = vertices_[c[2]];
    const Vec3 n = (b - a).cross(d - a);
    const double nn = n.squaredNorm();
    const std::array<double, 3> lambda{(d - b).cross(q - b).dot(n) / nn,
                                       (a - d).cross(q - d).dot(n) / nn,
                                       (b - a).cross(q - a).dot(n) / nn};
    int zeros = 0, free_vertex = -1, zero_vertex = -1;
    for (int k = 0; k < 3; ++k) {
      if (lambda[k] < kOnFeature) {
        ++zeros;
        zero_vertex = k;
      } else {
        free_vertex = k;
      }
    }
    Vec3 pseudo = normal_[t];
    if (zeros == 1) {  // on the edge opposite vertex zero_vertex
      const auto& e = edges_.at(std::minmax(c[(zero_vertex + 1) % 3], c[(zero_vertex + 2) % 3]));
      if (e.second == 1) return 0;
      pseudo = e.first;
    } else if (zeros >= 2) {  // at the vertex with the non-zero coordinate
      const auto v = c[free_vertex < 0 ? 0 : free_vertex];
      if (border_vertex_[v]) return 0;
      pseudo = vertex_normal_[v];
    }
    const double s = (p - q).dot(pseudo);
    return s > 0 ? 1 : (s < 0 ? -1 : 0);
  }

  /// The nearest feature: triangles within `tie` of the nearest distance, grouped by plane;
  /// one plane is a face, two an edge, three or more a corner. Its location is the point of
  /// the planes' intersection nearest p (the nearest point itself when all tied triangles share
  /// it, as outside a convex edge; the edge or corner point on the medial axis inside a solid).
  std::pair<FeatureKind, Vec3> feature(const Vec3& p, double tie) const {
    const auto [q0, t0] = nearest(p);
    const double d0 = (p - q0).norm();
    const std::vector<std::size_t> near = distance_->triangles_within(p, d0 + tie);
    std::vector<Vec3> plane_n, plane_q;
    bool shared = true;
    for (const std::size_t t : near) {
      const Vec3 q = distance_->closest_on_triangle(t, p);
      if ((p - q).norm() > d0 + tie) continue;
      if ((q - q0).norm() > tie) shared = false;
      const bool known = std::any_of(plane_n.begin(), plane_n.end(), [&](const Vec3& n) {
        return n.dot(normal_[t]) > 1 - kSamePlane;
      });
      if (!known) {
        plane_n.push_back(normal_[t]);
        plane_q.push_back(q);
      }
    }
    const std::size_t g = std::max<std::size_t>(plane_n.size(), 1);
    const FeatureKind kind = g == 1 ? FeatureKind::Face : g == 2 ? FeatureKind::Edge : FeatureKind::Corner;
    if (shared || g == 1) return {kind, q0};
    // The planes' common point nearest p: x = p + sum_k a_k n_k with n_j·x = n_j·q_j, a Gram
    // system (two planes: the nearest point of their common line). With more than three planes
    // (a vertex of a curved mesh) the three most independent ones are used.
    std::array<std::size_t, 3> use{0, 1, 2};
    if (g > 3) {
      double best = -1;
      for (std::size_t i = 0; i < g; ++i)
        for (std::size_t j = i + 1; j < g; ++j)
          for (std::size_t k = j + 1; k < g; ++k) {
            const double det = std::abs(plane_n[i].dot(plane_n[j].cross(plane_n[k])));
            if (det > best) best = det, use = {i, j, k};
          }
    }
    const std::size_t m = std::min<std::size_t>(g, 3);
    Eigen::Matrix3d G = Eigen::Matrix3d::Identity();
    Eigen::Vector3d r = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < m; ++i) {
      const auto ii = static_cast<Eigen::Index>(i);
      r(ii) = plane_n[use[i]].dot(plane_q[use[i]] - p);
      for (std::size_t j = 0; j < m; ++j)
        G(ii, static_cast<Eigen::Index>(j)) = plane_n[use[i]].dot(plane_n[use[j]]);
    }
    const Eigen::Vector3d a = G.fullPivLu().solve(r);
    Vec3 x = p;
    for (std::size_t i = 0; i < m; ++i) x += a(static_cast<Eigen::Index>(i)) * plane_n[use[i]];
    // Opposite faces of a thin wall meet nowhere: a point off the surface means no common
    // feature, and the nearest face is reported.
    if ((x - nearest(x).first).norm() > 10 * tie + 1e-12 * x.norm()) return {FeatureKind::Face, q0};
    return {kind, x};
  }

 private:
  std::vector<Vec3> vertices_;
  std::vector<std::array<std::uint32_t, 3>> tri_;
  std::vector<Vec3> normal_;
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::pair<Vec3, int>> edges_;
  std::vector<Vec3> vertex_normal_;
  std::vector<std::uint8_t> border_vertex_;
  std::optional<geometry::SurfaceDistance> distance_;
};

/// One body prepared for the check: its surface and, when closed, the exact inside test.
struct Body {
  const io::SurfaceBody* spec = nullptr;
  std::unique_ptr<BodySurface> surface;
  std::optional<geometry::Solid> solid;  ///< closed Outside/Inside bodies
  bool fluid_inside = false;             ///< a closed container: outside the solid is crossed
};

Body prepare(const io::SurfaceBody& b) {
  Body body;
  body.spec = &b;
  body.surface = std::make_unique<BodySurface>(b.mesh);
  if (body.surface->empty())
    throw InputError(input_message("surface set", "body " + b.name, "no triangles",
                                   "check the body's mesh in the case"));
  if (b.closed && b.fluid_side != io::FluidSide::Up) {
    // Solid expects outward winding; a container's triangles face inwards (into the fluid).
    TriangleMesh outward = b.mesh;
    if (b.fluid_side == io::FluidSide::Inside) geometry::flip_winding(outward);
    try {
      body.solid.emplace(outward);
    } catch (const InputError&) {
      throw;
    } catch (const Error& e) {
      throw InputError(input_message("surface set", "body " + b.name,
                                     std::string("marked closed but ") + e.what(),
                                     "re-run sph-mesh2particles on the case"));
    }
    body.fluid_inside = b.fluid_side == io::FluidSide::Inside;
  }
  return body;
}

/// Penetration depth of p through the body, or nothing when p is on the fluid side (or within
/// the tolerance of the surface).
std::optional<double> penetration(const Body& b, const Vec3& p, double tolerance) {
  if (b.solid) {
    const bool inside = b.solid->inside(p);
    if (inside == b.fluid_inside) return std::nullopt;
    const double d = std::sqrt(b.solid->squared_distance(p));
    // On the surface counts as outside in Solid; a container particle exactly on its wall
    // (d == 0) is not a crossing.
    if (!(d > tolerance)) return std::nullopt;
    return d;
  }
  double d = 0;
  if (b.surface->side(p, d) >= 0 || !(d > tolerance)) return std::nullopt;
  return d;
}

std::string fmt(const char* format, double a, double b, double c) {
  char buf[128];
  std::snprintf(buf, sizeof buf, format, a, b, c);
  return buf;
}

}  // namespace

std::string_view feature_name(FeatureKind k) {
  switch (k) {
    case FeatureKind::Face: return "face";
    case FeatureKind::Edge: return "edge";
    case FeatureKind::Corner: return "corner";
  }
  return "?";
}

CrossingReport check_wall_crossings(const io::SurfaceSet& surfaces, const ParticleSet& fluid,
                                    const CrossingOptions& options) {
  if (!(options.tolerance >= 0) || !(options.feature_tie >= 0))
    throw InputError("wall-crossing check: the tolerances must be non-negative (m)");
  std::vector<Body> bodies;
  bodies.reserve(surfaces.bodies.size());
  for (const auto& b : surfaces.bodies) bodies.push_back(prepare(b));

  const auto n = static_cast<std::ptrdiff_t>(std::min(fluid.owned(), fluid.size()));
  const std::size_t nb = bodies.size();
  // depth[i * nb + b] < 0: not crossed. Filled in parallel (the trees are built and only
  // queried), features are then found serially for the few crossings.
  std::vector<double> depth(static_cast<std::size_t>(n) * nb, -1.0);
  std::size_t checked = 0;
#pragma omp parallel for schedule(dynamic, 256) reduction(+ : checked)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    const auto u = static_cast<std::size_t>(i);
    if (fluid.kind[u] != Kind::Fluid) continue;
    ++checked;
    for (std::size_t b = 0; b < nb; ++b)
      if (const auto d = penetration(bodies[b], fluid.position[u], options.tolerance))
        depth[u * nb + b] = *d;
  }

  CrossingReport report;
  report.checked = checked;
  for (std::size_t u = 0; u < static_cast<std::size_t>(n); ++u)
    for (std::size_t b = 0; b < nb; ++b) {
      if (depth[u * nb + b] < 0) continue;
      Crossing c;
      c.id = fluid.id[u];
      c.index = u;
      c.position = fluid.position[u];
      c.body = b;
      c.body_name = bodies[b].spec->name;
      c.depth = depth[u * nb + b];
      std::tie(c.feature, c.feature_point) = bodies[b].surface->feature(c.position, options.feature_tie);
      report.crossings.push_back(std::move(c));
    }
  return report;
}

std::string crossing_line(const Crossing& c, double time) {
  char head[96];
  std::snprintf(head, sizeof head, "crossing id=%llu t=%.6g s body=",
                static_cast<unsigned long long>(c.id), time);
  char depth[48];
  std::snprintf(depth, sizeof depth, " depth=%.6g m nearest ", c.depth);
  return head + c.body_name + fmt(" at (%.9g, %.9g, %.9g) m", c.position.x(), c.position.y(),
                                  c.position.z()) +
         depth + std::string(feature_name(c.feature)) +
         fmt(" at (%.9g, %.9g, %.9g) m", c.feature_point.x(), c.feature_point.y(),
             c.feature_point.z());
}

std::string CountCheck::summary() const {
  return "fluid count: " + std::to_string(actual) + (ok() ? " = " : " != ") +
         std::to_string(initial) + " + inflow " + std::to_string(inflow) + " - outflow " +
         std::to_string(outflow) + " (expected " + std::to_string(expected) + ")";
}

std::size_t fluid_count(const ParticleSet& p) {
  const std::size_t n = std::min(p.owned(), p.size());
  return static_cast<std::size_t>(
      std::count(p.kind.begin(), p.kind.begin() + static_cast<std::ptrdiff_t>(n), Kind::Fluid));
}

CountCheck check_fluid_count(std::size_t initial, std::size_t later, std::uint64_t inflow,
                             std::uint64_t outflow) {
  CountCheck c;
  c.initial = static_cast<std::int64_t>(initial);
  c.inflow = static_cast<std::int64_t>(inflow);
  c.outflow = static_cast<std::int64_t>(outflow);
  c.expected = c.initial + c.inflow - c.outflow;
  c.actual = static_cast<std::int64_t>(later);
  return c;
}

CountCheck check_fluid_count(const std::filesystem::path& initial_file,
                             const std::filesystem::path& later_file, std::uint64_t inflow,
                             std::uint64_t outflow) {
  const auto a = io::read_particle_file(initial_file);
  const auto b = io::read_particle_file(later_file);
  return check_fluid_count(fluid_count(a.particles), fluid_count(b.particles), inflow, outflow);
}

}  // namespace sphworks::post
