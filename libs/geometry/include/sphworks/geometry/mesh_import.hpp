#pragma once
// Surface-mesh import: every format through the library made for it. Meshes (.stl .obj .ply)
// go through assimp, CAD (.step .stp .iges .igs .brep) through gmsh's OpenCASCADE kernel,
// which meshes the surfaces at a size the case gives. The result is one TriangleMesh per file,
// in metres after `scale`, with every vertex finite and at least one triangle.
//
// Orientation: mesh formats keep the file's winding; CAD surfaces keep gmsh's per-surface
// orientation, which need not be outward. Orienting a closed mesh outward is the job of the
// CGAL repair step, which runs after import.
//
// Precision: assimp stores coordinates as float (binary STL is float by definition), so a mesh
// in raw UTM coordinates loses metres of precision: shift such meshes to a local origin first.
#include "sphworks/core/triangle_mesh.hpp"

#include <filesystem>

namespace sphworks::geometry {

struct ImportOptions {
  double scale = 1.0;          ///< multiplies every coordinate (e.g. 0.001 for a mesh in mm)
  double cad_mesh_size = 0.0;  ///< m, target edge length for CAD surfaces; > 0 required for CAD
};

/// Reads a surface mesh, dispatching on the extension (case-insensitive). Throws InputError
/// naming the file for: a missing or empty file, an unsupported extension (listing the
/// supported ones), a file the library cannot read (its own message included), a truncated
/// binary STL (expected vs actual size), no triangles, a non-finite vertex (its index).
TriangleMesh read_mesh(const std::filesystem::path& file, const ImportOptions& options = {});

/// True if read_mesh handles this file's extension.
bool is_supported_mesh_file(const std::filesystem::path& file);

namespace detail {
// The per-library readers behind read_mesh. They assume the file exists and is not empty,
// and return the mesh unscaled and unvalidated (read_mesh scales and checks it).

/// assimp: Triangulate + JoinIdenticalVertices (nothing that alters geometry); all meshes of
/// the scene merged with their node transforms applied; coincident vertices welded.
TriangleMesh read_mesh_assimp(const std::filesystem::path& file);

/// gmsh (OpenCASCADE): opens the CAD file, meshes its surfaces with a uniform edge length
/// `mesh_size` and returns all surface triangles. STEP/IGES coordinates are converted to metres
/// from the unit the file declares (usually mm); BREP has no unit and is read as it is. gmsh
/// is initialised and finalised inside the call (serialised by a mutex), so it must not be
/// initialised elsewhere in the process at the same time. OpenCASCADE prints its own parse
/// errors to stdout; they also end up in the InputError.
TriangleMesh read_cad_gmsh(const std::filesystem::path& file, double mesh_size);
}  // namespace detail

}  // namespace sphworks::geometry
