// Solid and SurfaceDistance: CGAL AABB trees over triangle meshes, exact predicates (Epick).
#include "sphworks/geometry/solid.hpp"

#include "sphworks/core/error.hpp"

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Side_of_triangle_mesh.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/helpers.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <iterator>
#include <limits>

namespace sphworks::geometry {
namespace {

namespace PMP = CGAL::Polygon_mesh_processing;
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_3;
using Point2 = K::Point_2;
using Mesh = CGAL::Surface_mesh<Point>;
using FacePrimitive = CGAL::AABB_face_graph_triangle_primitive<Mesh>;
using FaceTree = CGAL::AABB_tree<CGAL::AABB_traits<K, FacePrimitive>>;
using Side = CGAL::Side_of_triangle_mesh<Mesh, K>;  // its default tree type is FaceTree

using Triangles = std::vector<K::Triangle_3>;
using SoupPrimitive = CGAL::AABB_triangle_primitive<K, Triangles::const_iterator>;
using SoupTree = CGAL::AABB_tree<CGAL::AABB_traits<K, SoupPrimitive>>;

Point to_point(const Vec3& v) { return {v.x(), v.y(), v.z()}; }

Mesh to_closed_mesh(const TriangleMesh& tm) {
  std::vector<Point> points;
  points.reserve(tm.vertices.size());
  for (const auto& v : tm.vertices) points.push_back(to_point(v));
  std::vector<std::array<std::size_t, 3>> polys;
  polys.reserve(tm.triangles.size());
  for (const auto& t : tm.triangles) polys.push_back({t[0], t[1], t[2]});
  if (tm.empty() || !PMP::is_polygon_soup_a_polygon_mesh(polys))
    throw Error("solid: the triangles do not form a polygon mesh (run prepare_closed_mesh first)");
  Mesh m;
  PMP::polygon_soup_to_polygon_mesh(points, polys, m);
  if (!CGAL::is_closed(m)) throw Error("solid: the mesh is not closed (run prepare_closed_mesh first)");
  return m;
}

// One crossing of the column with a triangle's interior: its height and a bound on the
// rounding error of that height (a node closer than that is tested exactly).
struct Crossing {
  double z, err;
};

}  // namespace

struct Solid::Impl {
  Mesh mesh;
  FaceTree tree;
  CGAL::Bbox_3 box;
  std::unique_ptr<Side> side;  // points into `tree`: Impl never moves (held by unique_ptr)
  double scale = 0;            // magnitude of the coordinates, for rounding bounds

  explicit Impl(const TriangleMesh& tm) : mesh(to_closed_mesh(tm)) {
    tree.insert(faces(mesh).first, faces(mesh).second, mesh);
    tree.build();                       // build now: const queries from many threads later
    tree.accelerate_distance_queries();
    box = tree.bbox();
    side = std::make_unique<Side>(tree);
    for (int a = 0; a < 3; ++a) scale = std::max({scale, std::abs(box.min(a)), std::abs(box.max(a))});
  }

