// Mesh repair with CGAL Polygon Mesh Processing. The mesh travels as a polygon soup (points +
// index triples) through repair_polygon_soup and orient_polygon_soup, becomes a
// CGAL::Surface_mesh to check closedness and orient it to bound a volume, and goes back to a
// TriangleMesh. Only the tolerance weld is written here: CGAL merges exact duplicates only.
#include "sphworks/geometry/mesh_repair.hpp"

#include "sphworks/core/error.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/repair_polygon_soup.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/helpers.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <sstream>
#include <unordered_map>
#include <vector>

namespace sphworks::geometry {
namespace {

namespace PMP = CGAL::Polygon_mesh_processing;
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_3;
using Mesh = CGAL::Surface_mesh<Point>;
using Polygon = std::vector<std::size_t>;

struct Soup {
  std::vector<Point> points;
  std::vector<Polygon> polygons;
};

struct CellHash {
  std::size_t operator()(const std::array<std::int64_t, 3>& c) const {
    std::uint64_t h = 1469598103934665603ull;
    for (auto v : c) h = (h ^ static_cast<std::uint64_t>(v)) * 1099511628211ull;
    return static_cast<std::size_t>(h);
  }
};

// Merges each vertex into the first earlier vertex within `tol` (searching the 27 grid cells of
// size tol around it), so the result does not depend on hash order. Merging is not transitive:
// a chain of vertices each within tol of the next but spanning more stays split, which keeps
// the weld from collapsing small features. Returns the number of merged vertices.
std::size_t weld_within(Soup& soup, double tol) {
  std::unordered_map<std::array<std::int64_t, 3>, std::vector<std::size_t>, CellHash> cells;
  std::vector<std::size_t> remap(soup.points.size());
  std::vector<Point> kept;
  const double tol2 = tol * tol;
  for (std::size_t v = 0; v < soup.points.size(); ++v) {
    const Point& p = soup.points[v];
    const std::array<std::int64_t, 3> c{static_cast<std::int64_t>(std::floor(p.x() / tol)),
                                        static_cast<std::int64_t>(std::floor(p.y() / tol)),
                                        static_cast<std::int64_t>(std::floor(p.z() / tol))};
    std::size_t best = std::numeric_limits<std::size_t>::max();
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          auto it = cells.find({c[0] + dx, c[1] + dy, c[2] + dz});
          if (it == cells.end()) continue;
          for (std::size_t r : it->second)
            if (r < best && CGAL::squared_distance(kept[r], p) <= tol2) best = r;
        }
    if (best == std::numeric_limits<std::size_t>::max()) {
      best = kept.size();
      kept.push_back(p);
      cells[c].push_back(best);
    }
    remap[v] = best;
  }
  for (auto& poly : soup.polygons)
    for (auto& i : poly) i = remap[i];
  const std::size_t merged = soup.points.size() - kept.size();
  soup.points = std::move(kept);
  return merged;
}

Soup to_soup(const TriangleMesh& mesh) {
  Soup s;
  s.points.reserve(mesh.vertices.size());
  for (const auto& v : mesh.vertices) s.points.emplace_back(v.x(), v.y(), v.z());
  s.polygons.reserve(mesh.triangles.size());
  for (const auto& t : mesh.triangles) {
    for (auto i : t)
      if (i >= mesh.vertices.size())
        throw Error("triangle mesh: vertex index " + std::to_string(i) + " out of range");
    s.polygons.push_back({t[0], t[1], t[2]});
  }
  return s;
}

// A triangle rotated so its smallest index comes first: two triangles on the same vertices
// have equal keys exactly when they have the same orientation.
std::array<std::size_t, 3> rotated(std::size_t a, std::size_t b, std::size_t c) {
  if (b < a && b < c) return {b, c, a};
  if (c < a && c < b) return {c, a, b};
  return {a, b, c};
}
std::array<std::size_t, 3> sorted(std::array<std::size_t, 3> t) {
  std::sort(t.begin(), t.end());
  return t;
}

std::size_t count_degenerate(const Soup& s) {
  std::size_t n = 0;
  for (const auto& p : s.polygons) n += (p[0] == p[1] || p[1] == p[2] || p[2] == p[0]);
  return n;
}

// Soup repair and consistent orientation, then a Surface_mesh (faces in polygon order).
Mesh soup_to_mesh(Soup& s) {
  PMP::repair_polygon_soup(s.points, s.polygons);
  PMP::orient_polygon_soup(s.points, s.polygons);  // may duplicate non-manifold vertices
  if (!PMP::is_polygon_soup_a_polygon_mesh(s.polygons))
    throw Error("mesh repair: CGAL could not turn the triangle soup into a polygon mesh");
  Mesh m;
  PMP::polygon_soup_to_polygon_mesh(s.points, s.polygons, m);
  return m;
}

std::string fmt_point(const Vec3& p) {
  std::ostringstream o;
  o.precision(6);
  o << '[' << p.x() << ", " << p.y() << ", " << p.z() << ']';
  return o.str();
}

}  // namespace

std::string RepairReport::summary() const {
  std::vector<std::string> parts;
  auto add = [&](std::size_t n, const char* what) {
    if (n) parts.push_back(what + std::string(" ") + std::to_string(n));
  };
  add(welded_vertices, "welded vertices");
  add(removed_degenerate, "removed degenerate triangles");
  add(removed_duplicates, "removed duplicate triangles");
  add(reoriented_faces, "reoriented faces");
  if (flipped_whole) parts.emplace_back("turned inside out mesh outward");
  std::string s;
  for (std::size_t i = 0; i < parts.size(); ++i) s += (i ? ", " : "") + parts[i];
  return s;
}

