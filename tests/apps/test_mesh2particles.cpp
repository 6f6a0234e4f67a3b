// End-to-end tests of sph-mesh2particles: the executable is run as a user runs it, and its
// exit code, its messages and the files it leaves are checked.
#include "sphworks/geometry/primitives.hpp"
#include "sphworks/io/particle_file.hpp"
#include "sphworks/io/surface_file.hpp"
#include "test_files.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>
#include <hdf5.h>

#include <cmath>
#include <cstring>

namespace fs = std::filesystem;
using namespace sphworks;
using sphworks::test::quote;
using sphworks::test::run;

namespace {

std::string exe() { return quote(sphworks::test::app("sph-mesh2particles")); }
fs::path spheric_case() { return sphworks::test::source_dir() / "cases/spheric-test2/case.toml"; }

/// The directory holds no file at all (a failed run must not leave partial output).
void expect_empty_dir(const fs::path& dir) {
  if (!fs::exists(dir)) return;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    ADD_FAILURE() << "unexpected output left behind: " << e.path();
}

/// A failed run: refused with a one-line error naming every needle, and no output left.
void expect_input_error(const sphworks::test::RunResult& r, const fs::path& out_dir,
                        const std::vector<std::string>& needles) {
  sphworks::test::expect_one_line_input_error(r, needles);
  expect_empty_dir(out_dir);
}

std::string ascii_stl(const TriangleMesh& m, const std::string& bad_vertex = "") {
  std::string s = "solid test\n";
  for (std::size_t t = 0; t < m.num_triangles(); ++t) {
    s += " facet normal 0 0 0\n  outer loop\n";
    for (int k = 0; k < 3; ++k) {
      const auto& v = m.vertices[m.triangles[t][k]];
      if (t == 0 && k == 0 && !bad_vertex.empty())
        s += "   vertex " + bad_vertex + "\n";
      else
        s += "   vertex " + std::to_string(v.x()) + " " + std::to_string(v.y()) + " " +
             std::to_string(v.z()) + "\n";
    }
    s += "  endloop\n endfacet\n";
  }
  return s + "endsolid test\n";
}

}  // namespace

TEST(Mesh2Particles, HelpAndVersion) {
  auto h = run(exe() + " --help");
  EXPECT_EQ(h.exit_code, 0);
  EXPECT_NE(h.output.find("--fill"), std::string::npos);
  auto v = run(exe() + " --version");
  EXPECT_EQ(v.exit_code, 0);
  EXPECT_NE(v.output.find("sph-mesh2particles 0."), std::string::npos);
  auto c = run(exe() + " --help-case");
  EXPECT_EQ(c.exit_code, 0);
  EXPECT_NE(c.output.find("lattice.dr"), std::string::npos);
  auto bad = run(exe() + " --no-such-option");
  EXPECT_EQ(bad.exit_code, 2);
}