  bool exact_inside(double x, double y, double z) const {
    return (*side)(Point(x, y, z)) == CGAL::ON_BOUNDED_SIDE;
  }
};

Solid::Solid(const TriangleMesh& closed_mesh) : impl_(std::make_unique<Impl>(closed_mesh)) {}
Solid::~Solid() = default;
Solid::Solid(Solid&&) noexcept = default;
Solid& Solid::operator=(Solid&&) noexcept = default;

ColumnOutcome Solid::classify_column(double x, double y, double z0, double dz, std::size_t n,
                                     std::vector<std::uint8_t>& inside) const {
  std::vector<double> z(n);
  for (std::size_t k = 0; k < n; ++k) z[k] = z0 + static_cast<double>(k) * dz;
  return classify_column(x, y, z, inside);
}

ColumnOutcome Solid::classify_column(double x, double y, const std::vector<double>& z,
                                     std::vector<std::uint8_t>& inside) const {
  const Impl& s = *impl_;
  const std::size_t n = z.size();
  inside.assign(n, 0);
  ColumnOutcome out;
  if (n == 0 || x < s.box.xmin() || x > s.box.xmax() || y < s.box.ymin() || y > s.box.ymax())
    return out;

  std::vector<FacePrimitive::Id> hits;
  s.tree.all_intersected_primitives(K::Line_3(Point(x, y, 0.0), K::Vector_3(0, 0, 1)),
                                    std::back_inserter(hits));
  const auto orientation = K().orientation_2_object();
  const Point2 p(x, y);
  std::vector<Crossing> crossings;
  bool degenerate = false;
  for (auto f : hits) {
    const auto h = s.mesh.halfedge(f);
    const Point& a = s.mesh.point(s.mesh.target(h));
    const Point& b = s.mesh.point(s.mesh.target(s.mesh.next(h)));
    const Point& c = s.mesh.point(s.mesh.source(h));
    const Point2 a2(a.x(), a.y()), b2(b.x(), b.y()), c2(c.x(), c.y());
    const auto o = orientation(a2, b2, c2);
    if (o == CGAL::COLLINEAR) {  // vertical triangle met by the line
      degenerate = true;
      break;
    }
    const auto e0 = orientation(a2, b2, p), e1 = orientation(b2, c2, p), e2 = orientation(c2, a2, p);
    if (e0 == o && e1 == o && e2 == o) {
      // Interior crossing: the height on the triangle's plane, clamped to the triangle's z-range
      // (where it lies exactly) so a nearly vertical triangle cannot produce a wild value.
      const K::Vector_3 nrm = CGAL::cross_product(b - a, c - a);
      double zc = a.z() - (nrm.x() * (x - a.x()) + nrm.y() * (y - a.y())) / nrm.z();
      const double zlo = std::min({a.z(), b.z(), c.z()}), zhi = std::max({a.z(), b.z(), c.z()});
      zc = std::clamp(zc, zlo, zhi);
      const double slope = (std::abs(nrm.x()) + std::abs(nrm.y())) / std::abs(nrm.z());
      crossings.push_back({zc, 64 * DBL_EPSILON * (s.scale + zhi - zlo) * (1.0 + slope)});
    } else if ((e0 == CGAL::COLLINEAR || e0 == o) && (e1 == CGAL::COLLINEAR || e1 == o) &&
               (e2 == CGAL::COLLINEAR || e2 == o)) {
      degenerate = true;  // through an edge or a vertex
      break;
    }
    // else: the projections miss each other (cannot happen for a reported hit; ignored)
  }
  // An odd number of crossings means the column saw the surface inconsistently: no parity.
  if (degenerate || crossings.size() % 2 != 0) {
    out.fallback = true;
    out.exact_tests = n;
    for (std::size_t k = 0; k < n; ++k) inside[k] = s.exact_inside(x, y, z[k]);
    return out;
  }
  std::sort(crossings.begin(), crossings.end(),
            [](const Crossing& l, const Crossing& r) { return l.z < r.z; });
  // Nodes within the rounding bound of some crossing: exact test (they may lie on the surface).
  std::vector<std::uint8_t> uncertain(n, 0);
  for (const auto& cr : crossings) {
    auto k = std::lower_bound(z.begin(), z.end(), cr.z - cr.err) - z.begin();
    for (; k < static_cast<std::ptrdiff_t>(n) && z[k] <= cr.z + cr.err; ++k) uncertain[k] = 1;
  }
  std::size_t below = 0;  // crossings strictly below the current node
  for (std::size_t k = 0; k < n; ++k) {
    while (below < crossings.size() && crossings[below].z < z[k]) ++below;
    if (uncertain[k]) {
      inside[k] = s.exact_inside(x, y, z[k]);
      ++out.exact_tests;
    } else {
      inside[k] = below % 2;
    }
  }
  return out;
}

bool Solid::inside(const Vec3& p) const { return impl_->exact_inside(p.x(), p.y(), p.z()); }

double Solid::squared_distance(const Vec3& p) const {
  return impl_->tree.squared_distance(to_point(p));
}

Vec3 Solid::bbox_min() const { return {impl_->box.xmin(), impl_->box.ymin(), impl_->box.zmin()}; }
Vec3 Solid::bbox_max() const { return {impl_->box.xmax(), impl_->box.ymax(), impl_->box.zmax()}; }
std::size_t Solid::num_triangles() const { return impl_->mesh.number_of_faces(); }

struct SurfaceDistance::Impl {
  Triangles triangles;
  std::vector<std::size_t> source;  // index in the input mesh of each kept triangle
  std::vector<std::int64_t> kept;   // input index -> position in `triangles`, -1 if dropped
  SoupTree tree;

