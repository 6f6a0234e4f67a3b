// Particle shifting (shifting.hpp): zero shift on a uniform periodic lattice; a displaced particle
// is pushed back towards its node (for every kernel, Lind's D = 0.5 h^2, with and without the
// anti-clumping term); Skillen's D = A h |u| dt scales the same shift; the free surface of a block
// over a wall floor: without the treatment the top layer is pushed out, with it no treated
// particle has a normal component, a tangentially displaced surface particle moves back along the
// surface, and the cap holds; near a wall floor the wall-tangential option leaves no shift across
// the floor (and only there).
#include "sphworks/core/particle_set.hpp"
#include "sphworks/spatial/cell_grid.hpp"
#include "sphworks/spatial/pair_loop.hpp"
#include "sphworks/sph/free_surface.hpp"
#include "sphworks/sph/kernels.hpp"
#include "sphworks/sph/shifting.hpp"
#include "sphworks/sph/wcsph_terms.hpp"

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

std::size_t index_of_id(const ParticleSet& ps, std::uint64_t id) {
  return static_cast<std::size_t>(std::find(ps.id.begin(), ps.id.end(), id) - ps.id.begin());
}

TEST(SphShifting, UniformLatticeGetsNoShift) {
  for_each_test_kernel([](const auto& kernel, const char* name) {
    ParticleSet ps;
    add_block(ps, 0, kN, 0, kN, 0, kN, Kind::Fluid);
    Lattice s = make_setup(std::move(ps), Vec3::Zero(), Vec3::Constant(kN), {true, true, true},
                         kernel.support());
    std::vector<Vec3> shift(s.ps.size());
    sph::ShiftingParams sp;
    sp.dr = kDr;
    sph::shifting(kernel, s.grid, s.ps, sp, {}, shift);
    double mx = 0;
    for (const Vec3& v : shift) mx = std::max(mx, v.norm());
    std::printf("  %-15s uniform periodic lattice: max |shift| = %.1e dr\n", name, mx / kDr);
    EXPECT_LT(mx, 1e-12 * kDr) << name;
  });
}

TEST(SphShifting, DisplacedParticleIsPushedBack) {
  for_each_test_kernel([](const auto& kernel, const char* name) {
    for (double R : {0.0, 0.2}) {
      ParticleSet ps;
      add_block(ps, 0, kN, 0, kN, 0, kN, Kind::Fluid);
      const std::uint64_t id = 6 + kN * (6 + kN * 6);
      const Vec3 e = Vec3(1, 2, 0.5).normalized();
      const Vec3 node0 = ps.position[id];
      ps.position[id] += 0.1 * kDr * e;
      ps.velocity[id] = Vec3(0.3, 0, 0.4);  // |u| = 0.5 for the Skillen law
      Lattice s = make_setup(std::move(ps), Vec3::Zero(), Vec3::Constant(kN), {true, true, true},
                           kernel.support());
      const std::size_t a = index_of_id(s.ps, id);
      std::vector<Vec3> shift(s.ps.size()), shift_uncapped(s.ps.size()), shift_sk(s.ps.size());
      sph::ShiftingParams sp;
      sp.dr = kDr;
      sp.tensile_R = R;
      sph::shifting(kernel, s.grid, s.ps, sp, {}, shift);
      sp.max_shift = 0;
      sph::shifting(kernel, s.grid, s.ps, sp, {}, shift_uncapped);
      sp.law = sph::ShiftingLaw::Skillen;
      sp.A = 2.0;
      sp.dt = 1e-4;
      sph::shifting(kernel, s.grid, s.ps, sp, {}, shift_sk);
      const double before = (s.ps.position[a] - node0).norm();
      const double after = (s.ps.position[a] + shift[a] - node0).norm();
      std::printf("  %-15s R=%.1f displaced 0.10 dr: shift along e %+.4f dr (uncapped %+.4f), "
                  "distance to node after %.4f dr\n",
                  name, R, shift[a].dot(e) / kDr, shift_uncapped[a].dot(e) / kDr, after / kDr);
      EXPECT_LT(after, before) << name;
      EXPECT_LT(shift[a].dot(e), 0) << name;
      EXPECT_LE(shift[a].norm(), 0.1 * kDr * (1 + 1e-12)) << name;
      // Skillen: D = A h |u| dt instead of 0.5 h^2 (no cap in either).
      const double ratio = (2.0 * kernel.h * 0.5 * 1e-4) / (0.5 * kernel.h * kernel.h);
      EXPECT_LT((shift_sk[a] - ratio * shift_uncapped[a]).norm(),
                1e-12 * shift_uncapped[a].norm() * ratio)
          << name;
    }
  });
}

