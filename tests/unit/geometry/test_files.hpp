#pragma once
// Writers of geometry files for tests: each format through a plain writer (mesh formats) or
// the library that owns it (STEP through gmsh's OpenCASCADE kernel, GeoTIFF through GDAL), so
// the readers are tested against files made independently of them. Library target:
// sphworks_geometry_test_files. Every writer throws sphworks::Error when it cannot write.
#include "sphworks/core/triangle_mesh.hpp"

#include <Eigen/Geometry>  // cross(); sphworks/core includes Eigen/Core only

#include <array>
#include <filesystem>
#include <optional>
#include <vector>

namespace sphworks::test {

/// ASCII STL ("solid ... endsolid"), full double precision, per-facet normals.
void write_stl_ascii(const std::filesystem::path& file, const TriangleMesh& mesh);

/// Binary STL (float32 coordinates). With header_starts_with_solid the 80-byte header begins
/// with "solid" — legal, and the classic trap for readers that sniff the first bytes.
void write_stl_binary(const std::filesystem::path& file, const TriangleMesh& mesh,
                      bool header_starts_with_solid = false);

/// Wavefront OBJ: "v x y z" lines and 1-based "f a b c" faces.
void write_obj(const std::filesystem::path& file, const TriangleMesh& mesh);

/// ASCII PLY: double x, y, z per vertex, "3 a b c" faces.
void write_ply(const std::filesystem::path& file, const TriangleMesh& mesh);

/// CAD solids through gmsh (OpenCASCADE), written in metres (STEP files declare mm, the
/// coordinates are converted). The extension picks the format: .step/.stp or .brep.
void write_step_box(const std::filesystem::path& file, const Vec3& lo, const Vec3& hi);
void write_step_sphere(const std::filesystem::path& file, const Vec3& center, double radius);

/// ESRI ASCII grid: nx columns, ny rows, (x0, y0) the lower-left CORNER of the grid (header
/// xllcorner/yllcorner), square cells. `values` row-major as in the file: row 0 is the
/// NORTHERNMOST row, values[j * nx + i]. Cells equal to `nodata` are no-data.
void write_esri_ascii(const std::filesystem::path& file, int nx, int ny, double x0, double y0,
                      double cell, const std::vector<double>& values, double nodata = -9999);

/// GeoTIFF (GDAL GTiff driver, one Float64 band). `geotransform` as GDAL's: x = gt[0] +
/// (i) gt[1] + (j) gt[2], y = gt[3] + (i) gt[4] + (j) gt[5] at pixel corners (north-up rasters
/// have gt[5] < 0). `values` row-major, values[j * nx + i]. `epsg` = 0 writes no CRS.
void write_geotiff(const std::filesystem::path& file, int nx, int ny,
                   const std::array<double, 6>& geotransform, const std::vector<double>& values,
                   std::optional<double> nodata, int epsg);

/// Total area of the triangles (test measure).
inline double mesh_area(const TriangleMesh& m) {
  double a = 0;
  for (const auto& t : m.triangles)
    a += 0.5 * (m.vertices[t[1]] - m.vertices[t[0]]).cross(m.vertices[t[2]] - m.vertices[t[0]]).norm();
  return a;
}

/// Signed enclosed volume by the divergence theorem, sum of (a . (b x c)) / 6: positive for a
/// closed mesh with outward normals (test measure).
inline double mesh_volume(const TriangleMesh& m) {
  double v = 0;
  for (const auto& t : m.triangles)
    v += m.vertices[t[0]].dot(m.vertices[t[1]].cross(m.vertices[t[2]])) / 6.0;
  return v;
}

}  // namespace sphworks::test
