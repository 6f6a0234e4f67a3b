// Kernel completeness next to the walls (sph-wall core): Sum_b V_b W(x - r_b) over the fluid
// lattice + wall + fictitious particles of the SPHERIC tank and box, with and without the
// compensation of the fluid gap next to off-lattice surfaces, on a flat floor, and a
// least-squares calibration of the volumes measured for comparison (docs/walls.md).
#include "spheric_walls.hpp"

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/Sparse>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

using namespace sphworks;
using namespace sphworks::test::walls;

// Uncompensated walls: the fluid's own gap next to off-lattice surfaces shows (docs/walls.md).
TEST(WallSampling, SphericKernelCompleteness) {
  const auto& [ps, rep] = spheric();
  std::vector<Vec3> pos;
  std::vector<double> vol;
  append_set(pos, vol, ps);
  append_set(pos, vol, spheric_fluid());
  // Asserted: the on-lattice tank regions; measured (docs/walls.md): the others.
  const bool asserted[kRegions] = {true, true, true, false, false, false, false, false};
  const auto pts = spheric_region_points();
  for (int r = 0; r < kRegions; ++r) {
    ASSERT_GE(pts[r].size(), 200u) << kRegionNames[r];
    // The concave corner: measured max 1.035 (quartic 1.5), 1.033 (cubic 1.732), 1.025
    // (Wendland 2): the end correction is one-dimensional and the three faces' second-order
    // cross terms add up there; asserted at the measured level, not at 1.03.
    check_completeness(pos, vol, pts[r], kDr, 0, kRegionNames[r], asserted[r], 0.97, r == TankCorner ? 1.04 : 1.03);
  }
}

// The fluid's gap next to off-lattice surfaces moved into the wall volumes
// (compensate_fluid_gap): on-lattice particles keep their volumes bit for bit; the kernel sums
// of the off-lattice regions are printed for both variants (docs/walls.md) and asserted, for
// the default (second order), at the measured levels.
TEST(WallSampling, SphericGapCompensation) {
  const auto& [ps0, rep0] = spheric();
  const ParticleSet fluid = spheric_fluid();
  const auto pts = spheric_region_points();
  // Measured with the default (quartic 1.5, cubic 1.732, Wendland 2; docs/walls.md): tank
  // off-lattice 0.978-1.039, box faces 0.946-1.016, box convex edges 0.967-1.017, box corners
  // 0.983-1.007, box-floor 0.966-1.049 (as generated: 0.87-1.07, 0.70-1.00, 0.77-1.00,
  // 0.90-1.00, 0.80-1.02).
  const double lo[kRegions] = {0.97, 0.97, 0.97, 0.97, 0.94, 0.96, 0.975, 0.96};
  const double hi[kRegions] = {1.03, 1.03, 1.04, 1.045, 1.025, 1.025, 1.01, 1.055};
  for (int variant = 0; variant < 2; ++variant) {
    ParticleSet ps = ps0;
    g::GapOptions go;
    go.second_order = variant == 0;
    const auto gr = g::compensate_fluid_gap(ps, fluid, spheric_specs(), spheric_options(), go, rep0.wall_area);
    std::printf("gap (%s order): %zu walls, %zu compensated (%zu clamped, %zu edge rows), %zu on lattice, %zu no fluid, g %.3f..%.3f dr, net %+.3e m3\n",
                variant ? "first" : "second", gr.walls, gr.compensated, gr.clamped, gr.edge_rows, gr.on_lattice, gr.no_fluid,
                gr.gap_min_dr, gr.gap_max_dr, gr.volume_added);
    // Expected gaps: tank x = 0 at 0.318 dr, the box top at 1.109 dr (its 0.109 dr node dropped).
    EXPECT_NEAR(gr.gap_min_dr, 3.22 / kDr - std::floor(3.22 / kDr - 0.5) - 0.5, 1e-9);
    EXPECT_NEAR(gr.gap_max_dr, 1.0 + (std::ceil(kBoxHi.z() / kDr - 0.5) + 0.5) - kBoxHi.z() / kDr, 1e-9);
    EXPECT_EQ(gr.walls, gr.compensated + gr.on_lattice + gr.no_fluid);
    EXPECT_EQ(gr.clamped, 0u);
    // On-lattice surfaces (tank z = 0, y = 0, x = 3.22) keep every volume exactly; off-lattice
    // wall particles (tank x = 0, y = 1, box faces) all change.
    for (std::size_t i = 0; i < ps.size(); ++i) {
      const Vec3& x = ps.position[i];
      const bool off = ps.body[i] == 1 || x.x() < 1e-9 || x.y() > 1 - 1e-9;
      if (!off) {
        EXPECT_EQ(ps.volume[i], ps0.volume[i]) << i;
      }
      if (off && ps.kind[i] == Kind::Wall && ps.body[i] == 0 && x.z() > kDr) {
        EXPECT_NE(ps.volume[i], ps0.volume[i]) << i;
      }
    }
    std::vector<Vec3> pos;
    std::vector<double> vol;
    append_set(pos, vol, ps);
    append_set(pos, vol, fluid);
    for (int r = 0; r < kRegions; ++r)
      check_completeness(pos, vol, pts[r], kDr, 0, kRegionNames[r], variant == 0, lo[r], hi[r]);
  }
}

