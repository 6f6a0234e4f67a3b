#pragma once
// Exact inside tests and distances against triangle surfaces (CGAL AABB trees, Epick kernel:
// exact predicates, double constructions). CGAL stays in solid.cpp behind a pimpl.
//
// Inside classification of lattice nodes works column by column: one AABB query of the
// vertical line through (x, y) finds the triangles it meets; an exact 2-D orientation test on
// the xy projection tells whether the line passes through a triangle's interior, an edge or a
// vertex, or whether the triangle is vertical. Interior crossings give z-values (in double) and
// the parity of the crossings below a node classifies it. A column with any degenerate crossing
// (edge, vertex, vertical triangle), and a node within rounding distance of a crossing, is
// classified node by node with CGAL::Side_of_triangle_mesh, which is exact.
// Convention: a node lying exactly on the surface counts as OUTSIDE.
#include "sphworks/core/particle_set.hpp"
#include "sphworks/core/triangle_mesh.hpp"

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

namespace sphworks::geometry {

/// How one column was classified.
struct ColumnOutcome {
  bool fallback = false;          ///< a degenerate crossing: the whole column went node by node
  std::size_t exact_tests = 0;    ///< nodes classified by Side_of_triangle_mesh
};

/// A closed solid bounded by an outward-oriented triangle mesh (see prepare_closed_mesh).
class Solid {
 public:
  /// Throws Error when the mesh is not a closed polygon mesh.
  explicit Solid(const TriangleMesh& closed_mesh);
  ~Solid();
  Solid(Solid&&) noexcept;
  Solid& operator=(Solid&&) noexcept;

  /// Classifies the nodes (x, y, z0 + k dz), k < n: inside[k] = 1 strictly inside, else 0.
  ColumnOutcome classify_column(double x, double y, double z0, double dz, std::size_t n,
                                std::vector<std::uint8_t>& inside) const;
  /// Same for explicit, ascending node heights z (what the lattice fill uses, so the classified
  /// nodes are bit-for-bit the positions it reports).
  ColumnOutcome classify_column(double x, double y, const std::vector<double>& z,
                                std::vector<std::uint8_t>& inside) const;

  /// Strictly inside (exact; on the surface is outside).
  bool inside(const Vec3& p) const;
  /// Squared distance to the surface.
  double squared_distance(const Vec3& p) const;
  /// Bounding box of the surface.
  Vec3 bbox_min() const;
  Vec3 bbox_max() const;
  std::size_t num_triangles() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Distances to a triangle soup, open or closed (every solid surface a fluid keeps clear of).
/// Degenerate (zero-area) triangles are skipped: their points lie on their neighbours' edges
/// in any valid mesh.
class SurfaceDistance {
 public:
  explicit SurfaceDistance(const TriangleMesh& surfaces);
  ~SurfaceDistance();
  SurfaceDistance(SurfaceDistance&&) noexcept;
  SurfaceDistance& operator=(SurfaceDistance&&) noexcept;

  /// Squared distance to the nearest triangle (infinity when there is none).
  double squared_distance(const Vec3& p) const;
  /// The nearest point of the surfaces and the index (into the constructor's mesh) of the
  /// triangle it lies on; the surfaces must not be empty.
  struct Closest {
    Vec3 point;
    std::size_t triangle;
  };
  Closest closest(const Vec3& p) const;
  /// Indices (into the constructor's mesh) of the triangles at a distance <= radius from p.
  std::vector<std::size_t> triangles_within(const Vec3& p, double radius) const;
  /// The point of triangle `triangle` (an index into the constructor's mesh, not degenerate)
  /// nearest p.
  Vec3 closest_on_triangle(std::size_t triangle, const Vec3& p) const;
  /// True when some triangle is at a distance <= d from p (a ball query that stops at the first
  /// triangle found: much cheaper than a full distance query far from the surfaces).
  bool closer_than(const Vec3& p, double d) const;
  std::size_t num_triangles() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sphworks::geometry
