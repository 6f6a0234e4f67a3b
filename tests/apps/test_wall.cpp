// End-to-end tests of sph-wall: run as a user runs it after sph-mesh2particles.
#include "sphworks/geometry/primitives.hpp"
#include "sphworks/io/particle_file.hpp"
#include "test_files.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <set>

namespace fs = std::filesystem;
using namespace sphworks;
using sphworks::test::quote;
using sphworks::test::run;

namespace {

std::string wall_exe() { return quote(sphworks::test::app("sph-wall")); }
std::string m2p_exe() { return quote(sphworks::test::app("sph-mesh2particles")); }
fs::path spheric_case() { return sphworks::test::source_dir() / "cases/spheric-test2/case.toml"; }

/// Refused with a one-line error naming every needle, and the file `absent` not written.
void expect_refused(const sphworks::test::RunResult& r, const std::vector<std::string>& needles,
                    const fs::path& absent) {
  sphworks::test::expect_one_line_input_error(r, needles);
  EXPECT_FALSE(fs::exists(absent)) << absent;
}

}  // namespace

TEST(SphWall, HelpAndVersion) {
  EXPECT_EQ(run(wall_exe() + " --help").exit_code, 0);
  auto v = run(wall_exe() + " --version");
  EXPECT_EQ(v.exit_code, 0);
  EXPECT_NE(v.output.find("sph-wall 0."), std::string::npos);
  EXPECT_EQ(run(wall_exe() + " --bogus").exit_code, 2);
  EXPECT_EQ(run(wall_exe()).exit_code, 2);
}

TEST(SphWall, SphericCaseAfterStageOne) {
  const auto dir = sphworks::test::scratch_dir();
  ASSERT_EQ(run(m2p_exe() + " -q " + quote(spheric_case()) + " --out-dir " + quote(dir)).exit_code, 0);
  auto r = run(wall_exe() + " " + quote(spheric_case()) + " --run-dir " + quote(dir));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(fs::exists(dir / "walls.vtu"));
  const auto fluid = io::read_particle_file(dir / "fluid.h5");
  const auto walls = io::read_particle_file(dir / "walls.h5");
  const auto& w = walls.particles;
  ASSERT_GT(w.size(), 1000u);
  // Ids continue after the fluid's: unique across the run's files.
  std::set<std::uint64_t> ids(fluid.particles.id.begin(), fluid.particles.id.end());
  for (auto id : w.id) EXPECT_TRUE(ids.insert(id).second) << id;
  EXPECT_EQ(walls.meta.next_id, fluid.meta.next_id + w.size());
  std::set<std::uint64_t> wall_ids;
  std::size_t n_wall = 0, n_fict = 0;
  for (std::size_t i = 0; i < w.size(); ++i) {
    if (w.kind[i] == Kind::Wall) {
      ++n_wall;
      wall_ids.insert(w.id[i]);
      EXPECT_EQ(w.parent[i], -1);
      EXPECT_NEAR(w.normal[i].norm(), 1.0, 1e-12);
      EXPECT_GT(w.volume[i], 0.0);
    } else {
      ASSERT_EQ(w.kind[i], Kind::Fictitious);
      ++n_fict;
    }
    EXPECT_GE(w.body[i], 0);
  }
  for (std::size_t i = 0; i < w.size(); ++i) {
    if (w.kind[i] == Kind::Fictitious) {
      EXPECT_TRUE(wall_ids.count(static_cast<std::uint64_t>(w.parent[i]))) << "parent of " << w.id[i];
    }
  }
  EXPECT_GT(n_fict, 2 * n_wall);  // three layers, less what the thin box trims
  EXPECT_NE(r.output.find("tank:"), std::string::npos) << r.output;
}