// A flat floor against fluid whose first node sits g above it (x and y periodic): the gap
// compensation brings the kernel sums into [0.97, 1.03] for g from 0.25 to 1.11 dr ([0.97, 1.04] at 1.25 dr),
// where without it they leave the band (measured minima 0.67..0.87 for g >= 0.78 dr, maxima
// up to 1.08 for g = 0.25 dr).
TEST(WallSampling, GapCompensationOnAFlatFloor) {
  const double dr = 0.02, L = 10 * dr, H = 12 * dr;
  io::SurfaceSet s;
  s.bodies = {test::box_fluid_inside("slab", Vec3::Zero(), Vec3(L, L, H))};
  g::WallOptions o;
  o.dr = dr;
  o.periodic_axes = {0, 1};
  o.domain_min = Vec3(0, 0, -1);
  o.domain_max = Vec3(L, L, 1);
  const std::vector<g::WallBodySpec> specs{{"slab", 0, io::FluidSide::Inside, 3, 0.0}};
  g::WallReport rep;
  const auto walls0 = g::generate_walls(s, specs, o, rep);
  std::vector<Vec3> points;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> U(0, 1);
  for (int n = 0; n < 600; ++n) points.push_back(Vec3(L * U(rng), L * U(rng), (0.25 + 3.5 * U(rng)) * dr));
  for (double gdr : {0.25, 0.5, 0.78, 1.11, 1.25}) {
    ParticleSet fluid;  // nodes at (g + k) dr, 0.25 dr clear of the ceiling at 12 dr
    double top = 0;
    for (int i = 0; i < 10; ++i)
      for (int j = 0; j < 10; ++j)
        for (int k = 0; gdr + k < 11.75; ++k) {
          const std::size_t n = fluid.size();
          fluid.resize(n + 1);
          fluid.position[n] = Vec3((i + 0.5) * dr, (j + 0.5) * dr, (gdr + k) * dr), fluid.volume[n] = dr * dr * dr;
          top = gdr + k;
        }
    for (int on = 0; on < 2; ++on) {
      ParticleSet walls = walls0;
      g::GapOptions go;
      go.enabled = on == 1;
      const auto gr = g::compensate_fluid_gap(walls, fluid, specs, o, go);
      if (on) {
        EXPECT_EQ(gr.walls, 200u);  // floor and ceiling, 10 x 10 each
        EXPECT_EQ(gr.compensated + gr.on_lattice, 200u);
        EXPECT_NEAR(gr.gap_min_dr, std::min(gdr, 12 - top), 1e-9);  // floor and ceiling gaps
      }
      if (gdr == 0.5) {  // on the lattice: bit-identical
        for (std::size_t i = 0; i < walls.size(); ++i) {
          if (walls.position[i].z() < H / 2) {
            EXPECT_EQ(walls.volume[i], walls0.volume[i]);
          }
        }
      }
      // check_completeness wraps x only: the y images are copied in.
      std::vector<Vec3> pos;
      std::vector<double> vol;
      for (double dy : {-L, 0.0, L}) {
        for (std::size_t i = 0; i < walls.size(); ++i) pos.push_back(walls.position[i] + Vec3(0, dy, 0)), vol.push_back(walls.volume[i]);
        for (std::size_t i = 0; i < fluid.size(); ++i) pos.push_back(fluid.position[i] + Vec3(0, dy, 0)), vol.push_back(fluid.volume[i]);
      }
      char what[80];
      std::snprintf(what, sizeof what, "flat floor g=%.2f dr, %s", gdr, on ? "compensated" : "as generated");
      // g = 1.25 dr, the far end of the clearance range: measured max 1.035 (quartic 1.5), the
      // third-order term of the slab expansion (docs/walls.md).
      check_completeness(pos, vol, points, dr, L, what, on == 1 || gdr == 0.5, 0.97, gdr > 1.2 ? 1.04 : 1.03);
    }
  }
}

