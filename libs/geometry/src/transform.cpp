#include "sphworks/geometry/transform.hpp"

#include "sphworks/geometry/primitives.hpp"

#include <Eigen/Geometry>
#include <numbers>

namespace sphworks::geometry {

Eigen::Matrix3d rotation_matrix(const Transform& t) {
  const double k = std::numbers::pi / 180.0;
  // Fixed-axis rotations applied x first: the matrix product reads right to left.
  return (Eigen::AngleAxisd(t.rotate_deg.z() * k, Vec3::UnitZ()) *
          Eigen::AngleAxisd(t.rotate_deg.y() * k, Vec3::UnitY()) *
          Eigen::AngleAxisd(t.rotate_deg.x() * k, Vec3::UnitX()))
      .toRotationMatrix();
}

Vec3 apply(const Transform& t, const Vec3& p) {
  return t.translate + rotation_matrix(t) * (t.scale * p);
}

void apply(const Transform& t, TriangleMesh& mesh) {
  const Eigen::Matrix3d r = rotation_matrix(t) * t.scale;
  for (auto& v : mesh.vertices) v = t.translate + r * v;
  // A mirror turns counter-clockwise into clockwise: restore outward normals.
  if (t.scale < 0) flip_winding(mesh);
}

}  // namespace sphworks::geometry
