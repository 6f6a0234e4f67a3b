// make-valley-dem: writes the synthetic valley below the ski-jump spillway of cases/spillway
// (docs/spillway.md "The valley") as a GeoTIFF in Lambert-93 (EPSG:2154), projected metres:
// a V-shaped valley whose thalweg meanders downstream, sloping down the valley, with a
// deterministic roughness, so that the case reads it through the same GDAL path as real
// terrain. Run once; the output is committed as geometry/spillway_valley.tif.
//
//   make-valley-dem OUT.tif [--x0 E --y0 N --z0 Z] [--length L --width W --cell C]
#include <gdal_priv.h>
#include <ogr_spatialref.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace {

struct Valley {
  double x0 = 912000.0, y0 = 6385000.0;  // lower-left corner (west, south), Lambert-93
  double z0 = 480.0;                     // thalweg elevation at the upstream edge, m
  double length = 48.0, width = 40.0;    // along x (downstream), across y, m
  double cell = 0.5;                     // m
  double side_slope = 0.45;              // rise of the valley sides per metre across
  double bed_slope = 0.04;               // fall of the thalweg per metre downstream
  double meander = 4.0, wavelength = 40.0;  // amplitude and wavelength of the thalweg, m
  double roughness = 0.15;               // m
};

// Smooth, deterministic roughness: a few incommensurate sine waves (the same on any machine,
// unlike a library random generator's sequence).
double roughness(double x, double y) {
  return 0.5 * std::sin(0.71 * x + 1.3) * std::cos(0.53 * y + 0.4) +
         0.3 * std::sin(1.37 * x - 0.9 * y + 2.1) + 0.2 * std::cos(2.11 * y + 0.77 * x);
}

int usage() {
  std::fprintf(stderr,
               "usage: make-valley-dem OUT.tif [--x0 E] [--y0 N] [--z0 Z] [--length L] "
               "[--width W] [--cell C]\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || std::string(argv[1]) == "--help") return usage();
  Valley v;
  const std::string out = argv[1];
  for (int i = 2; i + 1 < argc; i += 2) {
    const std::string k = argv[i];
    char* end = nullptr;
    const double x = std::strtod(argv[i + 1], &end);
    if (*end != '\0') return usage();
    if (k == "--x0") v.x0 = x;
    else if (k == "--y0") v.y0 = x;
    else if (k == "--z0") v.z0 = x;
    else if (k == "--length") v.length = x;
    else if (k == "--width") v.width = x;
    else if (k == "--cell") v.cell = x;
    else return usage();
  }
  if (!(v.cell > 0) || !(v.length > v.cell) || !(v.width > v.cell)) return usage();
  const int nx = static_cast<int>(std::lround(v.length / v.cell)) + 1;
  const int ny = static_cast<int>(std::lround(v.width / v.cell)) + 1;
  const double kPi = 3.14159265358979323846;
  std::vector<float> z(static_cast<std::size_t>(nx) * ny);
  for (int j = 0; j < ny; ++j) {
    // GeoTIFF rows run north to south: row j is at y = top - j cell.
    const double y = v.width - j * v.cell;
    for (int i = 0; i < nx; ++i) {
      const double x = i * v.cell;
      const double thalweg = 0.5 * v.width + v.meander * std::sin(2 * kPi * x / v.wavelength);
      const double h = v.z0 - v.bed_slope * x + v.side_slope * std::abs(y - thalweg) +
                       v.roughness * roughness(x, y);
      z[static_cast<std::size_t>(j) * nx + i] = static_cast<float>(h);
    }
  }
  GDALAllRegister();
  GDALDriver* drv = GetGDALDriverManager()->GetDriverByName("GTiff");
  if (!drv) {
    std::fprintf(stderr, "make-valley-dem: GDAL has no GTiff driver\n");
    return 1;
  }
  char** opts = nullptr;
  opts = CSLSetNameValue(opts, "COMPRESS", "DEFLATE");
  GDALDataset* ds = drv->Create(out.c_str(), nx, ny, 1, GDT_Float32, opts);
  CSLDestroy(opts);
  if (!ds) {
    std::fprintf(stderr, "make-valley-dem: %s: cannot create the file\n", out.c_str());
    return 1;
  }
  // Pixel-is-area: the corner of the first cell half a cell beyond the first sample.
  double gt[6] = {v.x0 - 0.5 * v.cell, v.cell, 0, v.y0 + v.width + 0.5 * v.cell, 0, -v.cell};
  ds->SetGeoTransform(gt);
  OGRSpatialReference srs;
  srs.importFromEPSG(2154);
  ds->SetSpatialRef(&srs);
  GDALRasterBand* band = ds->GetRasterBand(1);
  const CPLErr err = band->RasterIO(GF_Write, 0, 0, nx, ny, z.data(), nx, ny, GDT_Float32, 0, 0);
  GDALClose(ds);
  if (err != CE_None) {
    std::fprintf(stderr, "make-valley-dem: %s: writing the grid failed\n", out.c_str());
    return 1;
  }
  std::printf("make-valley-dem: %s: %d x %d cells of %g m, x from %.1f, y from %.1f (EPSG:2154)\n",
              out.c_str(), nx, ny, v.cell, v.x0, v.y0);
  return 0;
}
