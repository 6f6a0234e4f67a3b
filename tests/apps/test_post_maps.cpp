// End-to-end tests of sph-post pressure-map, discharge and jet: run folders made here (surface
// sets, walls, snapshots with the solver's default field selection), the commands run as a user
// runs them, their files read back (VTK's own reader for the maps).
#include "sphworks/geometry/primitives.hpp"
#include "sphworks/geometry/wall_sampling.hpp"
#include "sphworks/io/particle_file.hpp"
#include "sphworks/io/surface_file.hpp"
#include "test_support.hpp"

#include <vtkDataArray.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkXMLPolyDataReader.h>

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

namespace fs = std::filesystem;
using namespace sphworks;
namespace g = sphworks::geometry;
using sphworks::test::quote;
using sphworks::test::run;

namespace {

std::string post_exe() { return quote(sphworks::test::app("sph-post")); }

// The solver's default snapshot fields (output.fields): no mass, no volume.
const std::vector<std::string> kDefaultFields{"id",       "kind",     "body",    "position",
                                              "velocity", "density", "pressure"};

void write_snapshot(const fs::path& dir, int index, const ParticleSet& ps, double time, double dr,
                    const std::vector<std::string>& fields = kDefaultFields) {
  io::ParticleMetadata meta;
  meta.dr = dr;
  meta.time = time;
  meta.step = 10 * index;
  meta.next_id = ps.size();
  char name[32];
  std::snprintf(name, sizeof name, "snap_%06d.h5", index);
  fs::create_directories(dir / "out");
  io::write_particle_file(dir / "out" / name, ps, meta, 0, fields);
}

struct Vtp {
  std::vector<Vec3> points;
  vtkSmartPointer<vtkPolyData> poly;
  std::vector<double> array(const char* name) const {
    std::vector<double> v;
    vtkDataArray* a = poly->GetPointData()->GetArray(name);
    EXPECT_NE(a, nullptr) << name;
    if (a)
      for (vtkIdType i = 0; i < a->GetNumberOfTuples(); ++i) v.push_back(a->GetTuple1(i));
    return v;
  }
};

Vtp read_vtp(const fs::path& path) {
  auto r = vtkSmartPointer<vtkXMLPolyDataReader>::New();
  r->SetFileName(path.c_str());
  r->Update();
  Vtp v;
  v.poly = r->GetOutput();
  for (vtkIdType i = 0; i < v.poly->GetNumberOfPoints(); ++i) {
    double x[3];
    v.poly->GetPoint(i, x);
    v.points.emplace_back(x[0], x[1], x[2]);
  }
  return v;
}

// CSV rows after the header, split on commas.
std::vector<std::vector<std::string>> csv_rows(const fs::path& p, std::string* header = nullptr) {
  std::stringstream s(sphworks::test::read_text(p));
  std::string line;
  std::getline(s, line);
  if (header) *header = line;
  std::vector<std::vector<std::string>> rows;
  while (std::getline(s, line)) {
    std::vector<std::string> cells;
    std::stringstream l(line);
    std::string c;
    while (std::getline(l, c, ',')) cells.push_back(c);
    rows.push_back(cells);
  }
  return rows;
}

// A block (obstacle) 0.4 x 0.3 x 0.2 m with sph-wall's wall particles; walls.h5 holds their
// volumes, the snapshots do not (the default field selection).
ParticleSet block_run(const fs::path& dir, double dr) {
  io::SurfaceSet s;
  s.dr = dr;
  io::SurfaceBody b;
  b.name = "block";
  b.fluid_side = io::FluidSide::Outside;
  b.mesh = g::box_mesh(Vec3(0, 0, 0), Vec3(0.4, 0.3, 0.2));
  s.bodies = {b};
  io::write_surface_file(dir / "surfaces.h5", s);
  g::WallOptions o;
  o.dr = dr;
  g::WallReport rep;
  ParticleSet ps = g::generate_walls(s, {{"block", 0, io::FluidSide::Outside, 1, 0.0}}, o, rep);
  io::ParticleMetadata meta;
  meta.dr = dr;
  meta.next_id = ps.size();
  io::write_particle_file(dir / "walls.h5", ps, meta);
  return ps;
}

}  // namespace

