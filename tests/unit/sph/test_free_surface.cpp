// Free-surface detection (free_surface.hpp): the interior lattice value of div r against a
// periodic block through the real pair loop; on a still 12^3 block (fluid only) the default
// per-kernel fraction flags exactly the outer layer (Wendland alpha = 2: plus the 8 corners of the
// second layer, which no fraction can separate), and the paper's fixed 0.8 does so only for the
// narrower supports; on a block over a wall floor (periodic x, y) exactly the top layer.
// Numbers: docs/wcsph.md.
#include "sphworks/core/particle_set.hpp"
#include "sphworks/spatial/cell_grid.hpp"
#include "sphworks/spatial/pair_loop.hpp"
#include "sphworks/sph/free_surface.hpp"
#include "sphworks/sph/kernels.hpp"

#include "operator_fixture.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <vector>

namespace {

using namespace sphworks::test;

constexpr int kN = 12;

// Layer of a node of the kN^3 block: 0 on the outside, 1 below it, ...
int layer_of(const Vec3& x) {
  int l = kN;
  for (int k = 0; k < 3; ++k) {
    const int i = node(x[k]);
    l = std::min({l, i, kN - 1 - i});
  }
  return l;
}

TEST(SphFreeSurface, InteriorDivergenceMatchesPeriodicBlock) {
  for_each_test_kernel([](const auto& kernel, const char* name) {
    const double d0 = sph::interior_divergence(kernel, kDr);
    ParticleSet ps;
    add_block(ps, 0, kN, 0, kN, 0, kN, Kind::Fluid);
    Lattice s = make_setup(std::move(ps), Vec3::Zero(), Vec3::Constant(kN), {true, true, true},
                         kernel.support());
    std::vector<double> div(s.ps.size());
    sph::position_divergence(kernel, s.grid, s.ps, div);
    double err = 0;
    for (double d : div) err = std::max(err, std::abs(d / d0 - 1));
    std::printf("  %-15s interior div r = %.6f (continuum 3), periodic block max rel dev %.1e\n",
                name, d0, err);
    EXPECT_LT(err, 1e-12) << name;
    EXPECT_NEAR(d0, 3.0, 0.1) << name;
  });
}

TEST(SphFreeSurface, StillBlockFlagsOuterLayer) {
  for_each_test_kernel([](const auto& kernel, const char* name) {
    ParticleSet ps;
    add_block(ps, 0, kN, 0, kN, 0, kN, Kind::Fluid);
    Lattice s = make_setup(std::move(ps), Vec3::Zero(), Vec3::Constant(kN), {false, false, false},
                         kernel.support());
    const std::size_t n = s.ps.size();
    std::vector<double> div(n);
    std::vector<std::uint8_t> flag(n), flag08(n);
    const sph::SurfaceWindow w = sph::surface_window(kernel, kDr);
    const double f = sph::surface_fraction(kernel, kDr);
    sph::FreeSurfaceParams fp;
    fp.dr = kDr;
    sph::free_surface_flags(kernel, s.grid, s.ps, fp, div, flag);
    fp.fraction = 0.8;
    sph::free_surface_flags(kernel, s.grid, s.ps, fp, div, flag08);
    // Counts per layer, and the measured ratio ranges of layers 0 and 1.
    std::array<int, 3> count{}, count08{};
    double l0max = 0, l1min = 1e9;
    const double d0 = sph::interior_divergence(kernel, kDr);
    int wrong = 0, corner1 = 0;
    for (std::size_t a = 0; a < n; ++a) {
      const int l = layer_of(s.ps.position[a]);
      if (l < 3) {
        count[l] += flag[a];
        count08[l] += flag08[a];
      }
      if (l == 0) l0max = std::max(l0max, div[a] / d0);
      if (l == 1) l1min = std::min(l1min, div[a] / d0);
      // Second-layer corner: layer 1 on all three axes.
      bool c1 = true;
      for (int k = 0; k < 3; ++k) {
        const int i = node(s.ps.position[a][k]);
        c1 = c1 && (i == 1 || i == kN - 2);
      }
      const bool expected = l == 0 || (c1 && w.second_corner <= w.outer_face);
      corner1 += c1 && flag[a];
      if (bool(flag[a]) != expected) ++wrong;
    }
    const int outer = kN * kN * kN - (kN - 2) * (kN - 2) * (kN - 2);
    std::printf(
        "  %-15s window: outer face %.4f | 2nd layer face %.4f edge %.4f corner %.4f -> fraction "
        "%.4f; measured layer0 max %.4f layer1 min %.4f; flagged per layer (auto) %d %d %d, "
        "(0.8) %d %d %d; outer layer %d\n",
        name, w.outer_face, w.second_face, w.second_edge, w.second_corner, f, l0max, l1min,
        count[0], count[1], count[2], count08[0], count08[1], count08[2], outer);
    EXPECT_EQ(wrong, 0) << name;
    EXPECT_EQ(count[0], outer) << name;
    EXPECT_NEAR(l0max, w.outer_face, 1e-12) << name;
    if (w.second_corner > w.outer_face) {
      EXPECT_EQ(count[1], 0) << name;
      EXPECT_NEAR(l1min, w.second_corner, 1e-12) << name;
    } else {
      EXPECT_EQ(corner1, 8) << name;
      EXPECT_EQ(count[1], 8) << name;
    }
    // The paper's fixed 0.8: outer layer only where the second layer's corner stays above it.
    EXPECT_EQ(count08[0], outer) << name;
    EXPECT_EQ(count08[1] == 0, w.second_corner > 0.8) << name;
  });
}

TEST(SphFreeSurface, BlockOnWallFloorFlagsTopOnly) {
  for_each_test_kernel([](const auto& kernel, const char* name) {
    ParticleSet ps;
    add_block_over_floor(ps, kN);
    Lattice s = make_setup(std::move(ps), Vec3(0, 0, -3), Vec3(kN, kN, kN), {true, true, false},
                         kernel.support());
    const std::size_t n = s.ps.size();
    std::vector<double> div(n);
    std::vector<std::uint8_t> flag(n);
    sph::FreeSurfaceParams fp;
    fp.dr = kDr;
    const std::size_t count = sph::free_surface_flags(kernel, s.grid, s.ps, fp, div, flag);
    int wrong = 0, bottom = 0;
    for (std::size_t a = 0; a < n; ++a) {
      const int k = node(s.ps.position[a].z());
      const bool expected = s.ps.kind[a] == Kind::Fluid && k == kN - 1;
      if (bool(flag[a]) != expected) ++wrong;
      if (k == 0 && flag[a]) ++bottom;
    }
    std::printf("  %-15s floor block: %zu flagged (top layer %d), bottom fluid layer %d\n", name,
                count, kN * kN, bottom);
    EXPECT_EQ(wrong, 0) << name;
    EXPECT_EQ(count, static_cast<std::size_t>(kN * kN)) << name;
  });
}

}  // namespace
