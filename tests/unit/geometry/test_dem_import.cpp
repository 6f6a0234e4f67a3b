// DEM import through GDAL: georeferencing of ESRI ASCII grids and GeoTIFFs, winding, local
// origin precision at UTM coordinates, no-data handling, geographic CRS refusal/projection.
#include "sphworks/core/error.hpp"
#include "sphworks/geometry/dem_import.hpp"
#include "test_files.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>
#include <ogr_spatialref.h>

#include <algorithm>
#include <cmath>
#include <memory>

using namespace sphworks;
using namespace sphworks::geometry;
namespace fs = std::filesystem;

namespace {

struct Node {
  double x, y, z;
};

// Expected nodes of a north-up grid written by write_esri_ascii / a gt with dy < 0.
std::vector<Node> grid_nodes(int nx, int ny, double x_left, double y_top, double dx, double dy,
                             const std::vector<double>& z) {
  std::vector<Node> n;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i)
      n.push_back({x_left + (i + 0.5) * dx, y_top + (j + 0.5) * dy, z[j * nx + i]});
  return n;
}

// Each expected node must be a vertex (absolute = local + origin) within tol.
void expect_nodes(const DemSurface& s, const std::vector<Node>& nodes, double tol) {
  ASSERT_EQ(s.mesh.num_vertices(), nodes.size());
  for (const auto& n : nodes) {
    double best = 1e300;
    for (const auto& v : s.mesh.vertices) {
      const Vec3 a = v + s.local_origin;
      best = std::min(best, (a - Vec3(n.x, n.y, n.z)).norm());
    }
    EXPECT_LT(best, tol) << "node " << n.x << ", " << n.y;
  }
}

void expect_normals_up(const DemSurface& s) {
  for (std::size_t t = 0; t < s.mesh.num_triangles(); ++t)
    ASSERT_GT(s.mesh.face_normal(t).z(), 0.1) << "triangle " << t;
}

std::vector<double> ramp(int nx, int ny) {
  std::vector<double> z;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) z.push_back(10.0 + 0.25 * i - 0.5 * j + 0.125 * i * j);
  return z;
}

std::string error_of(const fs::path& f, const DemOptions& o = {}) {
  try {
    read_dem(f, o);
  } catch (const InputError& e) {
    EXPECT_EQ(sphworks::test::count_lines(e.what()), 1) << e.what();
    EXPECT_NE(std::string(e.what()).find(f.string()), std::string::npos) << e.what();
    return e.what();
  }
  return "";
}
bool has(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

}  // namespace

TEST(DemImport, EsriAsciiGridNodesAtCellCentres) {
  const auto dir = sphworks::test::scratch_dir();
  const int nx = 5, ny = 4;
  const auto z = ramp(nx, ny);
  test::write_esri_ascii(dir / "bed.asc", nx, ny, 1000.0, 2000.0, 2.0, z);
  const DemSurface s = read_dem(dir / "bed.asc");
  EXPECT_EQ(s.nx, nx);
  EXPECT_EQ(s.ny, ny);
  EXPECT_DOUBLE_EQ(s.cell_x, 2.0);
  EXPECT_DOUBLE_EQ(s.cell_y, 2.0);
  EXPECT_EQ(s.crs, "");  // no .prj beside the grid: local metres
  EXPECT_EQ(s.mesh.num_triangles(), 2u * (nx - 1) * (ny - 1));
  // Row 0 is the north row: its centres are half a cell below the top edge y0 + ny * cell.
  expect_nodes(s, grid_nodes(nx, ny, 1000.0, 2000.0 + ny * 2.0, 2.0, -2.0, z), 1e-9);
  EXPECT_EQ(s.local_origin, Vec3(1001, 2001, 0));  // lower-left node, whole metres
  expect_normals_up(s);
  // Map-view area of the triangles covers the node hull exactly.
  double a = 0;
  for (std::size_t t = 0; t < s.mesh.num_triangles(); ++t) {
    const auto& f = s.mesh.triangles[t];
    const Vec3 e = (s.mesh.vertices[f[1]] - s.mesh.vertices[f[0]])
                       .cross(s.mesh.vertices[f[2]] - s.mesh.vertices[f[0]]);
    a += 0.5 * e.z();
  }
  EXPECT_NEAR(a, (nx - 1) * (ny - 1) * 4.0, 1e-9);
}

