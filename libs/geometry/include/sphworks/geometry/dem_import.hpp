#pragma once
// Digital elevation models (DEMs) through GDAL: ESRI ASCII grids (.asc, AAIGrid driver) and
// GeoTIFF (.tif/.tiff, GTiff driver). Each raster cell gives one node at its centre (GDAL's
// geotransform: x = x0 + (i + 1/2) dx, y = y0 + (j + 1/2) dy), each square of four nodes two
// triangles, wound so that the normals point up (+z) whatever the sign of dy.
//
// Coordinates are stored relative to `local_origin` (the lower-left node rounded down to a whole
// metre, z = 0; design §5b): at a UTM northing of 5e6 m a float has 0.5 m resolution, so
// downstream stages that keep float positions still see sub-millimetre detail.
//
// CRS: a projected CRS in metres is used as is; a geographic one (degrees) is refused unless
// `project_to` names a projected metre CRS, into which every node is transformed. A raster
// without any CRS is taken as projected metres (crs = ""), silently: local models (a flume
// bed, a lab terrain) usually carry no georeference.
#include "sphworks/core/triangle_mesh.hpp"

#include <filesystem>
#include <string>

namespace sphworks::geometry {

struct DemOptions {
  enum class NoData { Error, Interpolate, Fill } nodata = NoData::Error;
  double fill_value = 0;   ///< m, elevation given to no-data cells with NoData::Fill
  std::string place;       ///< case key prefix named in error fixes, e.g. "geometry.valley"
  std::string project_to;  ///< e.g. "EPSG:32631"; anything OGR's SetFromUserInput accepts
};

struct DemSurface {
  TriangleMesh mesh;      ///< vertices relative to local_origin
  Vec3 local_origin = Vec3::Zero();
  std::string crs;        ///< "AUTH:CODE" when known, else WKT; "" for a raster without CRS
  int nx = 0, ny = 0;     ///< nodes along the raster's columns and rows
  double cell_x = 0, cell_y = 0;  ///< cell size along columns and rows, the raster's units
};

/// Reads a DEM. Throws InputError naming the file for: a missing file, an unsupported
/// extension, a raster GDAL cannot read, fewer than 2x2 cells, no-data cells (with
/// NoData::Error: their count, the first one's row/column and the fix), geographic degrees
/// without project_to, a project_to that is not a projected metre CRS.
DemSurface read_dem(const std::filesystem::path& file, const DemOptions& options = {});

}  // namespace sphworks::geometry
