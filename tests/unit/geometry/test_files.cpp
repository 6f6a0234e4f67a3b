#include "test_files.hpp"

#include "sphworks/core/error.hpp"

#include <cpl_error.h>
#include <gdal_priv.h>
#include <gmsh.h>
#include <ogr_spatialref.h>

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <mutex>

namespace sphworks::test {
namespace {

std::ofstream open_out(const std::filesystem::path& file, bool binary = false) {
  std::ofstream out(file, binary ? std::ios::binary : std::ios::out);
  if (!out) throw Error("cannot write " + file.string());
  out << std::setprecision(17);
  return out;
}

Vec3 normal(const TriangleMesh& m, std::size_t t) {
  const Vec3 n = m.face_normal(t);
  return n.allFinite() ? n : Vec3::Zero();
}

template <class T>
void put(std::ofstream& out, T v) {
  out.write(reinterpret_cast<const char*>(&v), sizeof v);  // little-endian, as STL wants
}

// gmsh is global: one writer at a time, initialised and finalised around the write.
void write_cad(const std::filesystem::path& file, void (*build)(const double*), const double* a) {
  static std::mutex mutex;
  std::lock_guard lock(mutex);
  gmsh::initialize(0, nullptr, false);
  try {
    gmsh::option::setNumber("General.Terminal", 0);
    gmsh::option::setString("Geometry.OCCTargetUnit", "M");
    gmsh::model::add("test");
    build(a);
    gmsh::model::occ::synchronize();
    gmsh::write(file.string());
  } catch (...) {
    gmsh::finalize();
    throw Error("gmsh cannot write " + file.string());
  }
  gmsh::finalize();
}

}  // namespace

void write_stl_ascii(const std::filesystem::path& file, const TriangleMesh& m) {
  auto out = open_out(file);
  out << "solid test\n";
  for (std::size_t t = 0; t < m.triangles.size(); ++t) {
    const Vec3 n = normal(m, t);
    out << "  facet normal " << n.x() << ' ' << n.y() << ' ' << n.z() << "\n    outer loop\n";
    for (auto i : m.triangles[t]) {
      const Vec3& v = m.vertices[i];
      out << "      vertex " << v.x() << ' ' << v.y() << ' ' << v.z() << '\n';
    }
    out << "    endloop\n  endfacet\n";
  }
  out << "endsolid test\n";
}

void write_stl_binary(const std::filesystem::path& file, const TriangleMesh& m,
                      bool header_starts_with_solid) {
  auto out = open_out(file, true);
  char header[80] = {};
  std::snprintf(header, sizeof header, "%s",
                header_starts_with_solid ? "solid binary STL written by sphworks tests"
                                         : "binary STL written by sphworks tests");
  out.write(header, 80);
  put(out, static_cast<std::uint32_t>(m.triangles.size()));
  for (std::size_t t = 0; t < m.triangles.size(); ++t) {
    const Vec3 n = normal(m, t);
    for (int k = 0; k < 3; ++k) put(out, static_cast<float>(n[k]));
    for (auto i : m.triangles[t])
      for (int k = 0; k < 3; ++k) put(out, static_cast<float>(m.vertices[i][k]));
    put(out, std::uint16_t{0});
  }
  if (!out) throw Error("cannot write " + file.string());
}

void write_obj(const std::filesystem::path& file, const TriangleMesh& m) {
  auto out = open_out(file);
  out << "# written by sphworks tests\no test\n";
  for (const auto& v : m.vertices) out << "v " << v.x() << ' ' << v.y() << ' ' << v.z() << '\n';
  for (const auto& t : m.triangles)
    out << "f " << t[0] + 1 << ' ' << t[1] + 1 << ' ' << t[2] + 1 << '\n';
}

void write_ply(const std::filesystem::path& file, const TriangleMesh& m) {
  auto out = open_out(file);
  out << "ply\nformat ascii 1.0\ncomment written by sphworks tests\n"
      << "element vertex " << m.vertices.size() << "\n"
      << "property double x\nproperty double y\nproperty double z\n"
      << "element face " << m.triangles.size() << "\n"
      << "property list uchar int vertex_indices\nend_header\n";
  for (const auto& v : m.vertices) out << v.x() << ' ' << v.y() << ' ' << v.z() << '\n';
  for (const auto& t : m.triangles) out << "3 " << t[0] << ' ' << t[1] << ' ' << t[2] << '\n';
}

void write_step_box(const std::filesystem::path& file, const Vec3& lo, const Vec3& hi) {
  const double a[6] = {lo.x(), lo.y(), lo.z(), hi.x() - lo.x(), hi.y() - lo.y(), hi.z() - lo.z()};
  write_cad(file, [](const double* p) { gmsh::model::occ::addBox(p[0], p[1], p[2], p[3], p[4], p[5]); }, a);
}

void write_step_sphere(const std::filesystem::path& file, const Vec3& c, double r) {
  const double a[4] = {c.x(), c.y(), c.z(), r};
  write_cad(file, [](const double* p) { gmsh::model::occ::addSphere(p[0], p[1], p[2], p[3]); }, a);
}

void write_esri_ascii(const std::filesystem::path& file, int nx, int ny, double x0, double y0,
                      double cell, const std::vector<double>& values, double nodata) {
  if (values.size() != static_cast<std::size_t>(nx) * ny)
    throw Error("write_esri_ascii: values must hold nx * ny numbers");
  auto out = open_out(file);
  out << "ncols " << nx << "\nnrows " << ny << "\nxllcorner " << x0 << "\nyllcorner " << y0
      << "\ncellsize " << cell << "\nNODATA_value " << nodata << '\n';
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) out << (i ? " " : "") << values[static_cast<std::size_t>(j) * nx + i];
    out << '\n';
  }
}

void write_geotiff(const std::filesystem::path& file, int nx, int ny,
                   const std::array<double, 6>& gt, const std::vector<double>& values,
                   std::optional<double> nodata, int epsg) {
  if (values.size() != static_cast<std::size_t>(nx) * ny)
    throw Error("write_geotiff: values must hold nx * ny numbers");
  GDALAllRegister();  // idempotent
  GDALDriver* driver = GetGDALDriverManager()->GetDriverByName("GTiff");
  if (!driver) throw Error("GDAL has no GTiff driver");
  GDALDatasetUniquePtr ds(driver->Create(file.string().c_str(), nx, ny, 1, GDT_Float64, nullptr));
  if (!ds) throw Error("GDAL cannot create " + file.string() + ": " + CPLGetLastErrorMsg());
  double g[6];
  std::memcpy(g, gt.data(), sizeof g);
  ds->SetGeoTransform(g);
  if (epsg != 0) {
    OGRSpatialReference srs;
    if (srs.importFromEPSG(epsg) != OGRERR_NONE) throw Error("unknown EPSG code");
    ds->SetSpatialRef(&srs);
  }
  GDALRasterBand* band = ds->GetRasterBand(1);
  if (nodata) band->SetNoDataValue(*nodata);
  std::vector<double> buf(values);
  if (band->RasterIO(GF_Write, 0, 0, nx, ny, buf.data(), nx, ny, GDT_Float64, 0, 0, nullptr) !=
      CE_None)
    throw Error("GDAL cannot write the raster " + file.string());
}

}  // namespace sphworks::test
