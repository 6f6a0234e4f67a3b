// Discharge through a section: polygon parsing, the section's cells, and the acceptance tests:
// a uniform flow made here (a lattice of fluid particles with velocity U) through a section
// inside it (Q = U·n A within 2 %) and through a section half out of the water.
#include "sphworks/core/error.hpp"
#include "sphworks/post/discharge.hpp"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

using namespace sphworks;
using sphworks::post::crossed_volume;

namespace {

// Cell-centred lattice filling [0, L]^3-like box lo..hi at spacing dr, velocity U, water.
ParticleSet uniform_flow(const Vec3& hi, double dr, const Vec3& U) {
  ParticleSet ps;
  const int nx = static_cast<int>(std::lround(hi.x() / dr)),
            ny = static_cast<int>(std::lround(hi.y() / dr)),
            nz = static_cast<int>(std::lround(hi.z() / dr));
  ps.resize(static_cast<std::size_t>(nx) * ny * nz);
  std::size_t n = 0;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i, ++n) {
        ps.id[n] = n;
        ps.kind[n] = Kind::Fluid;
        ps.position[n] = Vec3((i + 0.5) * dr, (j + 0.5) * dr, (k + 0.5) * dr);
        ps.velocity[n] = U;
        ps.density[n] = 1000;
        ps.mass[n] = 1000 * dr * dr * dr;
      }
  ps.set_owned(n);
  return ps;
}

}  // namespace

TEST(DischargeSections, ParsePointsAndRefusals) {
  const auto p = post::parse_points(" 1,2,3; 4.5, -6e-1 ,7;8,9,10;", "--polygon");
  ASSERT_EQ(p.size(), 3u);
  EXPECT_EQ(p[1], Vec3(4.5, -0.6, 7));
  EXPECT_THROW(post::parse_points("1,2,3; 4,5,6", "--polygon"), InputError);  // 2 points
  EXPECT_THROW(post::parse_points("1,2; 4,5,6; 7,8,9", "--polygon"), InputError);
  EXPECT_THROW(post::parse_points("1,2,x; 4,5,6; 7,8,9", "--polygon"), InputError);
  try {
    post::parse_points("1,2,3; 4,5,6; 7,8,9,1", "case.toml:4 post.section.a.polygon");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("case.toml:4"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("point 3"), std::string::npos) << e.what();
  }
}

TEST(DischargeSections, GridAreaNormalFromWindingExactArea) {
  // An L-shaped (non-convex) polygon in the plane x = 1, wound counter-clockwise seen from +x.
  const std::vector<Vec3> L{{1, 0, 0}, {1, 0.3, 0}, {1, 0.3, 0.1}, {1, 0.1, 0.1}, {1, 0.1, 0.25},
                            {1, 0, 0.25}};
  const auto g = post::section_grid(L, 0.013, "test");
  EXPECT_NEAR(g.normal.x(), 1.0, 1e-14);
  EXPECT_NEAR(g.area, 0.3 * 0.1 + 0.1 * 0.15, 1e-15);
  const double sum = std::accumulate(g.areas.begin(), g.areas.end(), 0.0);
  EXPECT_NEAR(sum, g.area, 1e-13);
  EXPECT_LE(g.spacing, 0.013);
  for (const Vec3& x : g.points) EXPECT_NEAR(x.x(), 1.0, 1e-14);
  // Reversed winding: reversed normal.
  std::vector<Vec3> R(L.rbegin(), L.rend());
  EXPECT_NEAR(post::section_grid(R, 0.013, "test").normal.x(), -1.0, 1e-14);
  // Not plane, no area.
  EXPECT_THROW(post::section_grid({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0.01}}, 0.1, "t"),
               InputError);
  EXPECT_THROW(post::section_grid({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}, 0.1, "t"), InputError);
}

