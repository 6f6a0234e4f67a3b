// DEMs through GDAL: ESRI ASCII grids and GeoTIFF, nodes at cell centres, local origin.
#include "sphworks/geometry/dem_import.hpp"

#include "sphworks/core/error.hpp"

#include <cpl_error.h>
#include <gdal_alg.h>
#include <gdal_priv.h>
#include <ogr_spatialref.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <memory>
#include <mutex>
#include <sstream>
#include <string>
#include <vector>

namespace sphworks::geometry {
namespace {

void register_gdal_drivers() {
  static std::once_flag once;
  std::call_once(once, [] { GDALAllRegister(); });
}

// GDAL prints its errors to stderr by default; inside read_dem they become InputErrors, so
// the default printer is silenced for the call (the handler stack is per thread).
struct QuietGdal {
  QuietGdal() {
    CPLPushErrorHandler(CPLQuietErrorHandler);
    CPLErrorReset();
  }
  ~QuietGdal() { CPLPopErrorHandler(); }
  QuietGdal(const QuietGdal&) = delete;
  QuietGdal& operator=(const QuietGdal&) = delete;
};

std::string gdal_error() {
  const char* m = CPLGetLastErrorMsg();
  return m && *m ? m : "unknown GDAL error";
}

std::string crs_name(const OGRSpatialReference& s) {
  const char* auth = s.GetAuthorityName(nullptr);
  const char* code = s.GetAuthorityCode(nullptr);
  if (auth && code) return std::string(auth) + ":" + code;
  char* wkt = nullptr;
  s.exportToWkt(&wkt);
  std::string out = wkt ? wkt : "";
  CPLFree(wkt);
  return out;
}

/// Fills no-data cells from their valid neighbourhood with GDAL's own interpolation
/// (GDALFillNodata: inverse-distance weighting along search rays), on an in-memory copy.
template <class Fail>
void interpolate_nodata(std::vector<double>& z, const std::vector<std::uint8_t>& valid, int nx,
                        int ny, Fail& fail) {
  GDALDriver* mem = GetGDALDriverManager()->GetDriverByName("MEM");
  if (!mem) fail("GDAL has no in-memory driver", "reinstall GDAL");
  std::unique_ptr<GDALDataset> data(mem->Create("", nx, ny, 1, GDT_Float64, nullptr));
  std::unique_ptr<GDALDataset> mask(mem->Create("", nx, ny, 1, GDT_Byte, nullptr));
  auto* zb = data->GetRasterBand(1);
  auto* mb = mask->GetRasterBand(1);
  std::vector<std::uint8_t> m(valid);
  if (zb->RasterIO(GF_Write, 0, 0, nx, ny, z.data(), nx, ny, GDT_Float64, 0, 0, nullptr) != CE_None ||
      mb->RasterIO(GF_Write, 0, 0, nx, ny, m.data(), nx, ny, GDT_Byte, 0, 0, nullptr) != CE_None ||
      GDALFillNodata(zb, mb, std::max(nx, ny), 0, 0, nullptr, nullptr, nullptr) != CE_None ||
      zb->RasterIO(GF_Read, 0, 0, nx, ny, z.data(), nx, ny, GDT_Float64, 0, 0, nullptr) != CE_None)
    fail("cannot interpolate the no-data cells: " + gdal_error(), "repair the DEM");
}

}  // namespace

DemSurface read_dem(const std::filesystem::path& file, const DemOptions& options) {
  const std::string name = file.string();
  const std::string place = options.place.empty() ? "geometry.NAME" : options.place;
  auto fail = [&](const std::string& what, const std::string& fix) {
    throw InputError(input_message(name, "", what, fix));
  };
  std::string ext = file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  const char* driver = ext == ".asc" ? "AAIGrid" : (ext == ".tif" || ext == ".tiff") ? "GTiff" : nullptr;
  if (!driver) fail("unsupported DEM format '" + ext + "'", "use .asc (ESRI ASCII grid), .tif or .tiff (GeoTIFF)");
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec))
    fail("DEM file not found", "check the path (relative paths start at the case file)");

  register_gdal_drivers();
  QuietGdal quiet;
  // Only the driver the extension names may open the file: a mislabelled file fails clearly.
  const char* const allowed[] = {driver, nullptr};
  GDALDatasetUniquePtr ds(
      GDALDataset::Open(name.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY, allowed));
  if (!ds) fail("cannot read the DEM: " + gdal_error(), "check that the file is a valid " +
                                                            std::string(driver) + " raster");
  const int nx = ds->GetRasterXSize(), ny = ds->GetRasterYSize();
  if (ds->GetRasterCount() < 1 || nx < 2 || ny < 2)
    fail("the DEM needs one band of at least 2 x 2 cells (has " + std::to_string(nx) + " x " +
             std::to_string(ny) + ")",
         "export a larger raster");
  double gt[6];
  if (ds->GetGeoTransform(gt) != CE_None)
    fail("the DEM has no georeferencing (geotransform)", "export it with its cell size and origin");

  std::vector<double> z(static_cast<std::size_t>(nx) * ny);
  GDALRasterBand* band = ds->GetRasterBand(1);
  if (band->RasterIO(GF_Read, 0, 0, nx, ny, z.data(), nx, ny, GDT_Float64, 0, 0, nullptr) != CE_None)
    fail("cannot read the DEM's elevations: " + gdal_error(), "repair the DEM");

  // No-data cells: the band's declared value, and NaN whatever is declared.
  int has_nodata = 0;
  const double nodata = band->GetNoDataValue(&has_nodata);
  std::size_t bad = 0, first = 0;
  std::vector<std::uint8_t> valid(z.size(), 1);
  for (std::size_t k = 0; k < z.size(); ++k)
    if (std::isnan(z[k]) || (has_nodata && z[k] == nodata)) {
      if (bad++ == 0) first = k;
      valid[k] = 0;
      if (options.nodata == DemOptions::NoData::Fill) z[k] = options.fill_value;
    }
  if (bad && options.nodata == DemOptions::NoData::Error) {
    std::ostringstream what;
    what << bad << " no-data cell" << (bad > 1 ? "s" : "") << ", the first at row " << first / nx
         << ", column " << first % nx << " (0-based, row 0 = first row of the raster)";
    fail(what.str(), "set " + place + ".nodata = \"interpolate\", or \"fill\" with " + place +
                         ".nodata_fill = <elevation m>, or repair the DEM");
  }
  if (bad && options.nodata == DemOptions::NoData::Interpolate) {
    if (bad == z.size()) fail("every cell of the DEM is no-data", "export the DEM again");
    interpolate_nodata(z, valid, nx, ny, fail);
  }

  DemSurface out;
  out.nx = nx;
  out.ny = ny;
  out.cell_x = std::hypot(gt[1], gt[4]);
  out.cell_y = std::hypot(gt[2], gt[5]);

  // Node (i, j) at the centre of column i, row j (GDAL's pixel-centre convention).
  std::vector<double> x(z.size()), y(z.size());
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const std::size_t k = static_cast<std::size_t>(j) * nx + i;
      x[k] = gt[0] + (i + 0.5) * gt[1] + (j + 0.5) * gt[2];
      y[k] = gt[3] + (i + 0.5) * gt[4] + (j + 0.5) * gt[5];
    }

  const OGRSpatialReference* src = ds->GetSpatialRef();
  const bool has_crs = src && !src->IsEmpty();
  if (has_crs && src->IsGeographic() && options.project_to.empty())
    fail("DEM is in geographic degrees (" + crs_name(*src) + ")",
         "reproject it (gdalwarp -t_srs EPSG:326xx) or set " + place + ".project_to");
  if (!options.project_to.empty()) {
    if (!has_crs)
      fail("project_to is set but the DEM has no CRS to project from",
           "give the DEM its CRS (gdal_edit.py -a_srs ...) or remove project_to");
    OGRSpatialReference dst;
    if (dst.SetFromUserInput(options.project_to.c_str()) != OGRERR_NONE)
      fail("project_to '" + options.project_to + "' is not a known CRS", "use e.g. EPSG:32631");
    if (!dst.IsProjected() || std::abs(dst.GetLinearUnits() - 1.0) > 1e-12)
      fail("project_to '" + options.project_to + "' is not a projected CRS in metres",
           "use a metre CRS such as a UTM zone (EPSG:326xx or EPSG:327xx)");
    // Longitude first, as GDAL rasters store it, whatever the authority's axis order says.
    OGRSpatialReference from(*src);
    from.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
    dst.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
    std::unique_ptr<OGRCoordinateTransformation> ct(OGRCreateCoordinateTransformation(&from, &dst));
    if (!ct) fail("cannot transform the DEM into " + options.project_to + ": " + gdal_error(),
                  "choose a project_to covering the DEM");
    std::vector<int> ok(x.size(), 0);
    if (!ct->Transform(x.size(), x.data(), y.data(), nullptr, ok.data()) ||
        std::find(ok.begin(), ok.end(), 0) != ok.end())
      fail("some DEM nodes cannot be transformed into " + options.project_to,
           "choose a project_to covering the DEM");
    out.crs = options.project_to;
  } else if (has_crs) {
    if (std::abs(src->GetLinearUnits() - 1.0) > 1e-12)
      fail("the DEM's CRS (" + crs_name(*src) + ") is not in metres",
           "reproject it to a metre CRS or set " + place + ".project_to");
    out.crs = crs_name(*src);
  }

  // Local origin: the lower-left corner of the nodes, rounded down to a whole metre, so the
  // stored coordinates are small and exact to well below a millimetre.
  const double x_min = *std::min_element(x.begin(), x.end());
  const double y_min = *std::min_element(y.begin(), y.end());
  out.local_origin = Vec3(std::floor(x_min), std::floor(y_min), 0.0);
  auto& m = out.mesh;
  m.vertices.resize(z.size());
  for (std::size_t k = 0; k < z.size(); ++k)
    m.vertices[k] = Vec3(x[k] - out.local_origin.x(), y[k] - out.local_origin.y(), z[k]);

  // (i, j) -> (i+1, j) -> (i, j+1) turns counter-clockwise in map view iff the geotransform's
  // determinant is positive; a north-up raster (dy < 0) has it negative, so swap.
  const bool ccw = gt[1] * gt[5] - gt[2] * gt[4] > 0;
  m.triangles.reserve(2 * static_cast<std::size_t>(nx - 1) * (ny - 1));
  auto id = [nx](int i, int j) { return static_cast<std::uint32_t>(j * nx + i); };
  for (int j = 0; j + 1 < ny; ++j)
    for (int i = 0; i + 1 < nx; ++i) {
      const std::uint32_t a = id(i, j), b = id(i + 1, j), c = id(i, j + 1), d = id(i + 1, j + 1);
      if (ccw) {
        m.triangles.push_back({a, b, d});
        m.triangles.push_back({a, d, c});
      } else {
        m.triangles.push_back({a, d, b});
        m.triangles.push_back({a, c, d});
      }
    }
  return out;
}

}  // namespace sphworks::geometry
