// End-to-end tests of sph-post check-walls: run as a user runs it after sph-mesh2particles.
#include "sphworks/io/particle_file.hpp"
#include "sphworks/post/wall_crossing.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

namespace fs = std::filesystem;
using namespace sphworks;
using sphworks::test::quote;
using sphworks::test::run;

namespace {

std::string post_exe() { return quote(sphworks::test::app("sph-post")); }
std::string m2p_exe() { return quote(sphworks::test::app("sph-mesh2particles")); }
fs::path spheric_case() { return sphworks::test::source_dir() / "cases/spheric-test2/case.toml"; }

}  // namespace

TEST(SphPost, HelpVersionUsage) {
  const auto help = run(post_exe() + " --help");
  EXPECT_EQ(help.exit_code, 0);
  for (const char* command :
       {"check-walls", "surface", "pressure-map", "discharge", "jet", "plot"}) {
    // Listed in the overview and in CLI11's command list, and each has its own help.
    EXPECT_NE(help.output.find(std::string("sph-post ") + command + " "), std::string::npos)
        << command << "\n" << help.output;
    EXPECT_EQ(run(post_exe() + " " + command + " --help").exit_code, 0) << command;
  }
  const auto v = run(post_exe() + " --version");
  EXPECT_EQ(v.exit_code, 0);
  EXPECT_NE(v.output.find("sph-post 0."), std::string::npos) << v.output;
  EXPECT_EQ(run(post_exe() + " --bogus").exit_code, 2);
  sphworks::test::expect_one_line_input_error(run(post_exe()), {"no command given"});
  EXPECT_EQ(run(post_exe() + " check-walls x.h5").exit_code, 2);  // --surfaces is required
}

TEST(SphPost, CheckWallsOnTheSphericCase) {
  const auto dir = sphworks::test::scratch_dir();
  ASSERT_EQ(run(m2p_exe() + " -q " + quote(spheric_case()) + " --out-dir " + quote(dir)).exit_code, 0);
  const std::string surfaces = " --surfaces " + quote(dir / "surfaces.h5") + " ";
  auto clean = run(post_exe() + " check-walls" + surfaces + quote(dir / "fluid.h5"));
  EXPECT_EQ(clean.exit_code, 0) << clean.output;
  EXPECT_EQ(clean.output.find("crossing id="), std::string::npos) << clean.output;

  // Three particles moved into the box (0.6635..0.8245 x 0.295..0.698 x 0..0.161).
  auto file = io::read_particle_file(dir / "fluid.h5");
  ASSERT_GT(file.particles.size(), 100u);
  file.meta.time = 0.5;
  const std::size_t moved[3] = {0, file.particles.size() / 2, file.particles.size() - 1};
  const Vec3 into[3] = {{0.70, 0.40, 0.05}, {0.80, 0.60, 0.15}, {0.744, 0.5, 0.08}};
  for (int k = 0; k < 3; ++k) file.particles.position[moved[k]] = into[k];
  io::write_particle_file(dir / "snap_0001.h5", file.particles, file.meta);
  auto bad = run(post_exe() + " check-walls" + surfaces + quote(dir / "fluid.h5") + " " +
                 quote(dir / "snap_0001.h5"));
  EXPECT_EQ(bad.exit_code, post::kExitCheckFailed) << bad.output;
  for (const auto i : moved) {
    const std::string needle = "crossing id=" + std::to_string(file.particles.id[i]) + " t=0.5 s body=box";
    EXPECT_NE(bad.output.find(needle), std::string::npos) << needle << " in " << bad.output;
  }
  std::size_t lines = 0;
  for (auto at = bad.output.find("crossing id="); at != std::string::npos;
       at = bad.output.find("crossing id=", at + 1))
    ++lines;
  EXPECT_EQ(lines, 3u) << bad.output;
  EXPECT_NE(bad.output.find("check failed: 3 wall crossings in 1 of 2 files"), std::string::npos)
      << bad.output;

  // A tolerance deeper than every penetration passes.
  EXPECT_EQ(run(post_exe() + " check-walls -q --tolerance 0.1" + surfaces +
                quote(dir / "snap_0001.h5")).exit_code, 0);

  // Missing and corrupt files: exit 2, one line naming the file.
  sphworks::test::expect_one_line_input_error(
      run(post_exe() + " check-walls" + surfaces + quote(dir / "snap_9999.h5")), {"snap_9999.h5"});
  sphworks::test::write_text(dir / "corrupt.h5", "not an HDF5 file");
  sphworks::test::expect_one_line_input_error(
      run(post_exe() + " check-walls" + surfaces + quote(dir / "corrupt.h5")), {"corrupt.h5"});
  sphworks::test::expect_one_line_input_error(
      run(post_exe() + " check-walls --surfaces " + quote(dir / "none.h5") + " " +
          quote(dir / "fluid.h5")), {"none.h5"});
}