TEST(SphWall, SurfaceFromTheCommandLine) {
  const auto dir = sphworks::test::scratch_dir();
  test::write_stl_binary(dir / "block.stl", geometry::box_mesh(Vec3(0, 0, 0), Vec3(1, 0.6, 0.4)));
  auto r = run(wall_exe() + " --surface " + quote(dir / "block.stl") +
               " --dr 0.05 --layers 1 --layer-spacing 0.1 --fluid-side outside --out " +
               quote(dir / "walls.h5"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto w = io::read_particle_file(dir / "walls.h5").particles;
  ASSERT_GT(w.size(), 0u);
  // Normals point out of the block (fluid outside): away from its centre.
  const Vec3 centre(0.5, 0.3, 0.2);
  for (std::size_t i = 0; i < w.size(); ++i) {
    if (w.kind[i] == Kind::Wall) {
      EXPECT_GT(w.normal[i].dot(w.position[i] - centre), 0.0) << i;
    }
  }
}

// --layout lattice: the fluid lattice (origin 0) continued inside the block, unit volumes.
TEST(SphWall, LatticeLayoutFromTheCommandLine) {
  const auto dir = sphworks::test::scratch_dir();
  const double dr = 0.05;
  test::write_stl_binary(dir / "block.stl", geometry::box_mesh(Vec3(0, 0, 0), Vec3(1, 0.6, 0.4)));
  auto r = run(wall_exe() + " --surface " + quote(dir / "block.stl") +
               " --dr 0.05 --layers 1 --layout lattice --fluid-side outside --out " +
               quote(dir / "walls.h5"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto w = io::read_particle_file(dir / "walls.h5").particles;
  // Inside the block within 2 dr of its faces: all but its core of (20-4) x (12-4) x (8-4) nodes.
  EXPECT_EQ(w.size(), 20u * 12u * 8u - 16u * 8u * 4u);
  std::size_t walls = 0;
  for (std::size_t i = 0; i < w.size(); ++i) {
    const Vec3& x = w.position[i];
    EXPECT_TRUE(x.x() > 0 && x.x() < 1 && x.y() > 0 && x.y() < 0.6 && x.z() > 0 && x.z() < 0.4) << i;
    EXPECT_NEAR(w.volume[i], dr * dr * dr, 1e-15);
    if (w.kind[i] == Kind::Wall) {
      ++walls;
      EXPECT_EQ(w.flags[i], flag::kBehindSurface) << i;
    }
  }
  // Wall nodes: the outer shell of the block's 20 x 12 x 8 nodes.
  EXPECT_EQ(walls, 20u * 12u * 8u - 18u * 10u * 6u);
  expect_refused(run(wall_exe() + " --surface " + quote(dir / "block.stl") +
                     " --dr 0.05 --layout sideways --out " + quote(dir / "w.h5")),
                 {"--layout", "surface or lattice"}, dir / "w.h5");
}

TEST(SphWall, DemTerrainLayersLieBelowTheTerrain) {
  const auto dir = sphworks::test::scratch_dir();
  const int nx = 12, ny = 10;
  std::vector<double> z(nx * ny);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) z[j * nx + i] = 100.0 + 0.3 * i + 0.1 * j;  // a slope
  test::write_esri_ascii(dir / "slope.asc", nx, ny, 600000.0, 5100000.0, 1.0, z);
  auto r = run(wall_exe() + " --surface " + quote(dir / "slope.asc") +
               " --dr 0.5 --layers 1 --layer-spacing 1.0 --out " + quote(dir / "walls.h5"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto f = io::read_particle_file(dir / "walls.h5");
  EXPECT_GT(f.meta.local_origin.y(), 5e6);
  const auto& w = f.particles;
  std::size_t fict = 0;
  for (std::size_t i = 0; i < w.size(); ++i) {
    EXPECT_GT(w.normal[i].z(), 0.9) << i;  // up, tilted by the slope
    if (w.kind[i] != Kind::Fictitious) continue;
    ++fict;
    // The terrain plane through the DEM's nodes, in local coordinates.
    const Vec3 a = w.position[i] + f.meta.local_origin;
    const double terrain = 100.0 + 0.3 * (a.x() - 600000.5) + 0.1 * (5100000.0 + 9.5 - a.y());
    EXPECT_LT(a.z(), terrain) << i;
  }
  EXPECT_GT(fict, 0u);
}

TEST(SphWallBadInput, RunFolderWithoutStageOne) {
  const auto dir = sphworks::test::scratch_dir();
  auto r = run(wall_exe() + " " + quote(spheric_case()) + " --run-dir " + quote(dir));
  expect_refused(r, {"surfaces.h5", "sph-mesh2particles"}, dir / "walls.h5");
}

TEST(SphWallBadInput, SpacingAndLayers) {
  const auto dir = sphworks::test::scratch_dir();
  test::write_stl_ascii(dir / "b.stl", geometry::box_mesh(Vec3(0, 0, 0), Vec3(1, 1, 1)));
  expect_refused(run(wall_exe() + " --surface " + quote(dir / "b.stl") + " --dr -1 --out " +
                     quote(dir / "w.h5")),
                 {"--dr"}, dir / "w.h5");
  expect_refused(run(wall_exe() + " --surface " + quote(dir / "b.stl") +
                     " --dr 0.1 --fluid-side sideways --out " + quote(dir / "w.h5")),
                 {"sideways", "inside, outside or up"}, dir / "w.h5");
  expect_refused(run(wall_exe() + " --surface " + quote(dir / "nope.stl") + " --dr 0.1 --out " +
                     quote(dir / "w.h5")),
                 {"nope.stl"}, dir / "w.h5");
}

TEST(SphWallBadInput, CaseAndSurfacesDisagreeOnDr) {
  const auto dir = sphworks::test::scratch_dir();
  ASSERT_EQ(run(m2p_exe() + " -q " + quote(spheric_case()) + " --out-dir " + quote(dir)).exit_code, 0);
  auto r = run(wall_exe() + " " + quote(spheric_case()) + " --variant paper --run-dir " + quote(dir));
  expect_refused(r, {"lattice.dr", "run sph-mesh2particles again"}, dir / "walls.h5");
}

TEST(SphWallBadInput, FluidInsideTheClearanceIsReportedNotEdited) {
  const auto dir = sphworks::test::scratch_dir();
  ASSERT_EQ(run(m2p_exe() + " -q " + quote(spheric_case()) + " --out-dir " + quote(dir)).exit_code, 0);
  const auto before = sphworks::test::read_text(dir / "fluid.h5");
  // The first fluid layer sits 0.5 dr from the walls; a clearance of 0.6 dr is violated.
  auto r = run(wall_exe() + " " + quote(spheric_case()) + " --set lattice.clearance=0.6 --run-dir " +
               quote(dir));
  expect_refused(r, {"fluid.h5", "fluid particles lie closer than the clearance"}, dir / "walls.h5");
  EXPECT_EQ(sphworks::test::read_text(dir / "fluid.h5"), before);
}
