#pragma once
// Turning an imported triangle mesh into a closed, consistently outward-oriented surface that
// inside tests can trust. The heavy lifting is CGAL Polygon Mesh Processing (soup repair,
// orientation, closedness, volume orientation); welding vertices within a tolerance is the one
// step CGAL has no function for. CGAL stays inside mesh_repair.cpp.
#include "sphworks/core/particle_set.hpp"
#include "sphworks/core/triangle_mesh.hpp"

#include <cstddef>
#include <string>

namespace sphworks::geometry {

struct RepairOptions {
  /// Vertices closer than this (metres) are merged into one. 0: only exact duplicates.
  double weld_tolerance = 0;
  /// Case-file table that describes this mesh (e.g. "geometry.reservoir"), named in the fix
  /// of the "not closed" error ("raise geometry.reservoir.weld"); may be empty.
  std::string place;
};

/// What prepare_closed_mesh changed.
struct RepairReport {
  std::size_t welded_vertices = 0;     ///< vertices merged into another one
  std::size_t removed_degenerate = 0;  ///< triangles with a repeated vertex (after welding)
  std::size_t removed_duplicates = 0;  ///< triangles repeating another one (either orientation)
  std::size_t reoriented_faces = 0;    ///< triangles reversed to agree with their neighbours
  bool flipped_whole = false;          ///< the mesh was inside out and was turned as a whole
  std::size_t border_edges = 0;        ///< edges with one adjacent triangle (0 on success)
  Vec3 holes_lo = Vec3::Zero(), holes_hi = Vec3::Zero();  ///< bounding box of the border edges
  /// One line, e.g. "welded 12 vertices, reoriented 2 faces"; "" when nothing changed.
  std::string summary() const;
};

/// Welds, repairs (duplicates, degenerate triangles), orients consistently, checks that the
/// surface is closed and orients it to bound a volume (outward normals); writes the repaired
/// triangles back into `mesh`. Throws InputError naming `file_for_errors` when the mesh has
/// border edges ("mesh is not closed: N border edges, holes within [...]-[...]") or no triangle.
RepairReport prepare_closed_mesh(TriangleMesh& mesh, const RepairOptions& options,
                                 const std::string& file_for_errors);

/// True when the triangles (exact duplicate vertices merged, no other change) form a closed
/// surface: every edge has two adjacent triangles after CGAL's soup orientation.
bool is_closed(const TriangleMesh& mesh);

/// Enclosed volume of a closed, outward-oriented mesh (CGAL PMP::volume), m^3; negative when
/// the mesh is inside out. Throws Error when the mesh is not a closed polygon mesh.
double mesh_volume(const TriangleMesh& closed_mesh);

}  // namespace sphworks::geometry