// Block of kN^3 fluid over 3 wall layers, periodic x, y: the top layer is the free surface.
Lattice floor_block(double support) {
  ParticleSet ps;
  add_block_over_floor(ps, kN);
  // One top-layer particle displaced tangentially by 0.1 dr along x.
  ps.position[5 + kN * (5 + kN * (kN - 1))].x() += 0.1 * kDr;
  return make_setup(std::move(ps), Vec3(0, 0, -3), Vec3(kN, kN, kN + 1), {true, true, false},
                    support);
}

TEST(SphShifting, FreeSurfaceHasNoNormalShift) {
  for_each_test_kernel([](const auto& kernel, const char* name) {
    Lattice s = floor_block(kernel.support());
    const std::size_t n = s.ps.size();
    const std::size_t moved = index_of_id(s.ps, 5 + kN * (5 + kN * (kN - 1)));
    std::vector<double> div(n);
    std::vector<std::uint8_t> flag(n);
    sph::FreeSurfaceParams fp;
    fp.dr = kDr;
    sph::free_surface_flags(kernel, s.grid, s.ps, fp, div, flag);
    EXPECT_EQ(flag[moved], 1) << name;
    std::vector<Vec3> plain(n), treated(n);
    sph::ShiftingParams sp;
    sp.dr = kDr;
    sph::shifting(kernel, s.grid, s.ps, sp, {}, plain);
    sph::shifting(kernel, s.grid, s.ps, sp, flag, treated);
    // Independent normal n = -G/|G|, G = sum_b V_b grad_a W_ab (brute force).
    auto normal = [&](std::size_t a) {
      Vec3 G = Vec3::Zero();
      for (std::size_t b = 0; b < n; ++b) {
        if (b == a) continue;
        Vec3 r = s.ps.position[a] - s.ps.position[b];
        for (int k = 0; k < 2; ++k) r[k] -= kN * kDr * std::round(r[k] / (kN * kDr));
        const double r2 = r.squaredNorm();
        if (r2 >= kernel.support() * kernel.support()) continue;
        G += (s.ps.mass[b] / s.ps.density[b]) * sph::grad_W(kernel, r, r2);
      }
      return Vec3(-G.normalized());
    };
    double top_plain = 1e9, normal_comp = 0, max_out = -1e9;
    for (std::size_t a = 0; a < n; ++a) {
      if (s.ps.kind[a] != Kind::Fluid) {
        EXPECT_EQ(treated[a], Vec3::Zero());
        continue;
      }
      if (flag[a] && a != moved) top_plain = std::min(top_plain, plain[a].z());
      if (flag[a]) normal_comp = std::max(normal_comp, std::abs(treated[a].dot(normal(a))));
      max_out = std::max(max_out, treated[a].z());
    }
    const Vec3 nm = normal(moved);
    std::printf("  %-15s surface: plain shift pushes the top layer out by >= %.4f dr; treated: "
                "max |shift.n| %.1e dr, max outward z %.2e dr; moved particle shift (%.4f %.4f "
                "%.4f) dr, n = (%.3f %.3f %.3f)\n",
                name, top_plain / kDr, normal_comp / kDr, max_out / kDr, treated[moved].x() / kDr,
                treated[moved].y() / kDr, treated[moved].z() / kDr, nm.x(), nm.y(), nm.z());
    EXPECT_GT(top_plain, 0.01 * kDr) << name;
    EXPECT_LT(normal_comp, 1e-12 * kDr) << name;
    EXPECT_LT(treated[moved].x(), 0) << name;  // back along the surface, towards its node
    // Untreated near-surface particles (|G| h < near_gradient) and the moved particle's
    // neighbours may still move out a little: measured <= 1.4e-3 dr.
    EXPECT_LT(max_out, 0.005 * kDr) << name;
  });
}