TEST(Mesh2Particles, SphericDefaultCaseWritesDocumentedFiles) {
  const auto dir = sphworks::test::scratch_dir();
  auto r = run(exe() + " " + quote(spheric_case()) + " --out-dir " + quote(dir / "out"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* f : {"fluid.h5", "surfaces.h5", "fluid.vtu", "surfaces.vtp"})
    EXPECT_TRUE(fs::exists(dir / "out" / f)) << f;
  const auto fluid = io::read_particle_file(dir / "out/fluid.h5");
  // 0.55/12: 27 x 22 x 12 nodes in the water column (cell-centred from the corner x = 3.22).
  EXPECT_EQ(fluid.particles.size(), 27u * 22u * 12u);
  EXPECT_NEAR(fluid.meta.dr, 0.55 / 12, 1e-15);
  const double dr = fluid.meta.dr;
  for (std::size_t i = 0; i < fluid.particles.size(); ++i) {
    EXPECT_DOUBLE_EQ(fluid.particles.mass[i], 1000.0 * dr * dr * dr);
    EXPECT_EQ(fluid.particles.id[i], i);
  }
  const auto surfaces = io::read_surface_file(dir / "out/surfaces.h5");
  ASSERT_EQ(surfaces.bodies.size(), 2u);
  EXPECT_EQ(surfaces.bodies[0].name, "tank");
  EXPECT_EQ(surfaces.bodies[0].fluid_side, io::FluidSide::Inside);
  EXPECT_EQ(surfaces.bodies[1].name, "box");
  EXPECT_EQ(surfaces.bodies[1].fluid_side, io::FluidSide::Outside);
  // The tank's floor normal points up, into the water.
  const auto& tank = surfaces.bodies[0].mesh;
  bool floor_up = false;
  for (std::size_t t = 0; t < tank.num_triangles(); ++t) {
    const auto& a = tank.vertices[tank.triangles[t][0]];
    const auto& b = tank.vertices[tank.triangles[t][1]];
    const auto& c = tank.vertices[tank.triangles[t][2]];
    if (a.z() == 0 && b.z() == 0 && c.z() == 0) floor_up = tank.face_normal(t).z() > 0.99;
  }
  EXPECT_TRUE(floor_up);
  EXPECT_NE(r.output.find("fluid particles: 7128"), std::string::npos) << r.output;
}

TEST(Mesh2Particles, SphericPaperVariantGives67x54x30) {
  const auto dir = sphworks::test::scratch_dir();
  auto r = run(exe() + " " + quote(spheric_case()) + " --variant paper --out-dir " +
               quote(dir) + " --set output.vtk=false");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(io::read_particle_file(dir / "fluid.h5").particles.size(), 108540u);
  EXPECT_FALSE(fs::exists(dir / "fluid.vtu"));
}

TEST(Mesh2Particles, FillFromTheCommandLineAlone) {
  const auto dir = sphworks::test::scratch_dir();
  // A 1 x 0.5 x 0.3 m box in mm, dr = 0.05 m, clearance 0: 20 x 10 x 6 nodes.
  const auto box = geometry::box_mesh(Vec3(0, 0, 0), Vec3(1000, 500, 300));
  test::write_stl_binary(dir / "tank_mm.stl", box);
  auto r = run(exe() + " --fill " + quote(dir / "tank_mm.stl") + " --dr 0.05 --scale 0.001 " +
               "--clearance 0 --out " + quote(dir / "water.h5"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(io::read_particle_file(dir / "water.h5").particles.size(), 20u * 10u * 6u);
  EXPECT_TRUE(fs::exists(dir / "water-surfaces.h5"));
  EXPECT_TRUE(fs::exists(dir / "water.vtu"));
}

TEST(Mesh2Particles, PolyhedronGivesIdenticalCountsInEveryFormat) {
  const auto dir = sphworks::test::scratch_dir();
  const Vec3 lo(0.013, -0.021, 0.007), hi(0.517, 0.3, 0.433);
  const auto box = geometry::box_mesh(lo, hi);
  test::write_stl_ascii(dir / "p.stl", box);
  test::write_stl_binary(dir / "pb.stl", box);
  test::write_stl_binary(dir / "ps.stl", box, /*header_starts_with_solid=*/true);
  test::write_obj(dir / "p.obj", box);
  test::write_ply(dir / "p.ply", box);
  test::write_step_box(dir / "p.step", lo, hi);
  std::vector<std::size_t> counts;
  for (const char* f : {"p.stl", "pb.stl", "ps.stl", "p.obj", "p.ply", "p.step"}) {
    auto r = run(exe() + " --fill " + quote(dir / f) + " --dr 0.02 --out " +
                 quote(dir / (std::string(f) + ".h5")));
    ASSERT_EQ(r.exit_code, 0) << f << ": " << r.output;
    counts.push_back(io::read_particle_file(dir / (std::string(f) + ".h5")).particles.size());
  }
  for (std::size_t k = 1; k < counts.size(); ++k) EXPECT_EQ(counts[k], counts[0]) << k;
  EXPECT_GT(counts[0], 1000u);
}

TEST(Mesh2ParticlesBadInput, MissingFile) {
  const auto dir = sphworks::test::scratch_dir();
  auto r = run(exe() + " --fill " + quote(dir / "nope.stl") + " --dr 0.1 --out " + quote(dir / "out/w.h5"));
  expect_input_error(r, dir / "out", {"nope.stl"});
}

TEST(Mesh2ParticlesBadInput, EmptyFile) {
  const auto dir = sphworks::test::scratch_dir();
  sphworks::test::write_text(dir / "empty.stl", "");
  auto r = run(exe() + " --fill " + quote(dir / "empty.stl") + " --dr 0.1 --out " + quote(dir / "out/w.h5"));
  expect_input_error(r, dir / "out", {"empty.stl", "empty"});
}

TEST(Mesh2ParticlesBadInput, TruncatedBinaryStl) {
  const auto dir = sphworks::test::scratch_dir();
  test::write_stl_binary(dir / "full.stl", geometry::box_mesh(Vec3(0, 0, 0), Vec3(1, 1, 1)));
  const auto bytes = sphworks::test::read_text(dir / "full.stl");
  sphworks::test::write_text(dir / "cut.stl", bytes.substr(0, bytes.size() - 70));
  auto r = run(exe() + " --fill " + quote(dir / "cut.stl") + " --dr 0.1 --out " + quote(dir / "out/w.h5"));
  expect_input_error(r, dir / "out", {"cut.stl"});
}

TEST(Mesh2ParticlesBadInput, NotWatertight) {
  const auto dir = sphworks::test::scratch_dir();
  auto box = geometry::box_mesh(Vec3(0, 0, 0), Vec3(1, 1, 1));
  box.triangles.pop_back();
  sphworks::test::write_text(dir / "holey.stl", ascii_stl(box));
  auto r = run(exe() + " --fill " + quote(dir / "holey.stl") + " --dr 0.1 --out " + quote(dir / "out/w.h5"));
  expect_input_error(r, dir / "out", {"holey.stl", "not closed", "3 border edges"});
}

TEST(Mesh2ParticlesBadInput, NanVertex) {
  const auto dir = sphworks::test::scratch_dir();
  sphworks::test::write_text(dir / "nan.stl",
                             ascii_stl(geometry::box_mesh(Vec3(0, 0, 0), Vec3(1, 1, 1)), "nan 0 0"));
  auto r = run(exe() + " --fill " + quote(dir / "nan.stl") + " --dr 0.1 --out " + quote(dir / "out/w.h5"));
  expect_input_error(r, dir / "out", {"nan.stl"});
}

TEST(Mesh2ParticlesBadInput, NonPositiveSpacing) {
  const auto dir = sphworks::test::scratch_dir();
  auto r = run(exe() + " " + quote(spheric_case()) + " --set lattice.dr=-0.01 --out-dir " + quote(dir / "out"));
  expect_input_error(r, dir / "out", {"lattice.dr", "--set"});
  auto r0 = run(exe() + " --fill x.stl --dr 0 --out " + quote(dir / "out/w.h5"));
  expect_input_error(r0, dir / "out", {"--dr"});
}

TEST(Mesh2ParticlesBadInput, UnknownCaseKeySuggestsTheClosest) {
  const auto dir = sphworks::test::scratch_dir();
  auto text = sphworks::test::read_text(spheric_case());
  text.replace(text.find("clearance = 0.25"), 16, "clearence = 0.25");
  sphworks::test::write_text(dir / "case.toml", text);
  auto r = run(exe() + " " + quote(dir / "case.toml") + " --out-dir " + quote(dir / "out"));
  expect_input_error(r, dir / "out", {"case.toml:", "lattice.clearence", "did you mean lattice.clearance"});
}

TEST(Mesh2ParticlesBadInput, WrongValueType) {
  const auto dir = sphworks::test::scratch_dir();
  auto text = sphworks::test::read_text(spheric_case());
  text.replace(text.find("rho0 = 1000.0"), 13, "rho0 = \"1000\"");
  sphworks::test::write_text(dir / "case.toml", text);
  auto r = run(exe() + " " + quote(dir / "case.toml") + " --out-dir " + quote(dir / "out"));
  expect_input_error(r, dir / "out", {"case.toml:", "fluid.rho0"});
}

TEST(Mesh2ParticlesBadInput, PeriodNotAWholeNumberOfDr) {
  const auto dir = sphworks::test::scratch_dir();
  // 1.0 m across at the paper's dr is 54.55 dr: refused with the 54 dr = 0.99 m fix.
  auto r = run(exe() + " " + quote(spheric_case()) + " --variant paper" +
               " --set domain.min=[0,0,0] --set domain.max=[3.22,1.0,1.0]" +
               " --set 'domain.periodic=[\"y\"]' --out-dir " + quote(dir / "out"));
  expect_input_error(r, dir / "out", {"domain.periodic", "54.5455 dr", "0.99"});
}

TEST(Mesh2ParticlesBadInput, NothingWrittenBeforeIsLost) {
  const auto dir = sphworks::test::scratch_dir();
  auto ok = run(exe() + " " + quote(spheric_case()) + " --out-dir " + quote(dir));
  ASSERT_EQ(ok.exit_code, 0) << ok.output;
  const auto before = sphworks::test::read_text(dir / "fluid.h5");
  auto bad = run(exe() + " " + quote(spheric_case()) + " --set lattice.dr=abc --out-dir " + quote(dir));
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_EQ(sphworks::test::read_text(dir / "fluid.h5"), before);
}

TEST(Mesh2Particles, InfoSummarisesBothFileKinds) {
  const auto dir = sphworks::test::scratch_dir();
  ASSERT_EQ(run(exe() + " " + quote(spheric_case()) + " --out-dir " + quote(dir)).exit_code, 0);
  auto p = run(exe() + " --info " + quote(dir / "fluid.h5"));
  EXPECT_EQ(p.exit_code, 0) << p.output;
  EXPECT_NE(p.output.find("particles: 7128 (fluid 7128"), std::string::npos) << p.output;
  auto s = run(exe() + " --info " + quote(dir / "surfaces.h5"));
  EXPECT_EQ(s.exit_code, 0) << s.output;
  EXPECT_NE(s.output.find("body box: 12 triangles, fluid outside, closed"), std::string::npos)
      << s.output;
}

TEST(Mesh2ParticlesBadInput, Hdf5FileWithADatasetMissing) {
  const auto dir = sphworks::test::scratch_dir();
  ASSERT_EQ(run(exe() + " " + quote(spheric_case()) + " --out-dir " + quote(dir)).exit_code, 0);
  {
    const hid_t f = H5Fopen((dir / "fluid.h5").c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(f, 0);
    ASSERT_GE(H5Ldelete(f, "mass", H5P_DEFAULT), 0);
    H5Fclose(f);
  }
  auto r = run(exe() + " --info " + quote(dir / "fluid.h5"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_EQ(sphworks::test::count_lines(r.output), 1) << r.output;
  EXPECT_NE(r.output.find("fluid.h5"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("'mass'"), std::string::npos) << r.output;
}

TEST(Mesh2Particles, StepSphereMatchesTheExactSphereCount) {
  const auto dir = sphworks::test::scratch_dir();
  const double dr = 0.01, R = 0.1;  // 20 particles across
  const Vec3 c(0.0031, -0.0017, 0.0043);
  test::write_step_sphere(dir / "ball.step", c, R);
  auto r = run(exe() + " --fill " + quote(dir / "ball.step") + " --dr " + std::to_string(dr) +
               " --clearance 0 --out " + quote(dir / "ball.h5"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto n = io::read_particle_file(dir / "ball.h5").particles.size();
  // The exact sphere's count: lattice nodes (i + 1/2) dr strictly inside |x - c| < R.
  std::size_t exact = 0;
  for (int i = -12; i < 12; ++i)
    for (int j = -12; j < 12; ++j)
      for (int k = -12; k < 12; ++k)
        exact += (dr * Vec3(i + 0.5, j + 0.5, k + 0.5) - c).norm() < R;
  EXPECT_GT(exact, 4000u);
  EXPECT_NEAR(double(n), double(exact), 0.005 * exact) << "gmsh sphere " << n << ", exact " << exact;
}

namespace {
/// A case with a tank of water and a DEM terrain beside it.
std::string terrain_case(const std::string& dem, const std::string& extra = "") {
  return "[lattice]\ndr = 1.0\norigin = [0, 0, 0]\n"
         "[geometry.water]\ntype = \"box\"\nrole = \"fluid\"\nmin = [500000, 5000000, 100]\n"
         "max = [500004, 5000004, 102]\n"
         "[geometry.valley]\ntype = \"dem\"\nrole = \"terrain\"\nfile = \"" + dem + "\"\n" + extra;
}
}  // namespace

TEST(Mesh2Particles, UtmDemKeepsPrecisionThroughTheLocalOrigin) {
  const auto dir = sphworks::test::scratch_dir();
  const int nx = 6, ny = 5;
  std::vector<double> z(nx * ny);
  for (int k = 0; k < nx * ny; ++k) z[k] = 90.0 + 0.125 * k;
  test::write_esri_ascii(dir / "valley.asc", nx, ny, 499998.0, 4999997.0, 2.0, z);
  sphworks::test::write_text(dir / "case.toml", terrain_case("valley.asc"));
  auto r = run(exe() + " " + quote(dir / "case.toml") + " --out-dir " + quote(dir / "out"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto f = io::read_particle_file(dir / "out/fluid.h5");
  const auto s = io::read_surface_file(dir / "out/surfaces.h5");
  EXPECT_EQ(f.meta.local_origin, s.local_origin);
  EXPECT_GT(f.meta.local_origin.y(), 4.9e6);
  ASSERT_EQ(f.particles.size(), 4u * 4u * 2u);
  for (const auto& p : f.particles.position) EXPECT_LT(p.head<2>().norm(), 100.0);  // small
  // Absolute = local origin + position, to well under a millimetre.
  const Vec3 first = f.particles.position[0] + f.meta.local_origin;
  EXPECT_NEAR(first.x(), 500000.5, 1e-6);
  EXPECT_NEAR(first.y(), 5000000.5, 1e-6);
  EXPECT_NEAR(first.z(), 100.5, 1e-6);
  ASSERT_EQ(s.bodies.size(), 1u);
  EXPECT_EQ(s.bodies[0].fluid_side, io::FluidSide::Up);
}

TEST(Mesh2ParticlesBadInput, DemNoDataAndDegrees) {
  const auto dir = sphworks::test::scratch_dir();
  std::vector<double> z(16, 10.0);
  z[5] = -9999;
  test::write_esri_ascii(dir / "holes.asc", 4, 4, 500000, 5000000, 1.0, z, -9999);
  sphworks::test::write_text(dir / "holes.toml", terrain_case("holes.asc"));
  auto r = run(exe() + " " + quote(dir / "holes.toml") + " --out-dir " + quote(dir / "out"));
  expect_input_error(r, dir / "out", {"holes.asc", "no-data", "geometry.valley.nodata"});
  // The same DEM with the fill policy is accepted.
  sphworks::test::write_text(dir / "filled.toml",
                             terrain_case("holes.asc", "nodata = \"fill\"\nnodata_fill = 10.0\n"));
  auto ok = run(exe() + " " + quote(dir / "filled.toml") + " --out-dir " + quote(dir / "ok"));
  EXPECT_EQ(ok.exit_code, 0) << ok.output;
  // ... and so is GDAL's interpolation from the surrounding cells (all at 10 m here).
  sphworks::test::write_text(dir / "interp.toml",
                             terrain_case("holes.asc", "nodata = \"interpolate\"\n"));
  auto in = run(exe() + " " + quote(dir / "interp.toml") + " --out-dir " + quote(dir / "in"));
  ASSERT_EQ(in.exit_code, 0) << in.output;
  const auto terrain = io::read_surface_file(dir / "in/surfaces.h5");
  ASSERT_EQ(terrain.bodies.size(), 1u);
  ASSERT_EQ(terrain.bodies[0].mesh.num_vertices(), 16u);
  for (const auto& v : terrain.bodies[0].mesh.vertices)
    EXPECT_NEAR(v.z() + terrain.local_origin.z(), 10.0, 1e-9);

  test::write_geotiff(dir / "deg.tif", 4, 4, {2.0, 0.001, 0, 45.0, 0, -0.001}, std::vector<double>(16, 5.0),
                      std::nullopt, 4326);
  sphworks::test::write_text(dir / "deg.toml", terrain_case("deg.tif"));
  auto d = run(exe() + " " + quote(dir / "deg.toml") + " --out-dir " + quote(dir / "out"));
  expect_input_error(r, dir / "out", {"holes.asc"});
  expect_input_error(d, dir / "out", {"deg.tif", "degrees", "geometry.valley.project_to"});
}

TEST(Mesh2ParticlesBadInput, CorruptStepGivesOneLineAndNoParserNoise) {
  const auto dir = sphworks::test::scratch_dir();
  sphworks::test::write_text(dir / "bad.step", "ISO-10303-21;\nHEADER;\ngarbage\n");
  auto r = run(exe() + " -q --fill " + quote(dir / "bad.step") + " --dr 0.1 --out " +
               quote(dir / "out/w.h5"));
  expect_input_error(r, dir / "out", {"bad.step", "OpenCASCADE"});
  EXPECT_EQ(sphworks::test::count_lines(r.output), 1) << r.output;  // -q: the error alone
}

TEST(Mesh2Particles, CylinderReservoirFilledToALevelWithAnInitialVelocity) {
  const auto dir = sphworks::test::scratch_dir();
  // A cylindrical reservoir r = 0.5 m, h = 1 m, filled to z = 0.6 m; dr = 0.025 (40 across).
  sphworks::test::write_text(dir / "case.toml",
                             "[lattice]\ndr = 0.025\n"
                             "[fluid]\ninitial_velocity = [0.5, 0, 0]\n"
                             "[geometry.reservoir]\ntype = \"cylinder\"\nrole = \"fluid\"\n"
                             "center = [0, 0, 0]\nradius = 0.5\nheight = 1.0\nsegments = 256\n"
                             "fill_level = 0.6\n");
  auto r = run(exe() + " " + quote(dir / "case.toml") + " --out-dir " + quote(dir / "out") +
               " --set lattice.clearance=0");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto p = io::read_particle_file(dir / "out/fluid.h5").particles;
  const double dr = 0.025, expected = M_PI * 0.25 * 0.6 / (dr * dr * dr);
  EXPECT_NEAR(double(p.size()), expected, 0.01 * expected);
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_LT(p.position[i].z(), 0.6);
    EXPECT_EQ(p.velocity[i], Vec3(0.5, 0, 0));
  }
  // Moved by whole lattice spacings, the same fill gives the same count.
  auto moved = run(exe() + " " + quote(dir / "case.toml") + " --out-dir " + quote(dir / "moved") +
                   " --set lattice.clearance=0 --set geometry.reservoir.translate=[0.05,-0.1,0]");
  ASSERT_EQ(moved.exit_code, 0) << moved.output;
  EXPECT_EQ(io::read_particle_file(dir / "moved/fluid.h5").particles.size(), p.size());
}

TEST(Mesh2Particles, RepairedWindingIsReported) {
  const auto dir = sphworks::test::scratch_dir();
  auto box = geometry::box_mesh(Vec3(0, 0, 0), Vec3(0.5, 0.4, 0.3));
  std::swap(box.triangles[0][1], box.triangles[0][2]);  // one facet wound the wrong way
  test::write_stl_ascii(dir / "flipped.stl", box);
  auto r = run(exe() + " --fill " + quote(dir / "flipped.stl") + " --dr 0.05 --clearance 0 --out " +
               quote(dir / "w.h5"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("repaired: reoriented faces 1"), std::string::npos) << r.output;
  EXPECT_EQ(io::read_particle_file(dir / "w.h5").particles.size(), 10u * 8u * 6u);
}
