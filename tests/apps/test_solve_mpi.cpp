// sph-solve under mpiexec (issue 5): an error on one rank stops every rank with that rank's
// message (printed once, no hang, the checkpoint of the last good state written by all), open
// faces delete across ranks as on one, periodic images across ranks. Small cases, one thread per
// rank. (ISPH across ranks: tests/validation/test_mpi_spheric.cpp.)
#include "sphworks/io/checkpoint_file.hpp"
#include "block_case.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <map>
#include <string>

namespace fs = std::filesystem;
using namespace sphworks;
using sphworks::test::block_run;
using sphworks::test::quote;
using sphworks::test::run;

namespace {

std::string mpi_solve(int ranks, const fs::path& dir, const fs::path& case_file,
                      const std::string& args = "") {
  return "OMP_NUM_THREADS=1 " + std::string(SPHWORKS_MPIEXEC) +
         " --allow-run-as-root --oversubscribe --bind-to none -n " + std::to_string(ranks) + " " +
         quote(sphworks::test::app("sph-solve")) + " " + quote(case_file) + " --run-dir " +
         quote(dir) + " " + args;
}

std::size_t count(const std::string& text, const std::string& needle) {
  std::size_t n = 0;
  for (auto at = text.find(needle); at != std::string::npos; at = text.find(needle, at + 1)) ++n;
  return n;
}

}  // namespace

TEST(SphSolveMpi, GuardOnOneRankStopsEveryRankWithItsMessage) {
  const auto dir = sphworks::test::scratch_dir();
  const auto c = block_run(dir, Vec3(0, 0, 2), "stop_faces = [\"+z\"]\n");
  const auto r = run(mpi_solve(3, dir, c));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_EQ(count(r.output, "through the stop face +z"), 1u) << r.output;
  EXPECT_NE(r.output.find(" of 3]"), std::string::npos) << r.output;  // which rank saw it
  EXPECT_EQ(r.output.find("MPI_ABORT"), std::string::npos) << r.output;
  // Every rank's part of the last good state is in the checkpoint.
  const auto ck = io::read_checkpoint(dir / "out/checkpoint.h5");
  EXPECT_EQ(ck.particles.particles.size(), 216u);
  for (const Vec3& x : ck.particles.particles.position) EXPECT_LE(x.z(), 0.1);
  EXPECT_GT(ck.state.integers.at("step"), 0);
}

TEST(SphSolveMpi, OpenFaceDeletesAsOnOneRank) {
  const auto one = sphworks::test::scratch_dir() / "one";
  const auto two = sphworks::test::scratch_dir() / "two";
  fs::create_directories(one);
  fs::create_directories(two);
  const auto c1 = block_run(one, Vec3(0, 0, 1), "open_faces = [\"+z\"]\n");
  const auto c2 = block_run(two, Vec3(0, 0, 1), "open_faces = [\"+z\"]\n");
  const auto r1 = run(mpi_solve(1, one, c1));
  const auto r2 = run(mpi_solve(2, two, c2));
  ASSERT_EQ(r1.exit_code, 0) << r1.output;
  ASSERT_EQ(r2.exit_code, 0) << r2.output;
  const auto a = io::read_checkpoint(one / "out/checkpoint.h5");
  const auto b = io::read_checkpoint(two / "out/checkpoint.h5");
  const std::int64_t left = a.state.integers.at("deleted_open");
  EXPECT_GT(left, 0);
  EXPECT_LT(left, 216);
  EXPECT_EQ(b.state.integers.at("deleted_open"), left);
  std::map<std::uint64_t, Vec3> pa;
  for (std::size_t i = 0; i < a.particles.particles.size(); ++i)
    pa[a.particles.particles.id[i]] = a.particles.particles.position[i];
  ASSERT_EQ(b.particles.particles.size(), pa.size());
  for (std::size_t i = 0; i < b.particles.particles.size(); ++i) {
    const auto it = pa.find(b.particles.particles.id[i]);
    ASSERT_NE(it, pa.end());
    EXPECT_EQ(it->second, b.particles.particles.position[i]);
  }
}

namespace {

// A box of fluid periodic on every axis (no walls, no gravity) with a shear wave u_x(y): the
// decomposition must cut periodic axes, and the ghosts are periodic images at shifted
// positions, some of a rank's own particles.
fs::path periodic_box(const fs::path& dir) {
  const double dr = 0.01, L = 0.1, U = 0.2;
  ParticleSet ps;
  ps.resize(1000);
  std::size_t i = 0;
  for (int z = 0; z < 10; ++z)
    for (int y = 0; y < 10; ++y)
      for (int x = 0; x < 10; ++x, ++i) {
        ps.id[i] = 7 * i;  // ids need not be dense
        ps.position[i] = Vec3((x + 0.5) * dr, (y + 0.5) * dr, (z + 0.5) * dr);
        ps.velocity[i] = Vec3(U * std::sin(2 * M_PI * ps.position[i].y() / L), 0,
                              0.3 * U * std::cos(2 * M_PI * ps.position[i].x() / L));
        ps.volume[i] = dr * dr * dr;
        ps.density[i] = 1000;
        ps.mass[i] = 1000 * ps.volume[i];
      }
  io::ParticleMetadata meta;
  meta.dr = dr;
  meta.next_id = 7 * i;
  io::write_particle_file(dir / "fluid.h5", ps, meta);
  sphworks::test::write_text(dir / "case.toml",
                             "[lattice]\ndr = 0.01\n[fluid]\ngravity = [0, 0, 0]\n"
                             "[domain]\nmin = [0, 0, 0]\nmax = [0.1, 0.1, 0.1]\n"
                             "periodic = [\"x\", \"y\", \"z\"]\n"
                             "[solver]\npreset = \"none\"\nc0 = 5\nt_end = 0.02\n"
                             "[output]\ninterval = 0.01\n");
  return dir / "case.toml";
}

}  // namespace

// Periodic images across ranks: on 2 and 3 ranks (cut along periodic axes) the particles agree
// with the 1-rank run to round-off (the images' shifted positions are not the minimum-image
// arithmetic of one rank, so not bit for bit).
TEST(SphSolveMpi, PeriodicImagesAcrossRanks) {
  std::map<int, std::map<std::uint64_t, Vec3>> pos;
  for (int n : {1, 2, 3}) {
    const auto dir = sphworks::test::scratch_dir() / ("r" + std::to_string(n));
    fs::create_directories(dir);
    const auto c = periodic_box(dir);
    const auto r = run(mpi_solve(n, dir, c));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const auto ck = io::read_checkpoint(dir / "out/checkpoint.h5");
    ASSERT_EQ(ck.particles.particles.size(), 1000u);
    EXPECT_GT(ck.state.integers.at("step"), 10);
    for (std::size_t i = 0; i < ck.particles.particles.size(); ++i)
      pos[n][ck.particles.particles.id[i]] = ck.particles.particles.position[i];
    if (n > 1) {
      EXPECT_NE(r.output.find("across " + std::to_string(n) + " ranks"), std::string::npos)
          << r.output;
    }
  }
  for (int n : {2, 3}) {
    double worst = 0;
    for (const auto& [id, x] : pos[1]) {
      ASSERT_TRUE(pos[n].count(id)) << id;
      Vec3 d = pos[n][id] - x;
      for (int k = 0; k < 3; ++k) d[k] -= 0.1 * std::round(d[k] / 0.1);  // the same point
      worst = std::max(worst, d.norm());
    }
    std::cout << n << " ranks, periodic box: largest distance to 1 rank " << worst << " m\n";
    EXPECT_LE(worst, 1e-9) << n << " ranks";
  }
}
