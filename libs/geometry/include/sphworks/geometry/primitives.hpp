#pragma once
// Closed triangle meshes of simple solids, wound counter-clockwise seen from outside (outward
// normals by the right-hand rule). Used by cases (boxes, cylinders as obstacles) and by tests
// and benchmarks (spheres, tori with known volumes). Invalid sizes throw InputError.
#include "sphworks/core/triangle_mesh.hpp"

#include <string>
#include <vector>

namespace sphworks::geometry {

/// Axis-aligned box [lo, hi], two triangles per face. `open_faces` lists faces to omit, named
/// "-x", "+x", "-y", "+y", "-z", "+z" (e.g. {"+z"} for a tank open at the top).
TriangleMesh box_mesh(const Vec3& lo, const Vec3& hi,
                      const std::vector<std::string>& open_faces = {});

/// Closed cylinder: base disc centred at `base_center`, extending `height` along `axis`
/// (any length, normalised here), regular `segments`-gon cross-section inscribed in `radius`.
TriangleMesh cylinder_mesh(const Vec3& base_center, const Vec3& axis, double radius,
                           double height, int segments);

/// Latitude-longitude sphere: two poles and n_lat - 1 rings of n_lon vertices on the sphere.
TriangleMesh uv_sphere_mesh(const Vec3& center, double radius, int n_lat, int n_lon);

/// Subdivided icosahedron: 20 * 4^subdivisions triangles, vertices on the sphere
/// (subdivision 7: 327,680 triangles).
TriangleMesh icosphere_mesh(const Vec3& center, double radius, int subdivisions);

/// Torus about the z axis through `center`: major radius R, tube radius r < R.
TriangleMesh torus_mesh(const Vec3& center, double R, double r, int n_major, int n_minor);

/// Reverses the winding of every triangle (flips all normals).
void flip_winding(TriangleMesh& mesh);

}  // namespace sphworks::geometry