// Not the product (docs/walls.md "Not done yet"): what a least-squares calibration of the wall
// and fictitious volumes against the four preset kernels together would give. Samples on a
// dr/2 grid in the fluid within 4 dr of a wall (at least 0.25 dr off), unknowns the relative
// volume change of every wall and fictitious particle, Tikhonov weight 1e-2; measured on
// the test's own random points. ~20 s, 1.4 GB.
TEST(WallSampling, DISABLED_LeastSquaresVolumesReachTheBandForThePresetKernels) {
  const auto& [ps0, rep0] = spheric();
  const ParticleSet fluid = spheric_fluid();
  ParticleSet ps = ps0;
  g::compensate_fluid_gap(ps, fluid, spheric_specs(), spheric_options(), {}, rep0.wall_area);
  const double lambda = 1e-2, spacing = 0.5 * kDr, c = 0.25 * kDr, S = 4 * kDr;
  std::vector<Vec3> samples;
  for (double x = spacing / 2; x < 3.22; x += spacing)
    for (double y = spacing / 2; y < 1; y += spacing)
      for (double z = spacing / 2; z < 0.6; z += spacing) {
        const Vec3 p(x, y, z);
        const double d = std::min({x, 3.22 - x, y, 1 - y, z, box_distance(p, kBoxLo, kBoxHi)});
        if (d >= c && d <= S) samples.push_back(p);
      }
  std::vector<Vec3> pos;
  std::vector<double> vol;
  append_set(pos, vol, ps);
  const std::size_t nsolid = pos.size();
  append_set(pos, vol, fluid);
  Bins bins(pos, S);
  const std::vector<std::pair<sph::KernelName, double>> ks{{sph::KernelName::Quartic, 1.5},
                                                           {sph::KernelName::Cubic, 1.732},
                                                           {sph::KernelName::Wendland, 1.5},
                                                           {sph::KernelName::Wendland, 2.0}};
  std::vector<Eigen::Triplet<double>> trip;
  std::vector<double> rhs;
  for (const auto& [kn, al] : ks)
    sph::with_kernel(kn, al * kDr, [&](const auto& k) {
      for (const auto& x : samples) {
        double s = 0;
        const std::size_t row = rhs.size();
        bins.around(x, k.support(), [&](std::size_t id, double d) {
          const double w = vol[id] * k.W(d);
          s += w;
          if (id < nsolid) trip.emplace_back(row, id, w);
        });
        rhs.push_back(1 - s);
      }
    });
  const std::size_t rows = rhs.size();
  for (std::size_t b = 0; b < nsolid; ++b) trip.emplace_back(rows + b, b, std::sqrt(lambda)), rhs.push_back(0);
  Eigen::SparseMatrix<double> A(static_cast<Eigen::Index>(rhs.size()), static_cast<Eigen::Index>(nsolid));
  A.setFromTriplets(trip.begin(), trip.end());
  const Eigen::VectorXd r = Eigen::Map<Eigen::VectorXd>(rhs.data(), static_cast<Eigen::Index>(rhs.size()));
  Eigen::LeastSquaresConjugateGradient<Eigen::SparseMatrix<double>> lscg;
  lscg.setTolerance(1e-8);
  lscg.compute(A);
  const Eigen::VectorXd x = lscg.solve(r);
  std::printf("least squares: %zu samples, %zu unknowns, %ld iterations; relative volume change %.3f..%.3f\n",
              samples.size(), nsolid, static_cast<long>(lscg.iterations()), x.minCoeff(), x.maxCoeff());
  EXPECT_GT(x.minCoeff(), -0.9);  // every volume stays positive
  for (std::size_t b = 0; b < nsolid; ++b) ps.volume[b] *= 1 + x[static_cast<Eigen::Index>(b)];
  std::vector<Vec3> pos2;
  std::vector<double> vol2;
  append_set(pos2, vol2, ps);
  append_set(pos2, vol2, fluid);
  const auto pts = spheric_region_points();
  for (int reg = 0; reg < kRegions; ++reg)
    check_completeness(pos2, vol2, pts[reg], kDr, 0, kRegionNames[reg], true, 0.97, 1.03, true);
}

// The lattice layout (wall_layout = "lattice") on the same bodies: the fluid lattice continued
// behind the surfaces, with the nodes the fluid's clearance leaves out in front of the box's
// off-lattice faces. Fluid and boundary fill the lattice, so every region is the interior
// lattice sum for every preset kernel, cubic alpha 1 (the ISPH `seed` kernel) included:
// measured 0.9984-1.0031 over the five kernels at 10,000 points (docs/walls.md).
TEST(WallSampling, SphericLatticeLayoutKernelCompleteness) {
  auto specs = spheric_specs();
  for (auto& s : specs) s.layout = g::WallLayout::Lattice;
  g::WallReport rep;
  const ParticleSet ps = g::generate_walls(spheric_surfaces(), specs, spheric_options(), rep);
  std::vector<Vec3> pos;
  std::vector<double> vol;
  append_set(pos, vol, ps);
  append_set(pos, vol, spheric_fluid());
  const auto pts = spheric_region_points(1250);
  for (int r = 0; r < kRegions; ++r) {
    ASSERT_GE(pts[r].size(), 1250u) << kRegionNames[r];
    check_completeness(pos, vol, pts[r], kDr, 0, kRegionNames[r], true, 0.97, 1.03, true, true);
  }
}
