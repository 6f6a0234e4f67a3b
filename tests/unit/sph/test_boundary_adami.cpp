// Adami et al. 2012 wall boundary (boundary_adami.hpp): a still fluid with exact hydrostatic
// pressure over a floor (1 wall + 2 fictitious layers) gives each wall particle the hydrostatic
// pressure at its own depth (the (g - a_w) term makes it exact for a linear field); the same with a
// Tait-consistent hydrostatic density; wall acceleration a_w = g removes the term; uniform fluid
// velocity gives u_w = 2 u_wall - u (free slip: only the normal part mirrored); dry walls get
// p = 0, rho0, u = 0; the pressure floor.
#include "sphworks/core/particle_set.hpp"
#include "sphworks/spatial/cell_grid.hpp"
#include "sphworks/spatial/pair_loop.hpp"
#include "sphworks/sph/boundary_adami.hpp"
#include "sphworks/sph/eos.hpp"
#include "sphworks/sph/kernels.hpp"

#include "operator_fixture.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <vector>

namespace {

using namespace sphworks::test;

constexpr int kN = 10;
constexpr double kG = 9.81;

// kN^3 fluid (nodes z = 0..kN-1) over a wall layer (z = -1) and 2 fictitious layers (-2, -3);
// free surface at z_s = kN kDr. linear: p = rho0 g (z_s - z), rho = rho0; otherwise rho = the
// exact hydrostatic density and p = Tait(rho).
Lattice tank(double support, const sph::Tait& eos, bool linear) {
  ParticleSet ps;
  add_block_over_floor(ps, kN);
  for (std::size_t i = 0; i < ps.size(); ++i) {
    const double depth = kN * kDr - ps.position[i].z();
    if (ps.kind[i] != Kind::Fluid) continue;
    if (linear) {
      ps.pressure[i] = kRho0 * kG * depth;
    } else {
      ps.density[i] = sph::hydrostatic_density(eos, kG, depth);
      ps.pressure[i] = eos.pressure(ps.density[i]);
    }
  }
  return make_setup(std::move(ps), Vec3(0, 0, -3), Vec3(kN, kN, kN), {false, false, false},
                    support);
}

TEST(SphAdami, HydrostaticWallPressure) {
  for_each_test_kernel([](const auto& kernel, const char* name) {
    const double H = kN * kDr;
    sph::AdamiParams ap;
    ap.eos = sph::Tait{kRho0, 10 * std::sqrt(kG * H)};
    ap.gravity = Vec3(0, 0, -kG);
    for (bool linear : {true, false}) {
      Lattice s = tank(kernel.support(), ap.eos, linear);
      const std::size_t n = s.ps.size();
      std::vector<double> p(n), rho(n);
      std::vector<Vec3> u(n);
      sph::adami_boundary(kernel, s.grid, s.ps, ap, {}, p, rho, u);
      double err = 0, err_rho = 0;
      int wet = 0, dry = 0;
      for (std::size_t a = 0; a < n; ++a) {
        if (s.ps.kind[a] == Kind::Fluid) {
          EXPECT_EQ(p[a], s.ps.pressure[a]);
          EXPECT_EQ(rho[a], s.ps.density[a]);
          continue;
        }
        const double depth = H - s.ps.position[a].z();
        // Distance to the nearest fluid layer (z = 0.5 kDr) decides whether it has fluid nbrs.
        const bool has_fluid = 0.5 * kDr - s.ps.position[a].z() < kernel.support() * (1 - 1e-9);
        if (!has_fluid) {
          ++dry;
          EXPECT_EQ(p[a], 0.0) << name;
          EXPECT_EQ(rho[a], kRho0) << name;
          EXPECT_EQ(u[a], Vec3::Zero()) << name;
          continue;
        }
        ++wet;
        const double p_ref = linear ? kRho0 * kG * depth
                                    : ap.eos.pressure(sph::hydrostatic_density(ap.eos, kG, depth));
        err = std::max(err, std::abs(p[a] / p_ref - 1));
        err_rho = std::max(err_rho, std::abs(rho[a] / ap.eos.density(p[a]) - 1));
      }
      std::printf("  %-15s %s: %d wall/fictitious with fluid nbrs, max |p_w/p_hydro - 1| = %.1e; "
                  "%d dry\n",
                  name, linear ? "linear p, rho0  " : "Tait hydrostatic", wet, err, dry);
      EXPECT_GT(wet, 0) << name;
      // Linear p with constant rho: exact pair by pair. Tait hydrostatic: rho varies with depth
      // and the formula weighs g . r_wf with rho_f, not the mean density between f and w, an
      // error of (drho/dz) g dz^2 / 2 = rho0 g^2 dz^2 / (2 c0^2) per pair: 3.4e-4 relative here
      // (H = 10 dr, c0 = 10 sqrt(gH), dz up to the support), O((dr/H)^2) at real resolutions.
      EXPECT_LT(err, linear ? 1e-12 : 1e-3) << name;
      EXPECT_EQ(err_rho, 0.0) << name;
    }
  });
}

TEST(SphAdami, WallAccelerationAndVelocity) {
  const sph::QuarticKernel kernel(1.5 * kDr);
  sph::AdamiParams ap;
  ap.eos = sph::Tait{kRho0, 10.0};
  ap.gravity = Vec3(0, 0, -kG);
  Lattice s = tank(kernel.support(), ap.eos, true);
  const std::size_t n = s.ps.size();
  const Vec3 uf(0.3, -0.2, 0.1), uwall(1.0, 0.0, 0.0);
  for (std::size_t a = 0; a < n; ++a) {
    if (s.ps.kind[a] == Kind::Fluid) s.ps.velocity[a] = uf;
  }
  std::vector<double> p(n), rho(n), p_acc(n);
  std::vector<Vec3> u(n), u2(n);
  sph::adami_boundary(kernel, s.grid, s.ps, ap, {}, p, rho, u);
  // a_w = g: the gravity term vanishes, p_w is the kernel-weighted mean of p_f.
  std::vector<Vec3> acc(n, ap.gravity);
  sph::adami_boundary(kernel, s.grid, s.ps, ap, acc, p_acc, rho, u2);
  double err_u = 0, err_mean = 0;
  for (std::size_t a = 0; a < n; ++a) {
    if (s.ps.kind[a] == Kind::Fluid) {
      EXPECT_EQ(u[a], uf);
      continue;
    }
    err_u = std::max(err_u, (u[a] + uf).norm() / uf.norm());
    double sw = 0, sp = 0;
    for (std::size_t f = 0; f < n; ++f) {
      if (s.ps.kind[f] != Kind::Fluid) continue;
      const double w = kernel.W((s.ps.position[a] - s.ps.position[f]).norm());
      sw += w;
      sp += w * s.ps.pressure[f];
    }
    if (sw > 0) err_mean = std::max(err_mean, std::abs(p_acc[a] - sp / sw) / (sp / sw));
  }
  std::printf("  fixed wall, uniform u: max |u_w + u|/|u| = %.1e; a_w = g: max rel dev from the "
              "weighted mean of p_f %.1e\n",
              err_u, err_mean);
  EXPECT_LT(err_u, 1e-14);
  EXPECT_LT(err_mean, 1e-12);
  // A moving wall: u_w = 2 u_wall - u.
  for (std::size_t a = 0; a < n; ++a)
    if (s.ps.kind[a] != Kind::Fluid) s.ps.velocity[a] = uwall;
  sph::adami_boundary(kernel, s.grid, s.ps, ap, {}, p, rho, u);
  double err_m = 0;
  for (std::size_t a = 0; a < n; ++a)
    if (s.ps.kind[a] != Kind::Fluid && s.ps.position[a].z() > -2 * kDr)
      err_m = std::max(err_m, (u[a] - (2 * uwall - uf)).norm());
  EXPECT_LT(err_m, 1e-14);
  EXPECT_THROW(sph::adami_boundary(kernel, s.grid, s.ps, ap, {}, std::span<double>(s.ps.pressure),
                                   rho, u),
               sphworks::Error);
}

// Free slip: the wall particles take the fluid's tangential velocity and mirror only its normal
// part about the wall's (u_w = ubar - 2 ((ubar - u_wall).n) n); a wall particle without a normal
// keeps no slip.
TEST(SphAdami, FreeSlipMirrorsOnlyTheNormalVelocity) {
  const sph::QuarticKernel kernel(1.5 * kDr);
  sph::AdamiParams ap;
  ap.eos = sph::Tait{kRho0, 10.0};
  ap.gravity = Vec3(0, 0, -kG);
  ap.free_slip = true;
  Lattice s = tank(kernel.support(), ap.eos, true);
  const std::size_t n = s.ps.size();
  s.ps.normal.assign(n, Vec3::Zero());
  const Vec3 uf(0.3, -0.2, 0.1);
  std::size_t without_normal = n;
  for (std::size_t a = 0; a < n; ++a) {
    if (s.ps.kind[a] == Kind::Fluid) {
      s.ps.velocity[a] = uf;
    } else if (without_normal == n && s.ps.position[a].z() > -1.5 * kDr) {
      without_normal = a;  // one wall-layer particle left without a normal
    } else {
      s.ps.normal[a] = Vec3(0, 0, 1);
    }
  }
  ASSERT_LT(without_normal, n);
  std::vector<double> p(n), rho(n);
  std::vector<Vec3> u(n);
  for (const Vec3& uwall : {Vec3(0, 0, 0), Vec3(1.0, 0.5, 0.05)}) {
    for (std::size_t a = 0; a < n; ++a)
      if (s.ps.kind[a] != Kind::Fluid) s.ps.velocity[a] = uwall;
    sph::adami_boundary(kernel, s.grid, s.ps, ap, {}, p, rho, u);
    const Vec3 expected(uf.x(), uf.y(), 2 * uwall.z() - uf.z());
    double err = 0;
    std::size_t wet = 0;
    for (std::size_t a = 0; a < n; ++a) {
      if (s.ps.kind[a] == Kind::Fluid || a == without_normal || !(rho[a] > 0)) continue;
      if (p[a] == 0 && u[a] == Vec3::Zero()) continue;  // dry: no fluid within reach
      ++wet;
      err = std::max(err, (u[a] - expected).norm());
    }
    EXPECT_GT(wet, 100u);
    EXPECT_LT(err, 1e-14) << "u_wall = " << uwall.transpose();
    EXPECT_LT((u[without_normal] - (2 * uwall - uf)).norm(), 1e-14) << "no normal: no slip";
  }
}

// Curved walls: water in solid-body rotation u = Omega x r inside a cylinder (1 wall + 2
// fictitious rings, normals to the axis), p = rho Omega^2 r^2 / 2, no gravity. The exact field
// continued to each wall particle is rho Omega^2 r_w^2 / 2; Adami's extrapolation takes the
// fluid's acceleration normal to the wall to be zero and misses the rise towards the wall
// (rho Omega^2 r per metre: about a pressure step of the spacing per layer); the centripetal
// term (the wall's curvature fitted to its layer's normals) restores it: against Adami's sum
// with the fluid's exact acceleration, and closer to the exact field (a linear extrapolation
// of a quadratic field keeps an error of its own). A flat floor under moving water is
// unchanged by the term (its curvature fits to zero).
TEST(SphAdami, CentripetalTermOnACurvedWall) {
  const sph::QuarticKernel kernel(1.5 * kDr);
  // A radius of 24 dr: the spillway's flood bucket is 28.6 dr.
  const double Rc = 24 * kDr, omega = 1.0, kPi = 3.14159265358979323846;
  const int nz = 12, nxy = 56;
  const Vec3 c(28 * kDr, 28 * kDr, 0);
  ParticleSet ps;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < nxy; ++j)
      for (int i = 0; i < nxy; ++i) {
        const Vec3 x = (Vec3(i + 0.5, j + 0.5, k + 0.5)) * kDr;
        const Vec3 rxy(x.x() - c.x(), x.y() - c.y(), 0);
        if (rxy.norm() < Rc - 0.5 * kDr) add(ps, i, j, k, Kind::Fluid);
      }
  for (int layer = 0; layer < 3; ++layer) {
    const double R = Rc + layer * kDr;
    const int na = static_cast<int>(std::lround(2 * kPi * R / kDr));
    for (int k = 0; k < nz; ++k)
      for (int a = 0; a < na; ++a) {
        const double th = 2 * kPi * a / na;
        const Vec3 x(c.x() + R * std::cos(th), c.y() + R * std::sin(th), (k + 0.5) * kDr);
        add(ps, 0, 0, 0, layer == 0 ? Kind::Wall : Kind::Fictitious, x / kDr - Vec3(0.5, 0.5, 0.5));
      }
  }
  const std::size_t n = ps.size();
  ps.normal.assign(n, Vec3::Zero());
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 rxy(ps.position[i].x() - c.x(), ps.position[i].y() - c.y(), 0);
    if (ps.kind[i] == Kind::Fluid) {
      ps.velocity[i] = omega * Vec3(-rxy.y(), rxy.x(), 0);
      ps.pressure[i] = 0.5 * kRho0 * omega * omega * rxy.squaredNorm();
    } else {
      ps.normal[i] = -rxy.normalized();
    }
  }
  Lattice s = make_setup(std::move(ps), Vec3(0, 0, 0), Vec3(nxy, nxy, nz), {false, false, false},
                         kernel.support());
  sph::AdamiParams ap;
  ap.eos = sph::Tait{kRho0, 10.0};
  ap.gravity = Vec3::Zero();
  ap.layer_tolerance = 0.5 * kDr;
  std::vector<double> p(n), rho(n);
  std::vector<Vec3> u(n);
  // The reference: Adami's sum with each fluid particle's exact acceleration -Omega^2 (x_f - c)
  // in place of the wall's, p_ref = sum_f (p_f - rho_f a_f . r_wf) W / sum_f W (what the term
  // approximates from the wall's curvature and the fluid's velocity), by brute force.
  std::vector<double> ref(n, 0.0);
  for (std::size_t w = 0; w < n; ++w) {
    const Vec3& xw = s.ps.position[w];
    if (s.ps.kind[w] == Kind::Fluid || std::abs(xw.z() - 0.5 * nz * kDr) > 1.01 * kDr) continue;
    double sp = 0, sw = 0;
    for (std::size_t f = 0; f < n; ++f) {
      if (s.ps.kind[f] != Kind::Fluid) continue;
      const Vec3 r_wf = xw - s.ps.position[f];
      const double W = kernel.W(r_wf.norm());
      if (W <= 0) continue;
      const Vec3 xf = s.ps.position[f];
      const Vec3 a = -omega * omega * Vec3(xf.x() - c.x(), xf.y() - c.y(), 0);
      sp += (s.ps.pressure[f] - kRho0 * a.dot(r_wf)) * W;
      sw += W;
    }
    ref[w] = sp / sw;
  }
  double err[2] = {0, 0}, err_exact[2] = {0, 0};
  const double scale = kRho0 * omega * omega * Rc * kDr;  // the pressure step of one spacing
  for (int on = 0; on < 2; ++on) {
    ap.centripetal = on == 1;
    sph::adami_boundary(kernel, s.grid, s.ps, ap, {}, p, rho, u);
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3& x = s.ps.position[i];
      if (s.ps.kind[i] == Kind::Fluid || std::abs(x.z() - 0.5 * nz * kDr) > 1.01 * kDr) continue;
      const double r2 = std::pow(x.x() - c.x(), 2) + std::pow(x.y() - c.y(), 2);
      err[on] = std::max(err[on], std::abs(p[i] - ref[i]) / scale);
      err_exact[on] =
          std::max(err_exact[on], std::abs(p[i] - 0.5 * kRho0 * omega * omega * r2) / scale);
    }
  }
  std::printf("  rotating cylinder, max |p_w - p_ref| / (rho Omega^2 R dr): %.3f without the "
              "centripetal term, %.3f with it; against the exact field rho Omega^2 r_w^2/2 "
              "(the linear extrapolation of a quadratic field): %.3f, %.3f\n",
              err[0], err[1], err_exact[0], err_exact[1]);
  EXPECT_GT(err[0], 1.0);
  EXPECT_LT(err[1], 0.1 * err[0]);
  EXPECT_LT(err_exact[1], 0.5 * err_exact[0]);

  // The flat floor of the hydrostatic tank, water moving along it: the same with and without.
  Lattice t = tank(kernel.support(), ap.eos, true);
  const std::size_t m = t.ps.size();
  t.ps.normal.assign(m, Vec3::Zero());
  for (std::size_t i = 0; i < m; ++i) {
    if (t.ps.kind[i] == Kind::Fluid)
      t.ps.velocity[i] = Vec3(2.0, 1.0, 0.0);
    else
      t.ps.normal[i] = Vec3(0, 0, 1);
  }
  ap.gravity = Vec3(0, 0, -kG);
  std::vector<double> p0(m), p1(m), r0(m);
  std::vector<Vec3> u0(m);
  ap.centripetal = false;
  sph::adami_boundary(kernel, t.grid, t.ps, ap, {}, p0, r0, u0);
  ap.centripetal = true;
  sph::adami_boundary(kernel, t.grid, t.ps, ap, {}, p1, r0, u0);
  double flat = 0;
  for (std::size_t i = 0; i < m; ++i) flat = std::max(flat, std::abs(p1[i] - p0[i]));
  EXPECT_LT(flat, 1e-9 * kRho0 * kG * kN * kDr);
}

TEST(SphAdami, PressureFloor) {
  const sph::CubicKernel kernel(1.3 * kDr);
  sph::AdamiParams ap;
  ap.eos = sph::Tait{kRho0, 10.0};
  ap.gravity = Vec3::Zero();
  Lattice s = tank(kernel.support(), ap.eos, true);
  const std::size_t n = s.ps.size();
  for (std::size_t a = 0; a < n; ++a)
    if (s.ps.kind[a] == Kind::Fluid) s.ps.pressure[a] = -0.9 * ap.eos.B();
  std::vector<double> p(n), rho(n);
  std::vector<Vec3> u(n);
  sph::adami_boundary(kernel, s.grid, s.ps, ap, {}, p, rho, u);
  for (std::size_t a = 0; a < n; ++a) {
    if (s.ps.kind[a] != Kind::Wall) continue;
    EXPECT_EQ(p[a], -0.5 * ap.eos.B());
    EXPECT_EQ(rho[a], ap.eos.density(-0.5 * ap.eos.B()));
  }
  ap.min_pressure_B = -1.0;
  EXPECT_THROW(sph::adami_boundary(kernel, s.grid, s.ps, ap, {}, p, rho, u), sphworks::Error);
}

}  // namespace