TEST(SphPostMaps, HelpOfTheCommands) {
  for (const char* c : {"pressure-map", "discharge", "jet"})
    EXPECT_EQ(run(post_exe() + " " + c + " --help").exit_code, 0) << c;
}

// p_max, p_min and their times on a two-snapshot set: at t = 0.1 the half x < 0.2 of the block
// reads 2000 Pa and the other half -500 Pa; at t = 0.3, -300 Pa and 4000 Pa.
TEST(SphPostMaps, PressureMapExtremesOfTwoSnapshots) {
  const auto dir = sphworks::test::scratch_dir();
  const double dr = 0.02;
  ParticleSet ps = block_run(dir, dr);
  for (std::size_t i = 0; i < ps.size(); ++i) ps.pressure[i] = ps.position[i].x() < 0.2 ? 2000 : -500;
  write_snapshot(dir, 0, ps, 0.1, dr);
  for (std::size_t i = 0; i < ps.size(); ++i) ps.pressure[i] = ps.position[i].x() < 0.2 ? -300 : 4000;
  write_snapshot(dir, 1, ps, 0.3, dr);

  const auto r = run(post_exe() + " pressure-map " + quote(dir));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* f : {"pressure_block_000000.vtp", "pressure_block_000001.vtp",
                        "pressure_block.pvd", "pressure_block_mesh.vtp"})
    EXPECT_TRUE(fs::exists(dir / "post" / f)) << f;
  const auto m = read_vtp(dir / "post/pressure_block_summary.vtp");
  ASSERT_GT(m.points.size(), 500u);  // 12 triangles refined to edges <= dr
  const auto pmax = m.array("p_max"), pmin = m.array("p_min"), tmax = m.array("t_p_max"),
             tmin = m.array("t_p_min");
  ASSERT_EQ(pmax.size(), m.points.size());
  const double support = 2 * 1.5 * dr;  // Wendland, alpha 1.5
  int left = 0, right = 0;
  for (std::size_t i = 0; i < m.points.size(); ++i) {
    const double x = m.points[i].x();
    if (x < 0.2 - support) {
      ++left;
      EXPECT_NEAR(pmax[i], 2000, 1e-9);
      EXPECT_EQ(tmax[i], 0.1);
      EXPECT_NEAR(pmin[i], -300, 1e-9);
      EXPECT_EQ(tmin[i], 0.3);
    } else if (x > 0.2 + support) {
      ++right;
      EXPECT_NEAR(pmax[i], 4000, 1e-9);
      EXPECT_EQ(tmax[i], 0.3);
      EXPECT_NEAR(pmin[i], -500, 1e-9);
      EXPECT_EQ(tmin[i], 0.1);
    }
  }
  EXPECT_GT(left, 100);
  EXPECT_GT(right, 100);
  // --from/--to select the second snapshot only: p_max = p_min there.
  const auto only = run(post_exe() + " -q pressure-map " + quote(dir) + " --from 0.2 --out " +
                        quote(dir / "late"));
  ASSERT_EQ(only.exit_code, 0) << only.output;
  EXPECT_FALSE(fs::exists(dir / "late/pressure_block_000000.vtp"));
  const auto late = read_vtp(dir / "late/pressure_block_summary.vtp");
  EXPECT_EQ(late.array("p_max"), late.array("p_min"));
}

TEST(SphPostMaps, PressureMapRefusals) {
  const auto dir = sphworks::test::scratch_dir();
  const double dr = 0.02;
  ParticleSet ps = block_run(dir, dr);
  write_snapshot(dir, 0, ps, 0.0, dr, {"id", "kind", "body", "position", "velocity"});
  sphworks::test::expect_one_line_input_error(
      run(post_exe() + " pressure-map " + quote(dir)),
      {"snap_000000.h5", "pressure", "output.fields"});
  fs::remove(dir / "surfaces.h5");
  sphworks::test::expect_one_line_input_error(run(post_exe() + " pressure-map " + quote(dir)),
                                              {"surfaces.h5", "not found"});
  sphworks::test::expect_one_line_input_error(
      run(post_exe() + " pressure-map " + quote(dir / "nothing")), {"nothing"});
}

