// ISPH under a smaller time step (docs/isph.md "Drops at the walls"): the SPHERIC `ci` dam
// break with the recommended preset and a quarter of eq. 25's step (solver.cfl = 0.25) to
// t = 0.7 s, through the impact on the box. A pressure equation that is sound converges as the
// step shrinks; one with a row that is nearly singular (a drop beside a wall, not flagged as
// free surface, whose walls are extrapolated from the drop itself) gives that row a pressure of
// order 1/dt, and a smaller step kicks harder: before the drops became Dirichlet rows this run
// reached 13 m/s by 0.635 s and 275 m/s by 0.7 s (a flow whose fastest water, the bore and the
// jet up the box, moves at 4-8 m/s).
#include "sphworks/io/particle_file.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <iostream>

namespace fs = std::filesystem;
using namespace sphworks;

TEST(IsphSmallerStep, DamBreakStaysBoundedAtAQuarterOfTheStep) {
  const fs::path dir = sphworks::test::scratch_dir();
  const fs::path c = sphworks::test::source_dir() / "cases/spheric-test2/case.toml";
  using sphworks::test::run_stage;
  run_stage("sph-mesh2particles", c, "--out-dir", dir, "-q --variant ci");
  run_stage("sph-wall", c, "--run-dir", dir, "-q --variant ci");
  const std::string log = run_stage(
      "sph-solve", c, "--run-dir", dir,
      "--variant ci --set solver.scheme=isph --set solver.cfl=0.25 --set solver.t_end=0.7 "
      "--set output.interval=0.05 --set solver.threads=1");
  ASSERT_FALSE(HasFailure()) << log;
  double fastest = 0, at = 0;
  int snapshots = 0;
  for (const auto& e : fs::directory_iterator(dir / "out")) {
    if (e.path().filename().string().rfind("snap_", 0) != 0) continue;
    const auto snap = io::read_particle_file(e.path());
    ++snapshots;
    for (std::size_t i = 0; i < snap.particles.size(); ++i)
      if (snap.particles.kind[i] == Kind::Fluid && snap.particles.velocity[i].norm() > fastest) {
        fastest = snap.particles.velocity[i].norm();
        at = snap.meta.time;
      }
  }
  std::cout << "ISPH ci at solver.cfl = 0.25 to 0.7 s: fastest fluid particle " << fastest
            << " m/s (t = " << at << " s) over " << snapshots << " snapshots\n";
  EXPECT_EQ(snapshots, 15);
  EXPECT_LE(fastest, 10.0);
}