RepairReport prepare_closed_mesh(TriangleMesh& mesh, const RepairOptions& options,
                                 const std::string& file_for_errors) {
  RepairReport rep;
  if (mesh.empty())
    throw InputError(input_message(file_for_errors, options.place, "mesh has no triangles",
                                   "check that the file holds a surface mesh"));
  Soup s = to_soup(mesh);
  if (options.weld_tolerance > 0)
    rep.welded_vertices = weld_within(s, options.weld_tolerance);
  else
    rep.welded_vertices = PMP::merge_duplicate_points_in_polygon_soup(s.points, s.polygons);

  // Remember each welded triangle's orientation by its vertex set, to count afterwards what the
  // orientation steps reversed (they may reindex and duplicate points, never move them).
  std::map<std::array<std::size_t, 3>, std::array<std::size_t, 3>> before;
  for (const auto& p : s.polygons) before.emplace(sorted({p[0], p[1], p[2]}), rotated(p[0], p[1], p[2]));
  std::map<std::array<double, 3>, std::size_t> welded_index;
  for (std::size_t i = 0; i < s.points.size(); ++i)
    welded_index.emplace(std::array<double, 3>{s.points[i].x(), s.points[i].y(), s.points[i].z()}, i);

  rep.removed_degenerate = count_degenerate(s);
  const std::size_t n_before = s.polygons.size();
  Mesh m = soup_to_mesh(s);
  const std::size_t removed = n_before - m.number_of_faces();
  rep.removed_duplicates = removed > rep.removed_degenerate ? removed - rep.removed_degenerate : 0;

  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (auto h : m.halfedges()) {
    if (!m.is_border(h)) continue;
    ++rep.border_edges;
    for (auto v : {m.source(h), m.target(h)}) {
      const Point& p = m.point(v);
      lo = lo.cwiseMin(Vec3(p.x(), p.y(), p.z()));
      hi = hi.cwiseMax(Vec3(p.x(), p.y(), p.z()));
    }
  }
  if (rep.border_edges > 0) {
    rep.holes_lo = lo;
    rep.holes_hi = hi;
    const std::string weld_key = options.place.empty() ? "the weld tolerance" : options.place + ".weld";
    throw InputError(input_message(
        file_for_errors, options.place,
        "mesh is not closed: " + std::to_string(rep.border_edges) + " border edges, holes within " +
            fmt_point(lo) + "\u2013" + fmt_point(hi),
        "close the holes in your CAD/mesh tool, or raise " + weld_key + " if the gaps are tiny"));
  }
  PMP::orient_to_bound_a_volume(m);

  // Net change of orientation per triangle against the welded input.
  auto welded = [&](Mesh::Vertex_index v) {
    const Point& p = m.point(v);
    return welded_index.at({p.x(), p.y(), p.z()});
  };
  std::size_t reversed = 0, total = 0;
  for (auto f : m.faces()) {
    std::array<std::size_t, 3> t{};
    int k = 0;
    for (auto v : CGAL::vertices_around_face(m.halfedge(f), m))
      if (k < 3) t[k++] = welded(v);
    ++total;
    auto it = before.find(sorted(t));
    if (it != before.end() && it->second != rotated(t[0], t[1], t[2])) ++reversed;
  }
  if (2 * reversed > total) {
    rep.flipped_whole = true;
    rep.reoriented_faces = total - reversed;
  } else {
    rep.reoriented_faces = reversed;
  }

  if (m.number_of_vertices() > std::numeric_limits<std::uint32_t>::max())
    throw Error("mesh repair: more vertices than a TriangleMesh can index");
  mesh.vertices.clear();
  mesh.triangles.clear();
  mesh.vertices.reserve(m.number_of_vertices());
  for (auto v : m.vertices()) {
    const Point& p = m.point(v);
    mesh.vertices.emplace_back(p.x(), p.y(), p.z());
  }
  mesh.triangles.reserve(m.number_of_faces());
  for (auto f : m.faces()) {
    std::array<std::uint32_t, 3> t{};
    int k = 0;
    for (auto v : CGAL::vertices_around_face(m.halfedge(f), m))
      if (k < 3) t[k++] = static_cast<std::uint32_t>(v.idx());
    mesh.triangles.push_back(t);
  }
  return rep;
}

bool is_closed(const TriangleMesh& mesh) {
  if (mesh.empty()) return false;
  Soup s = to_soup(mesh);
  PMP::merge_duplicate_points_in_polygon_soup(s.points, s.polygons);
  return CGAL::is_closed(soup_to_mesh(s));
}

double mesh_volume(const TriangleMesh& closed_mesh) {
  Soup s = to_soup(closed_mesh);
  PMP::merge_duplicate_points_in_polygon_soup(s.points, s.polygons);
  if (!PMP::is_polygon_soup_a_polygon_mesh(s.polygons))
    throw Error("mesh volume: the triangles do not form a polygon mesh (run prepare_closed_mesh)");
  Mesh m;
  PMP::polygon_soup_to_polygon_mesh(s.points, s.polygons, m);
  if (!CGAL::is_closed(m)) throw Error("mesh volume: the mesh is not closed");
  return PMP::volume(m);
}

}  // namespace sphworks::geometry
