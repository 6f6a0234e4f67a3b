#pragma once
// Placement of imported geometry: uniform scale, then rotations about the fixed x, y and z axes
// (in that order), then translation: p' = T + Rz Ry Rx (s p).
#include "sphworks/core/triangle_mesh.hpp"

namespace sphworks::geometry {

struct Transform {
  double scale = 1;
  Vec3 rotate_deg = Vec3::Zero();  ///< degrees about x, then y, then z (right-hand rule)
  Vec3 translate = Vec3::Zero();   ///< m
};

/// Rotation matrix Rz Ry Rx of the transform.
Eigen::Matrix3d rotation_matrix(const Transform& t);

/// Transforms every vertex. A negative scale mirrors the mesh, so the winding is reversed too
/// to keep normals outward.
void apply(const Transform& t, TriangleMesh& mesh);
Vec3 apply(const Transform& t, const Vec3& p);

}  // namespace sphworks::geometry