TEST(DemImport, UtmCoordinatesKeepSubMillimetrePrecision) {
  const auto dir = sphworks::test::scratch_dir();
  const int nx = 6, ny = 5;
  const double x0 = 500000.123456, y0 = 5000000.654321, cell = 0.5;
  const auto z = ramp(nx, ny);
  const auto expected = grid_nodes(nx, ny, x0, y0 + ny * cell, cell, -cell, z);
  test::write_esri_ascii(dir / "utm.asc", nx, ny, x0, y0, cell, z);
  test::write_geotiff(dir / "utm.tif", nx, ny, {x0, cell, 0, y0 + ny * cell, 0, -cell}, z,
                      std::nullopt, 32631);
  for (const char* name : {"utm.asc", "utm.tif"}) {
    SCOPED_TRACE(name);
    const DemSurface s = read_dem(dir / name);
    EXPECT_EQ(s.local_origin, Vec3(500000, 5000000, 0));
    expect_nodes(s, expected, 1e-6);
    for (const auto& v : s.mesh.vertices) {
      EXPECT_LT(std::abs(v.x()), 4.0);  // small: within the grid's few metres
      EXPECT_LT(std::abs(v.y()), 4.0);
      // Local coordinates survive float storage to well under a millimetre.
      EXPECT_LT(std::abs(static_cast<float>(v.y()) - v.y()), 1e-6);
    }
    expect_normals_up(s);
  }
  EXPECT_EQ(read_dem(dir / "utm.tif").crs, "EPSG:32631");
}

TEST(DemImport, SouthUpGeoTiffStillFacesUp) {
  const auto dir = sphworks::test::scratch_dir();
  const int nx = 4, ny = 3;
  const auto z = ramp(nx, ny);
  // dy > 0: row 0 is the southern row.
  test::write_geotiff(dir / "south_up.tiff", nx, ny, {200.0, 1.0, 0, 300.0, 0, 1.0}, z,
                      std::nullopt, 0);
  const DemSurface s = read_dem(dir / "south_up.tiff");
  EXPECT_EQ(s.crs, "");
  expect_nodes(s, grid_nodes(nx, ny, 200.0, 300.0, 1.0, 1.0, z), 1e-9);
  expect_normals_up(s);
}

TEST(DemImport, NoDataIsAnErrorOrFilled) {
  const auto dir = sphworks::test::scratch_dir();
  const int nx = 4, ny = 3;
  auto z = ramp(nx, ny);
  z[1 * nx + 2] = -9999;
  z[2 * nx + 0] = -9999;
  test::write_esri_ascii(dir / "holes.asc", nx, ny, 0.0, 0.0, 1.0, z, -9999);
  const std::string m = error_of(dir / "holes.asc");
  EXPECT_TRUE(has(m, "2 no-data cells") && has(m, "row 1, column 2")) << m;
  EXPECT_TRUE(has(m, "nodata = \"interpolate\"") && has(m, "\"fill\"") && has(m, "nodata_fill"))
      << m;

  // Interpolated from the valid cells: no hole stays, values within the ramp's range.
  DemOptions interp;
  interp.nodata = DemOptions::NoData::Interpolate;
  const DemSurface si = read_dem(dir / "holes.asc", interp);
  const auto [lo, hi] = std::minmax_element(z.begin(), z.end(), [](double a, double b) {
    return (a == -9999 ? 1e300 : a) < (b == -9999 ? 1e300 : b);
  });
  double zmax = -1e300;
  for (double v : z) zmax = std::max(zmax, v);
  (void)hi;
  for (const auto& v : si.mesh.vertices) {
    EXPECT_GE(v.z() + si.local_origin.z(), *lo - 1e-9);
    EXPECT_LE(v.z() + si.local_origin.z(), zmax + 1e-9);
  }

  DemOptions fill;
  fill.nodata = DemOptions::NoData::Fill;
  fill.fill_value = 7.5;
  const DemSurface s = read_dem(dir / "holes.asc", fill);
  int filled = 0;
  for (const auto& v : s.mesh.vertices) filled += v.z() == 7.5;
  EXPECT_EQ(filled, 2);
  // The filled nodes are the holes: (column 2, row 1) has centre x = 2.5, y = 3 - 1.5 = 1.5.
  bool found = false;
  for (const auto& v : s.mesh.vertices)
    found |= std::abs(v.x() + s.local_origin.x() - 2.5) < 1e-12 &&
             std::abs(v.y() + s.local_origin.y() - 1.5) < 1e-12 && v.z() == 7.5;
  EXPECT_TRUE(found);

  // GeoTIFF with a declared no-data value, and NaN cells whatever is declared.
  auto zt = ramp(nx, ny);
  zt[5] = -32768;
  zt[7] = std::nan("");
  test::write_geotiff(dir / "holes.tif", nx, ny, {0, 1, 0, 3, 0, -1}, zt, -32768.0, 32631);
  EXPECT_TRUE(has(error_of(dir / "holes.tif"), "2 no-data cells, the first at row 1, column 1"));
}

