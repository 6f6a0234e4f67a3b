#include "sphworks/core/triangle_mesh.hpp"

#include <Eigen/Geometry>

namespace sphworks {

void TriangleMesh::append(const TriangleMesh& other) {
  const auto base = static_cast<std::uint32_t>(vertices.size());
  vertices.insert(vertices.end(), other.vertices.begin(), other.vertices.end());
  triangles.reserve(triangles.size() + other.triangles.size());
  for (const auto& t : other.triangles) triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
}

Vec3 TriangleMesh::face_normal(std::size_t t) const {
  const auto& f = triangles[t];
  const Vec3 n = (vertices[f[1]] - vertices[f[0]]).cross(vertices[f[2]] - vertices[f[0]]);
  const double len = n.norm();
  return len > 0 ? Vec3(n / len) : Vec3::Zero();
}

bool TriangleMesh::bounds(Vec3& lo, Vec3& hi) const {
  if (vertices.empty()) return false;
  lo = hi = vertices.front();
  for (const auto& v : vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  return true;
}

}  // namespace sphworks
