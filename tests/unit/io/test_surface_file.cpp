// Surface-set HDF5 file: round trip, order of bodies, normals, refusals, atomic writing.
#include "sphworks/core/error.hpp"
#include "sphworks/io/surface_file.hpp"
#include "test_support.hpp"

#include <hdf5.h>

namespace sphworks::io {
namespace {

namespace fs = std::filesystem;

/// Unit cube [0,1]^3, 12 triangles wound so the right-hand normals point outwards.
TriangleMesh cube(const Vec3& lo) {
  TriangleMesh m;
  for (int i = 0; i < 8; ++i) m.vertices.push_back(lo + Vec3(i & 1, (i >> 1) & 1, (i >> 2) & 1));
  m.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                 {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return m;
}

SurfaceSet make_set() {
  SurfaceSet s;
  s.dr = 0.2;
  s.case_name = "goulours";
  s.creator = "sph-mesh2particles 0.1.0";
  s.local_origin = Vec3(700000.0, 6400000.0, 300.0);
  s.crs = "EPSG:2154";
  // Deliberately not alphabetical: the file must keep this order.
  SurfaceBody z{"zeta_box", FluidSide::Outside, true, cube(Vec3(0.5, 0.25, 0)), {}};
  SurfaceBody tank{"tank", FluidSide::Inside, false, cube(Vec3(-1, -1, -1)), {"+z", "-x"}};
  SurfaceBody valley{"valley", FluidSide::Up, false, {}, {}};
  valley.mesh.vertices = {Vec3(0, 0, 1.5), Vec3(2, 0, 1), Vec3(0, 2, 1.25)};
  valley.mesh.triangles = {{0, 1, 2}};
  SurfaceBody empty{"nothing_yet", FluidSide::Outside, true, {}, {}};
  s.bodies = {z, tank, valley, empty};
  return s;
}

void expect_input_error(const fs::path& f, const std::vector<std::string>& parts) {
  try {
    read_surface_file(f);
    FAIL() << "no InputError for " << f;
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(f.string()), std::string::npos) << m;
    for (const auto& s : parts) EXPECT_NE(m.find(s), std::string::npos) << "'" << s << "' not in: " << m;
  }
}

TEST(SurfaceFile, RoundTripKeepsOrderAndEveryValue) {
  const auto f = test::scratch_dir() / "s.h5";
  const SurfaceSet s = make_set();
  write_surface_file(f, s);
  const SurfaceSet r = read_surface_file(f);
  EXPECT_EQ(r.dr, s.dr);
  EXPECT_EQ(r.case_name, s.case_name);
  EXPECT_EQ(r.creator, s.creator);
  EXPECT_EQ(r.local_origin, s.local_origin);
  EXPECT_EQ(r.crs, s.crs);
  ASSERT_EQ(r.bodies.size(), s.bodies.size());
  for (std::size_t i = 0; i < s.bodies.size(); ++i) {
    const auto& a = s.bodies[i];
    const auto& b = r.bodies[i];
    EXPECT_EQ(b.name, a.name);
    EXPECT_EQ(b.fluid_side, a.fluid_side);
    EXPECT_EQ(b.closed, a.closed);
    EXPECT_EQ(b.open_faces, a.open_faces);
    EXPECT_EQ(b.mesh.vertices, a.mesh.vertices);
    EXPECT_EQ(b.mesh.triangles, a.mesh.triangles);
  }
}

TEST(SurfaceFile, EmptySetRoundTrips) {
  const auto f = test::scratch_dir() / "s.h5";
  write_surface_file(f, SurfaceSet{});
  EXPECT_TRUE(read_surface_file(f).bodies.empty());
}

TEST(SurfaceFile, FaceNormalsFollowTheWinding) {
  const auto f = test::scratch_dir() / "s.h5";
  write_surface_file(f, make_set());
  hid_t file = H5Fopen(f.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  hid_t d = H5Dopen2(file, "/bodies/zeta_box/face_normals", H5P_DEFAULT);
  ASSERT_GE(d, 0);
  std::vector<double> n(12 * 3);
  ASSERT_GE(H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, n.data()), 0);
  H5Dclose(d);
  H5Fclose(file);
  // First two triangles are the z = 0 face of the outward-wound cube: normal -z.
  EXPECT_DOUBLE_EQ(n[2], -1.0);
  EXPECT_DOUBLE_EQ(n[5], -1.0);
  // Third and fourth: the z = 1 face, +z.
  EXPECT_DOUBLE_EQ(n[8], 1.0);
  EXPECT_DOUBLE_EQ(n[11], 1.0);
}

TEST(SurfaceFile, FluidSideNames) {
  EXPECT_EQ(fluid_side_name(FluidSide::Outside), "outside");
  EXPECT_EQ(fluid_side_name(FluidSide::Inside), "inside");
  EXPECT_EQ(fluid_side_name(FluidSide::Up), "up");
}

TEST(SurfaceFile, RefusesMissingDataset) {
  const auto f = test::scratch_dir() / "s.h5";
  write_surface_file(f, make_set());
  hid_t file = H5Fopen(f.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  H5Ldelete(file, "/bodies/tank/triangles", H5P_DEFAULT);
  H5Fclose(file);
  expect_input_error(f, {"body 'tank'", "dataset 'triangles'", "missing"});
}

TEST(SurfaceFile, RefusesIndexOutOfRange) {
  const auto f = test::scratch_dir() / "s.h5";
  write_surface_file(f, make_set());
  hid_t file = H5Fopen(f.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  hid_t d = H5Dopen2(file, "/bodies/valley/triangles", H5P_DEFAULT);
  const std::uint32_t tri[3] = {0, 1, 3};
  H5Dwrite(d, H5T_NATIVE_UINT32, H5S_ALL, H5S_ALL, H5P_DEFAULT, tri);
  H5Dclose(d);
  H5Fclose(file);
  expect_input_error(f, {"body 'valley'", "dataset 'triangles'", "vertex 3", "3 vertices"});
}

TEST(SurfaceFile, RefusesNewerMajorAndParticleFile) {
  const auto f = test::scratch_dir() / "s.h5";
  write_surface_file(f, make_set());
  hid_t file = H5Fopen(f.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  hid_t a = H5Aopen(file, "format_version_major", H5P_DEFAULT);
  const int two = 2;
  H5Awrite(a, H5T_NATIVE_INT, &two);
  H5Aclose(a);
  H5Fclose(file);
  expect_input_error(f, {"newer sphworks (format 2.0, this build reads 1.x)", "upgrade"});
  test::write_text(f, "garbage");
  expect_input_error(f, {"not an HDF5 file"});
}

TEST(SurfaceFile, RefusesTruncated) {
  const auto f = test::scratch_dir() / "s.h5";
  write_surface_file(f, make_set());
  fs::resize_file(f, fs::file_size(f) / 2);
  expect_input_error(f, {"truncated"});
}

TEST(SurfaceFile, WriterRefusesBadNamesAndKeepsTarget) {
  const auto dir = test::scratch_dir();
  const auto f = dir / "s.h5";
  write_surface_file(f, make_set());
  const std::string before = test::read_text(f);
  SurfaceSet bad = make_set();
  bad.bodies[1].name = "zeta_box";  // duplicate
  EXPECT_THROW(write_surface_file(f, bad), InputError);
  bad.bodies[1].name = "a/b";
  EXPECT_THROW(write_surface_file(f, bad), InputError);
  bad = make_set();
  bad.bodies[2].mesh.triangles[0][2] = 9;
  EXPECT_THROW(write_surface_file(f, bad), Error);
  EXPECT_EQ(test::read_text(f), before);
  std::size_t entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++entries;
  EXPECT_EQ(entries, 1u);
}

}  // namespace
}  // namespace sphworks::io
