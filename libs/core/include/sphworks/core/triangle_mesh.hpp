#pragma once
// A triangle mesh as plain data: what geometry import produces, what the surface-set file
// stores, and what CGAL is fed from. Triangles index into `vertices`, counter-clockwise seen
// from the side the outward normal points to.
#include "sphworks/core/particle_set.hpp"

#include <array>
#include <cstdint>
#include <vector>

namespace sphworks {

struct TriangleMesh {
  std::vector<Vec3> vertices;
  std::vector<std::array<std::uint32_t, 3>> triangles;

  std::size_t num_vertices() const { return vertices.size(); }
  std::size_t num_triangles() const { return triangles.size(); }
  bool empty() const { return triangles.empty(); }
  /// Appends another mesh (indices shifted).
  void append(const TriangleMesh& other);
  /// Unit normal of triangle t by the right-hand rule (zero for a degenerate triangle).
  Vec3 face_normal(std::size_t t) const;
  /// Axis-aligned bounds of the vertices; returns false for an empty mesh.
  bool bounds(Vec3& lo, Vec3& hi) const;
};

}  // namespace sphworks