TEST(DemImport, GeographicDegreesRefusedThenProjected) {
  const auto dir = sphworks::test::scratch_dir();
  const int nx = 3, ny = 3;
  const double d = 0.001;  // degrees
  const auto z = ramp(nx, ny);
  // The centre node (1, 1) sits at lon 3 E, lat 45 N: UTM zone 31's central meridian.
  test::write_geotiff(dir / "wgs84.tif", nx, ny, {3 - 1.5 * d, d, 0, 45 + 1.5 * d, 0, -d}, z,
                      std::nullopt, 4326);
  const std::string m = error_of(dir / "wgs84.tif");
  EXPECT_TRUE(has(m, "geographic degrees (EPSG:4326)") && has(m, "gdalwarp -t_srs") &&
              has(m, "project_to"))
      << m;

  DemOptions o;
  o.project_to = "EPSG:32631";
  const DemSurface s = read_dem(dir / "wgs84.tif", o);
  EXPECT_EQ(s.crs, "EPSG:32631");
  // Known point: on the central meridian easting is 500 km; northing is 0.9996 times the
  // WGS84 meridian arc to 45 deg (4,984,944.38 m) = 4,982,950.40 m.
  double best = 1e300;
  for (const auto& v : s.mesh.vertices)
    best = std::min(best, std::hypot(v.x() + s.local_origin.x() - 500000.0,
                                     v.y() + s.local_origin.y() - 4982950.40));
  EXPECT_LT(best, 1.0);
  // Every node against an independent OGR transform of the pixel centres.
  OGRSpatialReference wgs, utm;
  wgs.importFromEPSG(4326);
  utm.importFromEPSG(32631);
  wgs.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  utm.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  std::unique_ptr<OGRCoordinateTransformation> ct(OGRCreateCoordinateTransformation(&wgs, &utm));
  ASSERT_TRUE(ct);
  std::vector<Node> expected;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      double x = 3 - 1.5 * d + (i + 0.5) * d, y = 45 + 1.5 * d - (j + 0.5) * d;
      ASSERT_TRUE(ct->Transform(1, &x, &y));
      expected.push_back({x, y, z[j * nx + i]});
    }
  expect_nodes(s, expected, 1e-6);
  expect_normals_up(s);
  for (const auto& v : s.mesh.vertices) EXPECT_LT(v.head<2>().norm(), 400.0);  // local

  o.project_to = "EPSG:4326";
  EXPECT_TRUE(has(error_of(dir / "wgs84.tif", o), "not a projected CRS in metres"));
  o.project_to = "nonsense";
  EXPECT_TRUE(has(error_of(dir / "wgs84.tif", o), "not a known CRS"));
}

TEST(DemImport, FileErrors) {
  const auto dir = sphworks::test::scratch_dir();
  EXPECT_TRUE(has(error_of(dir / "missing.asc"), "not found"));
  sphworks::test::write_text(dir / "dem.png", "x");
  EXPECT_TRUE(has(error_of(dir / "dem.png"), ".asc"));
  sphworks::test::write_text(dir / "broken.tif", "not a tiff at all");
  EXPECT_TRUE(has(error_of(dir / "broken.tif"), "cannot read the DEM: "));
  test::write_esri_ascii(dir / "one_row.asc", 3, 1, 0, 0, 1, {1, 2, 3});
  EXPECT_TRUE(has(error_of(dir / "one_row.asc"), "2 x 2"));
}