// Near a wall, wall_tangential removes the shift along the walls' kernel-weighted normal: on a
// jittered block over a floor (normals +z), no fluid particle with floor neighbours keeps a
// vertical shift; the same call without the option shifts them vertically; particles farther
// than a support from the floor get the option's shift unchanged, bit for bit.
TEST(SphShifting, WallTangentialShiftsAlongTheFloorOnly) {
  for_each_test_kernel([](const auto& kernel, const char* name) {
    ParticleSet ps;
    add_block_over_floor(ps, kN);
    for (std::size_t i = 0; i < ps.size(); ++i) {
      if (ps.kind[i] != Kind::Fluid) {
        ps.normal[i] = Vec3(0, 0, 1);
        continue;
      }
      // A deterministic jitter of 0.05 dr per axis (no random engine: the same on every run).
      for (int k = 0; k < 3; ++k)
        ps.position[i][k] += 0.05 * kDr * std::sin(1.7 * static_cast<double>(i) + 2.3 * k);
    }
    Lattice s = make_setup(std::move(ps), Vec3(0, 0, -3), Vec3(kN, kN, kN + 1),
                           {true, true, false}, kernel.support());
    const std::size_t n = s.ps.size();
    std::vector<Vec3> plain(n), along(n);
    sph::ShiftingParams sp;
    sp.dr = kDr;
    sph::ShiftingWorkspace ws;
    sph::shifting(kernel, s.grid, s.ps, sp, {}, {}, plain, ws);
    sp.wall_tangential = true;
    sph::shifting(kernel, s.grid, s.ps, sp, {}, {}, along, ws);
    // Has a wall or fictitious neighbour (brute force, periodic in x and y).
    const auto by_the_floor = [&](std::size_t a) {
      for (std::size_t b = 0; b < n; ++b) {
        if (s.ps.kind[b] == Kind::Fluid) continue;
        Vec3 r = s.ps.position[a] - s.ps.position[b];
        for (int k = 0; k < 2; ++k) r[k] -= kN * kDr * std::round(r[k] / (kN * kDr));
        if (r.squaredNorm() < kernel.support() * kernel.support()) return true;
      }
      return false;
    };
    double plain_z = 0, along_z = 0;
    int near = 0, far_differ = 0;
    for (std::size_t a = 0; a < n; ++a) {
      if (s.ps.kind[a] != Kind::Fluid) continue;
      if (by_the_floor(a)) {
        ++near;
        plain_z = std::max(plain_z, std::abs(plain[a].z()));
        along_z = std::max(along_z, std::abs(along[a].z()));
      } else if (!(along[a] == plain[a])) {
        ++far_differ;
      }
    }
    std::printf("  %-15s %d fluid particles within a support of the floor: max |shift_z| %.2e dr "
                "free, %.1e dr along the walls\n",
                name, near, plain_z / kDr, along_z / kDr);
    EXPECT_GT(near, 0) << name;
    EXPECT_GT(plain_z, 1e-4 * kDr) << name;  // the check can fail: without the option they move
    EXPECT_LT(along_z, 1e-15 * kDr) << name;
    EXPECT_EQ(far_differ, 0) << name;
  });
}

}  // namespace