  explicit Impl(const TriangleMesh& tm) {
    triangles.reserve(tm.triangles.size());
    for (std::size_t k = 0; k < tm.triangles.size(); ++k) {
      const auto& t = tm.triangles[k];
      for (auto i : t)
        if (i >= tm.vertices.size()) throw Error("surface distance: vertex index out of range");
      K::Triangle_3 tri(to_point(tm.vertices[t[0]]), to_point(tm.vertices[t[1]]),
                        to_point(tm.vertices[t[2]]));
      kept.push_back(-1);
      if (tri.is_degenerate()) continue;
      kept.back() = static_cast<std::int64_t>(triangles.size());
      triangles.push_back(tri);
      source.push_back(k);
    }
    if (!triangles.empty()) {
      tree.insert(triangles.cbegin(), triangles.cend());
      tree.build();
      tree.accelerate_distance_queries();
    }
  }
};

SurfaceDistance::SurfaceDistance(const TriangleMesh& surfaces)
    : impl_(std::make_unique<Impl>(surfaces)) {}
SurfaceDistance::~SurfaceDistance() = default;
SurfaceDistance::SurfaceDistance(SurfaceDistance&&) noexcept = default;
SurfaceDistance& SurfaceDistance::operator=(SurfaceDistance&&) noexcept = default;

double SurfaceDistance::squared_distance(const Vec3& p) const {
  if (impl_->triangles.empty()) return std::numeric_limits<double>::infinity();
  return impl_->tree.squared_distance(to_point(p));
}

SurfaceDistance::Closest SurfaceDistance::closest(const Vec3& p) const {
  if (impl_->triangles.empty()) throw Error("surface distance: closest point of an empty surface");
  const auto [q, it] = impl_->tree.closest_point_and_primitive(to_point(p));
  return {Vec3(q.x(), q.y(), q.z()),
          impl_->source[static_cast<std::size_t>(it - impl_->triangles.cbegin())]};
}

std::vector<std::size_t> SurfaceDistance::triangles_within(const Vec3& p, double radius) const {
  std::vector<std::size_t> out;
  if (impl_->triangles.empty() || !(radius >= 0)) return out;
  std::vector<SoupPrimitive::Id> hit;
  impl_->tree.all_intersected_primitives(K::Sphere_3(to_point(p), radius * radius),
                                         std::back_inserter(hit));
  out.reserve(hit.size());
  for (const auto it : hit)
    out.push_back(impl_->source[static_cast<std::size_t>(it - impl_->triangles.cbegin())]);
  return out;
}

Vec3 SurfaceDistance::closest_on_triangle(std::size_t triangle, const Vec3& p) const {
  if (triangle >= impl_->kept.size() || impl_->kept[triangle] < 0)
    throw Error("surface distance: no such (non-degenerate) triangle");
  const auto& t = impl_->triangles[static_cast<std::size_t>(impl_->kept[triangle])];
  const auto q = K().construct_projected_point_3_object()(t, to_point(p));
  return {q.x(), q.y(), q.z()};
}

bool SurfaceDistance::closer_than(const Vec3& p, double d) const {
  if (impl_->triangles.empty() || !(d >= 0)) return false;
  // do_intersect with a Sphere_3 treats it as the closed ball: distance <= d.
  return impl_->tree.do_intersect(K::Sphere_3(to_point(p), d * d));
}

std::size_t SurfaceDistance::num_triangles() const { return impl_->triangles.size(); }

}  // namespace sphworks::geometry
