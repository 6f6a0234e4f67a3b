// Smagorinsky's eddy viscosity (eddy_viscosity.hpp): on a lattice, a simple shear u = (gamma z,
// 0, 0) gives nu_t = (Cs dr)^2 gamma away from the block's faces (|S| = gamma), for every kernel;
// a rigid rotation and a uniform translation have no strain and give none; wall particles get 0
// and are not read as strain; the thread count does not change a bit.
#include "sphworks/core/particle_set.hpp"
#include "sphworks/spatial/cell_grid.hpp"
#include "sphworks/sph/eddy_viscosity.hpp"
#include "sphworks/sph/kernels.hpp"

#include "operator_fixture.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

namespace {

using namespace sphworks::test;

constexpr int kN = 12;
constexpr double kLength = 0.12 * kDr;  // Cs dr

// A kN^3 fluid block, periodic in x and y, bounded in z by one wall layer under it; velocity
// field u(x) on the fluid, the walls at rest.
template <class U>
Lattice sheared_block(double support, const U& velocity) {
  ParticleSet ps;
  add_block(ps, 0, kN, 0, kN, 0, kN, Kind::Fluid);
  add_block(ps, 0, kN, 0, kN, -1, 0, Kind::Wall);
  for (std::size_t i = 0; i < ps.size(); ++i)
    if (ps.kind[i] == Kind::Fluid) ps.velocity[i] = velocity(ps.position[i]);
  return make_setup(std::move(ps), Vec3(0, 0, -4), Vec3(kN, kN, kN + 4), {true, true, false},
                    support);
}

// The largest |nu_t / expected - 1| (expected > 0) or |nu_t| / length^2 (expected = 0, in 1/s)
// over the fluid farther than one support from the block's faces and periodic seams.
template <class K, class U>
double interior_error(const K& kernel, const U& velocity, double expected,
                      std::vector<double>* all = nullptr, int threads = 0,
                      bool everywhere = false) {
  Lattice s = sheared_block(kernel.support(), velocity);
  std::vector<double> nu(s.ps.size());
  std::vector<Eigen::Matrix3d> grad(s.ps.size());
  sph::smagorinsky_viscosity(kernel, s.grid, s.ps, kRho0, kLength, nu, grad, threads);
  double err = 0;
  for (std::size_t i = 0; i < s.ps.size(); ++i) {
    if (s.ps.kind[i] != Kind::Fluid) {
      EXPECT_EQ(nu[i], 0.0);
      continue;
    }
    // A rotation is not periodic: the seams in x and y are left out like the faces in z.
    const Vec3& x = s.ps.position[i];
    if (!everywhere && ((x.array() < kernel.support()).any() ||
                        (x.array() > kN * kDr - kernel.support()).any()))
      continue;
    err = std::max(err, expected > 0 ? std::abs(nu[i] / expected - 1)
                                     : std::abs(nu[i]) / (kLength * kLength));
  }
  if (all) {
    std::vector<std::pair<std::uint64_t, double>> by_id;
    for (std::size_t i = 0; i < s.ps.size(); ++i) by_id.emplace_back(s.ps.id[i], nu[i]);
    std::sort(by_id.begin(), by_id.end());
    all->clear();
    for (const auto& [id, v] : by_id) all->push_back(v);
  }
  return err;
}

TEST(SmagorinskyViscosity, SimpleShearGivesTheMixingLengthTimesTheShearRate) {
  const double gamma = 7.0;  // 1/s
  for_each_test_kernel([&](const auto& kernel, const char* name) {
    const double err =
        interior_error(kernel, [&](const Vec3& x) { return Vec3(gamma * x.z(), 0, 0); },
                       kLength * kLength * gamma);
    std::printf("  %-15s simple shear: max |nu_t / (Cs dr)^2 gamma - 1| = %.2e\n", name, err);
    // The lattice sum of V r (x) grad W is -I only to the kernel's truncation on the lattice:
    // 2.1 % for Wendland at alpha 1.3, 0.06 % at the ISPH preset's alpha 2.
    EXPECT_LT(err, 0.03) << name;
  });
}

TEST(SmagorinskyViscosity, RigidMotionHasNoEddyViscosity) {
  const Vec3 omega(0.3, -1.1, 2.0), u0(1.5, -0.5, 0.2);
  for_each_test_kernel([&](const auto& kernel, const char* name) {
    const double rot = interior_error(
        kernel, [&](const Vec3& x) { return Vec3(omega.cross(x - Vec3::Constant(0.06))); }, 0);
    // Everywhere, next to the floor too: the walls at rest are not read as strain.
    const double tra =
        interior_error(kernel, [&](const Vec3&) { return u0; }, 0, nullptr, 0, true);
    std::printf("  %-15s rotation: |S| = %.1e 1/s, translation: %.1e 1/s\n", name, rot, tra);
    // |omega| ~ 2.3 1/s: a strain 1e-9 of it is round-off.
    EXPECT_LT(rot, 1e-9) << name;
    EXPECT_EQ(tra, 0.0) << name;
  });
}

TEST(SmagorinskyViscosity, ThreadCountDoesNotChangeABit) {
  const sph::WendlandKernel kernel(2.0 * kDr);
  std::vector<double> one, two;
  const auto u = [](const Vec3& x) { return Vec3(std::sin(40 * x.z()), x.x() * x.y(), 0); };
  interior_error(kernel, u, 1, &one, 1);
  interior_error(kernel, u, 1, &two, 2);
  ASSERT_EQ(one.size(), two.size());
  EXPECT_TRUE(one == two);
}

}  // namespace