TEST(DischargeAcceptance, UniformFlowThroughAnInnerSection) {
  const double dr = 0.02, h = 1.5 * dr;
  const Vec3 U(1.3, 0.4, -0.2);
  const auto ps = uniform_flow(Vec3(0.6, 0.5, 0.5), dr, U);
  // A rectangle in the plane x = 0.3 (not on a lattice plane: 0.3 = 15 dr is a cell face) and a
  // tilted triangle, both at least a support from the lattice's borders.
  const std::vector<Vec3> rect{{0.3, 0.1, 0.1}, {0.3, 0.4, 0.1}, {0.3, 0.4, 0.4}, {0.3, 0.1, 0.4}};
  const std::vector<Vec3> tri{{0.15, 0.12, 0.12}, {0.4, 0.3, 0.15}, {0.2, 0.35, 0.38}};
  for (const auto& poly : {rect, tri}) {
    const auto g = post::section_grid(poly, dr / 4, "test");
    for (const auto kernel : {sph::KernelName::Wendland, sph::KernelName::Quartic}) {
      const auto f = post::section_flux(g, ps, kernel, h);
      const double exact = U.dot(g.normal) * g.area;
      EXPECT_NEAR(f.q, exact, 0.02 * std::abs(exact));
      EXPECT_NEAR(f.wet_area, g.area, 1e-12);
      std::cerr << "inner section: Q = " << f.q << " m^3/s, U.n A = " << exact << "\n";
    }
  }
  // No fluid near the section: dry.
  const std::vector<Vec3> far{{3, 0, 0}, {3, 1, 0}, {3, 1, 1}};
  const auto f = post::section_flux(post::section_grid(far, dr / 4, "t"), ps,
                                    sph::KernelName::Wendland, h);
  EXPECT_EQ(f.q, 0.0);
  EXPECT_EQ(f.wet_area, 0.0);
}

TEST(DischargeAcceptance, SectionHalfOutOfTheWater) {
  // Water 0.4 m deep (20 layers: free surface at z = 0.4), flowing along +x at 2 m/s. The
  // section spans z = 0.207 .. 0.607 (off the lattice's planes): half of it is in the air.
  const double dr = 0.02, h = 1.5 * dr, depth = 0.4, width = 0.3;
  const Vec3 U(2.0, 0, 0);
  const auto ps = uniform_flow(Vec3(0.6, 0.5, depth), dr, U);
  const double z0 = 0.207, z1 = 0.607;
  const std::vector<Vec3> rect{{0.3, 0.1, z0}, {0.3, 0.1 + width, z0},
                               {0.3, 0.1 + width, z1}, {0.3, 0.1, z1}};
  const auto g = post::section_grid(rect, dr / 4, "test");
  const double exact = U.x() * width * (depth - z0);
  const auto f = post::section_flux(g, ps, sph::KernelName::Wendland, h);
  std::cerr << "half out of the water: Q = " << f.q << " m^3/s, exact " << exact
            << ", wet area " << f.wet_area << " of " << g.area << " m^2\n";
  EXPECT_NEAR(f.q, exact, 0.02 * exact);
  EXPECT_NEAR(f.wet_area, width * (depth - z0), 0.02 * width * (depth - z0));
  EXPECT_NEAR(f.mean_velocity(), 2.0, 1e-9);  // Shepard: the velocity up to the surface
}

// The particles' own flux: particles that crossed a 1 x 1 m square at x = 0 between two states,
// by id, signed by direction; paths that cut the plane outside the square, particles that did
// not cross, and particles without a previous position do not count.
TEST(DischargeAcceptance, CrossedVolumeCountsParticlesThroughThePolygon) {
  const PlanePolygon sq = PlanePolygon::from({Vec3(0, 0, 0), Vec3(0, 1, 0), Vec3(0, 1, 1),
                                              Vec3(0, 0, 1)});  // normal +x
  ASSERT_NEAR(sq.normal.x(), 1, 1e-15);
  std::unordered_map<std::uint64_t, Vec3> before{{1, Vec3(-0.1, 0.5, 0.5)},
                                                 {2, Vec3(-0.1, 0.2, 0.9)},
                                                 {3, Vec3(0.1, 0.5, 0.5)},   // goes back
                                                 {4, Vec3(-0.1, 1.5, 0.5)},  // outside
                                                 {5, Vec3(-0.3, 0.5, 0.5)},  // stays upstream
                                                 {6, Vec3(-0.1, 0.9, 0.5)}};
  ParticleSet now;
  now.resize(7);
  const std::vector<Vec3> x{Vec3(0.1, 0.5, 0.5), Vec3(0.05, 0.2, 0.9), Vec3(-0.1, 0.5, 0.5),
                            Vec3(0.1, 1.5, 0.5), Vec3(-0.1, 0.5, 0.5), Vec3(0.1, 1.3, 0.5),
                            Vec3(0.1, 0.5, 0.5)};
  for (std::size_t i = 0; i < 7; ++i) {
    now.id[i] = i + 1;  // id 7 is new: no previous position
    now.kind[i] = Kind::Fluid;
    now.position[i] = x[i];
    now.mass[i] = 2.0;
    now.density[i] = 1000;
  }
  // 1 and 2 cross forwards, 3 backwards; 6 cuts the plane at y = 1.1, outside the square.
  EXPECT_NEAR(crossed_volume(sq, before, now), (2 - 1) * 2.0 / 1000, 1e-15);
}