// A uniform flow (20 x 15 x 10 lattice, dr = 2 cm, U = (1.5, 0, 0)): the section of the case and
// one given with --polygon; the snapshots lack mass, which comes from fluid.h5.
TEST(SphPostMaps, DischargeFromTheCaseAndFromTheCommandLine) {
  const auto dir = sphworks::test::scratch_dir();
  const double dr = 0.02;
  ParticleSet ps;
  for (int k = 0; k < 10; ++k)
    for (int j = 0; j < 15; ++j)
      for (int i = 0; i < 20; ++i) {
        const std::size_t n = ps.size();
        ps.resize(n + 1);
        ps.id[n] = n;
        ps.position[n] = Vec3((i + 0.5) * dr, (j + 0.5) * dr, (k + 0.5) * dr);
        ps.velocity[n] = Vec3(1.5, 0, 0);
        ps.density[n] = 1000;
        ps.mass[n] = 1000 * dr * dr * dr;
      }
  io::ParticleMetadata meta;
  meta.dr = dr;
  meta.next_id = ps.size();
  io::write_particle_file(dir / "fluid.h5", ps, meta);
  write_snapshot(dir, 0, ps, 0.0, dr);
  for (auto& u : ps.velocity) u *= 2;
  write_snapshot(dir, 1, ps, 0.05, dr);
  // The gate spans y 0.08..0.22, z 0.06..0.3: its top 0.1 m is above the water (0.2 m deep).
  sphworks::test::write_text(dir / "case.toml",
                             "[lattice]\ndr = 0.02\n"
                             "[post.section.gate]\n"
                             "polygon = \"0.2,0.08,0.06; 0.2,0.22,0.06; 0.2,0.22,0.3; 0.2,0.08,0.3\"\n");
  const auto r = run(post_exe() + " discharge " + quote(dir) + " --case " + quote(dir / "case.toml"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::string header;
  const auto rows = csv_rows(dir / "post/discharge_gate.csv", &header);
  EXPECT_EQ(header, "step,time [s],Q [m^3/s],wet area [m^2],mean velocity [m/s],Q fluid "
                    "fraction [m^3/s],Q particles [m^3/s]");
  ASSERT_EQ(rows.size(), 2u);
  // The particles' own flux needs a previous snapshot; these particles did not move.
  EXPECT_EQ(rows[0][6], "nan");
  EXPECT_EQ(rows[1][6], "0");
  const double wet = 0.14 * (0.2 - 0.06);
  EXPECT_EQ(rows[0][0], "0");
  EXPECT_EQ(rows[1][1], "0.05");
  EXPECT_NEAR(std::stod(rows[0][2]), 1.5 * wet, 0.02 * 1.5 * wet);
  EXPECT_NEAR(std::stod(rows[1][2]), 3.0 * wet, 0.02 * 3.0 * wet);
  // The same section wound the other way on the command line: Q < 0; no case needed.
  const auto cl = run(post_exe() + " -q discharge " + quote(dir) +
                      " --polygon '0.2,0.08,0.06; 0.2,0.08,0.3; 0.2,0.22,0.3; 0.2,0.22,0.06'");
  ASSERT_EQ(cl.exit_code, 0) << cl.output;
  const auto back = csv_rows(dir / "post/discharge_polygon.csv");
  ASSERT_EQ(back.size(), 2u);
  EXPECT_NEAR(std::stod(back[0][2]), -std::stod(rows[0][2]), 1e-12);
  // Refusals: an unknown section, a bad polygon, no section at all.
  sphworks::test::expect_one_line_input_error(
      run(post_exe() + " discharge " + quote(dir) + " --case " + quote(dir / "case.toml") +
          " --section weir"),
      {"case.toml", "post.section.weir", "gate"});
  sphworks::test::expect_one_line_input_error(
      run(post_exe() + " discharge " + quote(dir) + " --polygon '0,0,0; 1,0'"), {"--polygon"});
  sphworks::test::expect_one_line_input_error(run(post_exe() + " discharge " + quote(dir)),
                                              {"no section"});
}

// A ballistic jet from a lip at (0, 0, 1.5) at 5 m/s, 20° up, over flat terrain z = 0, written
// as a snapshot; the lip from the case and from the command line.
TEST(SphPostMaps, JetLandsWhereTheParabolaMeetsTheTerrain) {
  const auto dir = sphworks::test::scratch_dir();
  const double dr = 0.04, g0 = 9.81, V = 5.0, th = 20.0 * M_PI / 180, z0 = 1.5;
  io::SurfaceSet s;
  s.dr = dr;
  io::SurfaceBody bucket;  // a body that is not the terrain
  bucket.name = "bucket";
  bucket.mesh = g::box_mesh(Vec3(-1, -0.5, 0), Vec3(0, 0.5, z0));
  io::SurfaceBody valley;
  valley.name = "valley";
  valley.fluid_side = io::FluidSide::Up;
  valley.closed = false;
  valley.mesh.vertices = {{0, -2, 0}, {8, -2, 0}, {8, 2, 0}, {0, 2, 0}};
  valley.mesh.triangles = {{0, 1, 2}, {0, 2, 3}};
  s.bodies = {bucket, valley};
  io::write_surface_file(dir / "surfaces.h5", s);
  const double vx = V * std::cos(th), vz = V * std::sin(th);
  const double x_land = vx * (vz + std::sqrt(vz * vz + 2 * g0 * z0)) / g0;
  ParticleSet ps;
  for (int a = -1; a <= 1; ++a)
    for (int b = -1; b <= 1; ++b)
      for (int k = 0; k < 300; ++k) {
        const double t = (k + 0.5) * 0.005;
        const Vec3 x(vx * t, a * dr, z0 + b * dr + vz * t - 0.5 * g0 * t * t);
        if (x.z() <= 0) break;
        const std::size_t n = ps.size();
        ps.resize(n + 1);
        ps.id[n] = n;
        ps.position[n] = x;
        ps.velocity[n] = Vec3(vx, 0, vz - g0 * t);
        ps.density[n] = 1000;
      }
  write_snapshot(dir, 0, ps, 1.0, dr);
  sphworks::test::write_text(dir / "case.toml",
                             "[lattice]\ndr = 0.04\n"
                             "[post.jet.bucket]\n"
                             "lip = \"0,-0.5,1.5; 0,0.5,1.5\"\ndirection = [1, 0, 0.36]\n");
  const auto r = run(post_exe() + " jet " + quote(dir) + " --case " + quote(dir / "case.toml") +
                     " --lip bucket");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::string header;
  const auto rows = csv_rows(dir / "post/jet_bucket.csv", &header);
  EXPECT_EQ(header.rfind("step,time [s],landing x [m],landing y [m],landing z [m],throw "
                         "distance [m]", 0), 0u) << header;
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_NEAR(std::stod(rows[0][2]), x_land, dr);
  EXPECT_NEAR(std::stod(rows[0][3]), 0.0, dr);
  EXPECT_NEAR(std::stod(rows[0][5]), x_land, dr);
  EXPECT_GT(csv_rows(dir / "post/jet_bucket_centreline.csv").size(), 20u);
  const auto v = read_vtp(dir / "post/jet_bucket_000000.vtp");
  EXPECT_EQ(v.poly->GetNumberOfLines(), 1);
  EXPECT_EQ(v.poly->GetNumberOfPolys(), 1);
  EXPECT_TRUE(fs::exists(dir / "post/jet_bucket.pvd"));

  const auto cl = run(post_exe() + " -q jet " + quote(dir) +
                      " --point '0,0,1.5' --direction '1,0,0' --terrain valley --out " +
                      quote(dir / "cl"));
  ASSERT_EQ(cl.exit_code, 0) << cl.output;
  EXPECT_NEAR(std::stod(csv_rows(dir / "cl/jet_lip.csv")[0][5]), x_land, dr);
  sphworks::test::expect_one_line_input_error(
      run(post_exe() + " jet " + quote(dir) + " --point '0,0,1.5' --direction '1,0,0' "
                                              "--terrain hill"),
      {"surfaces.h5", "hill", "valley"});
  sphworks::test::expect_one_line_input_error(run(post_exe() + " jet " + quote(dir)), {"no lip"});
}
