#include "sphworks/geometry/primitives.hpp"

#include "sphworks/core/error.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <string>
#include <unordered_map>

namespace sphworks::geometry {
namespace {

using Tri = std::array<std::uint32_t, 3>;
constexpr double kPi = std::numbers::pi;

void require(bool ok, const std::string& what, const std::string& fix) {
  if (!ok) throw InputError(input_message("", "", what, fix));
}

std::uint32_t add(TriangleMesh& m, const Vec3& p) {
  m.vertices.push_back(p);
  return static_cast<std::uint32_t>(m.vertices.size() - 1);
}

// Drops vertices no triangle uses (a box with open faces may leave some) and renumbers.
void drop_unused_vertices(TriangleMesh& m) {
  std::vector<std::uint32_t> map(m.vertices.size(), UINT32_MAX);
  std::vector<Vec3> kept;
  for (auto& t : m.triangles)
    for (auto& i : t) {
      if (map[i] == UINT32_MAX) {
        map[i] = static_cast<std::uint32_t>(kept.size());
        kept.push_back(m.vertices[i]);
      }
      i = map[i];
    }
  m.vertices = std::move(kept);
}

// An orthonormal pair (u, v) with u x v = a, for a unit vector a.
void basis(const Vec3& a, Vec3& u, Vec3& v) {
  const Vec3 helper = std::abs(a.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  u = a.cross(helper).normalized();
  v = a.cross(u);
}

}  // namespace

TriangleMesh box_mesh(const Vec3& lo, const Vec3& hi, const std::vector<std::string>& open_faces) {
  require((hi.array() > lo.array()).all(), "box: hi must exceed lo on every axis",
          "check the box corners");
  static const char* const kNames[6] = {"-x", "+x", "-y", "+y", "-z", "+z"};
  bool open[6] = {false, false, false, false, false, false};
  for (const auto& f : open_faces) {
    const auto* it = std::find(std::begin(kNames), std::end(kNames), f);
    require(it != std::end(kNames), "box: unknown face '" + f + "'",
            "name faces -x, +x, -y, +y, -z or +z");
    open[it - std::begin(kNames)] = true;
  }
  TriangleMesh m;
  // Corner c has bit 0 -> x = hi, bit 1 -> y = hi, bit 2 -> z = hi.
  for (int c = 0; c < 8; ++c)
    m.vertices.emplace_back(c & 1 ? hi.x() : lo.x(), c & 2 ? hi.y() : lo.y(),
                            c & 4 ? hi.z() : lo.z());
  // Each face's corners counter-clockwise seen from outside, in kNames order.
  static const int kFaces[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4},
                                   {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
  for (int f = 0; f < 6; ++f) {
    if (open[f]) continue;
    const auto* q = kFaces[f];
    m.triangles.push_back({Tri::value_type(q[0]), Tri::value_type(q[1]), Tri::value_type(q[2])});
    m.triangles.push_back({Tri::value_type(q[0]), Tri::value_type(q[2]), Tri::value_type(q[3])});
  }
  drop_unused_vertices(m);
  return m;
}

TriangleMesh cylinder_mesh(const Vec3& base_center, const Vec3& axis, double radius,
                           double height, int segments) {
  require(radius > 0 && height > 0, "cylinder: radius and height must be positive",
          "check the cylinder's size");
  require(axis.norm() > 0, "cylinder: axis must be non-zero", "give an axis direction");
  require(segments >= 3, "cylinder: segments must be at least 3", "use more segments");
  const Vec3 a = axis.normalized();
  Vec3 u, v;
  basis(a, u, v);
  const Vec3 top_center = base_center + height * a;
  TriangleMesh m;
  const auto n = static_cast<std::uint32_t>(segments);
  m.vertices.reserve(2 * n + 2);
  m.triangles.reserve(4 * n);
  for (std::uint32_t k = 0; k < n; ++k) {
    const double phi = 2 * kPi * k / n;
    const Vec3 r = radius * (std::cos(phi) * u + std::sin(phi) * v);
    m.vertices.push_back(base_center + r);  // 2k: bottom ring
    m.vertices.push_back(top_center + r);   // 2k + 1: top ring
  }
  const std::uint32_t cb = add(m, base_center), ct = add(m, top_center);
  for (std::uint32_t k = 0; k < n; ++k) {
    const std::uint32_t b0 = 2 * k, t0 = 2 * k + 1, b1 = 2 * ((k + 1) % n), t1 = b1 + 1;
    // (u, v, a) is right-handed, so rings run counter-clockwise seen from +a.
    m.triangles.push_back({b0, b1, t1});
    m.triangles.push_back({b0, t1, t0});
    m.triangles.push_back({ct, t0, t1});  // top cap, seen from +a
    m.triangles.push_back({cb, b1, b0});  // bottom cap, seen from -a
  }
  return m;
}

TriangleMesh uv_sphere_mesh(const Vec3& center, double radius, int n_lat, int n_lon) {
  require(radius > 0, "sphere: radius must be positive", "check the sphere's size");
  require(n_lat >= 2 && n_lon >= 3, "sphere: need n_lat >= 2 and n_lon >= 3",
          "use more divisions");
  TriangleMesh m;
  const auto nl = static_cast<std::uint32_t>(n_lon);
  const std::uint32_t south = add(m, center - radius * Vec3::UnitZ());
  for (int i = 1; i < n_lat; ++i) {
    const double theta = -kPi / 2 + kPi * i / n_lat;
    for (std::uint32_t k = 0; k < nl; ++k) {
      const double phi = 2 * kPi * k / nl;
      m.vertices.push_back(center + radius * Vec3(std::cos(theta) * std::cos(phi),
                                                  std::cos(theta) * std::sin(phi),
                                                  std::sin(theta)));
    }
  }
  const std::uint32_t north = add(m, center + radius * Vec3::UnitZ());
  auto ring = [&](int i, std::uint32_t k) { return 1 + (i - 1) * nl + k % nl; };
  for (std::uint32_t k = 0; k < nl; ++k) {
    m.triangles.push_back({south, ring(1, k + 1), ring(1, k)});
    for (int i = 1; i + 1 < n_lat; ++i) {
      m.triangles.push_back({ring(i, k), ring(i, k + 1), ring(i + 1, k + 1)});
      m.triangles.push_back({ring(i, k), ring(i + 1, k + 1), ring(i + 1, k)});
    }
    m.triangles.push_back({north, ring(n_lat - 1, k), ring(n_lat - 1, k + 1)});
  }
  return m;
}

TriangleMesh icosphere_mesh(const Vec3& center, double radius, int subdivisions) {
  require(radius > 0, "icosphere: radius must be positive", "check the sphere's size");
  require(subdivisions >= 0 && subdivisions <= 10, "icosphere: subdivisions must be in [0, 10]",
          "use fewer subdivisions");
  const double g = (1 + std::sqrt(5.0)) / 2;
  TriangleMesh m;
  for (const Vec3& p : {Vec3(-1, g, 0), Vec3(1, g, 0), Vec3(-1, -g, 0), Vec3(1, -g, 0),
                        Vec3(0, -1, g), Vec3(0, 1, g), Vec3(0, -1, -g), Vec3(0, 1, -g),
                        Vec3(g, 0, -1), Vec3(g, 0, 1), Vec3(-g, 0, -1), Vec3(-g, 0, 1)})
    m.vertices.push_back(p.normalized());
  m.triangles = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                 {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                 {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                 {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  // Each level splits every triangle in four; an edge's midpoint is shared by its two
  // triangles through a map keyed by the edge's sorted vertex pair.
  std::unordered_map<std::uint64_t, std::uint32_t> midpoint;
  for (int level = 0; level < subdivisions; ++level) {
    midpoint.clear();
    midpoint.reserve(m.triangles.size() * 2);
    std::vector<Tri> next;
    next.reserve(m.triangles.size() * 4);
    m.vertices.reserve(m.vertices.size() + m.triangles.size() * 3 / 2);
    auto mid = [&](std::uint32_t a, std::uint32_t b) {
      const std::uint64_t key = (std::uint64_t(std::min(a, b)) << 32) | std::max(a, b);
      auto [it, inserted] = midpoint.try_emplace(key, 0);
      if (inserted) it->second = add(m, (m.vertices[a] + m.vertices[b]).normalized());
      return it->second;
    };
    for (const auto& t : m.triangles) {
      const std::uint32_t ab = mid(t[0], t[1]), bc = mid(t[1], t[2]), ca = mid(t[2], t[0]);
      next.push_back({t[0], ab, ca});
      next.push_back({t[1], bc, ab});
      next.push_back({t[2], ca, bc});
      next.push_back({ab, bc, ca});
    }
    m.triangles = std::move(next);
  }
  for (auto& v : m.vertices) v = center + radius * v;
  return m;
}

TriangleMesh torus_mesh(const Vec3& center, double R, double r, int n_major, int n_minor) {
  require(r > 0 && R > r, "torus: need 0 < r < R", "check the torus radii");
  require(n_major >= 3 && n_minor >= 3, "torus: need n_major >= 3 and n_minor >= 3",
          "use more divisions");
  TriangleMesh m;
  const auto na = static_cast<std::uint32_t>(n_major), nb = static_cast<std::uint32_t>(n_minor);
  m.vertices.reserve(na * nb);
  m.triangles.reserve(2 * na * nb);
  for (std::uint32_t i = 0; i < na; ++i) {
    const double phi = 2 * kPi * i / na;
    for (std::uint32_t j = 0; j < nb; ++j) {
      const double psi = 2 * kPi * j / nb;
      const double rho = R + r * std::cos(psi);
      m.vertices.push_back(center + Vec3(rho * std::cos(phi), rho * std::sin(phi),
                                         r * std::sin(psi)));
    }
  }
  auto id = [&](std::uint32_t i, std::uint32_t j) { return (i % na) * nb + j % nb; };
  // d/dphi x d/dpsi points outward from the tube: (i, j) -> (i+1, j) -> (i+1, j+1) is CCW.
  for (std::uint32_t i = 0; i < na; ++i)
    for (std::uint32_t j = 0; j < nb; ++j) {
      m.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return m;
}

void flip_winding(TriangleMesh& mesh) {
  for (auto& t : mesh.triangles) std::swap(t[1], t[2]);
}

}  // namespace sphworks::geometry
