// The jet: lip, frame, and the acceptance test, a synthetic ballistic particle cloud made here
// (known launch speed and angle, flat terrain): landing point and throw distance within 1 dr of
// the ballistic answer; runoff meeting a bank and splash falling back are no landing.
#include "sphworks/core/error.hpp"
#include "sphworks/geometry/convex_hull.hpp"
#include "sphworks/post/jet.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

using namespace sphworks;

namespace {

constexpr double kG = 9.81;

// Flat terrain z = 0 over [x0, x1] x [y0, y1], wound with its normal up.
TriangleMesh flat(double x0, double x1, double y0, double y1) {
  TriangleMesh m;
  m.vertices = {{x0, y0, 0}, {x1, y0, 0}, {x1, y1, 0}, {x0, y1, 0}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  return m;
}

struct Cloud {
  ParticleSet ps;
  double x_land = 0;  // where the centre parabola meets z = 0
};

// A steady jet: from a lip at (0, 0, z0), particles launched at speed V and angle theta above
// the horizontal (+x), each with a 3 x 3 cross-section offset (lateral y and vertical z, spacing
// dr) and the same velocity, at launch times every dt; particles past their landing time have
// landed and run on along the terrain (z = dr/2, horizontal velocity). Two wall particles of the
// terrain (body 0): one under the landing point (p = 5000), one downstream (p = 9000).
Cloud ballistic_cloud(double V, double theta, double z0, double dr) {
  Cloud c;
  const double vx = V * std::cos(theta), vz = V * std::sin(theta);
  c.x_land = vx * (vz + std::sqrt(vz * vz + 2 * kG * z0)) / kG;
  auto add = [&](const Vec3& x, const Vec3& u, Kind k, double p) {
    const std::size_t n = c.ps.size();
    c.ps.resize(n + 1);
    c.ps.id[n] = n;
    c.ps.kind[n] = k;
    c.ps.position[n] = x;
    c.ps.velocity[n] = u;
    c.ps.pressure[n] = p;
    c.ps.body[n] = k == Kind::Wall ? 0 : -1;
  };
  const double dt = 0.004;
  for (int a = -1; a <= 1; ++a)
    for (int b = -1; b <= 1; ++b) {
      const double y = a * dr, dz = b * dr;
      for (int k = 0; k < 400; ++k) {
        const double t = (k + 0.5) * dt;
        const Vec3 x(vx * t, y, z0 + dz + vz * t - 0.5 * kG * t * t);
        if (x.z() > 0) {
          add(x, Vec3(vx, 0, vz - kG * t), Kind::Fluid, 100.0 * k);
        } else {  // landed: a sheet running on downstream
          add(Vec3(x.x(), y, 0.5 * dr), Vec3(vx, 0, 0), Kind::Fluid, 0);
        }
      }
    }
  add(Vec3(c.x_land, 0, 0), Vec3::Zero(), Kind::Wall, 5000);
  add(Vec3(c.x_land + 0.8, 0, 0), Vec3::Zero(), Kind::Wall, 9000);
  c.ps.set_owned(c.ps.size());
  return c;
}

// The jet frame of a lip at (0, 0, z0) launching at theta, bins 2 dr, band 3 dr.
post::JetFrame frame_at(double theta, double z0, double dr) {
  return post::jet_frame(Vec3(0, 0, z0), Vec3(std::cos(theta), 0, std::sin(theta)),
                         Vec3(0, 0, -kG), 2 * dr, 3 * dr);
}

// The analysis of a cloud over the flat terrain all these tests use.
post::JetResult analyse_over_flat(const ParticleSet& ps, const post::JetFrame& f) {
  const post::Terrain terrain(flat(-1, 12, -2, 2));
  return post::analyse_jet(ps, f, terrain, 0, true);
}

}  // namespace

TEST(JetLip, LaunchPointAndFrame) {
  EXPECT_EQ(post::launch_point({{1, 2, 3}}), Vec3(1, 2, 3));
  // A polyline of two segments, lengths 2 and 2: the mid-length point is the joint.
  EXPECT_LT((post::launch_point({{0, 0, 0}, {2, 0, 0}, {2, 2, 0}}) - Vec3(2, 0, 0)).norm(), 1e-15);
  EXPECT_LT((post::launch_point({{0, 0, 0}, {1, 0, 0}, {1, 3, 0}}) - Vec3(1, 1, 0)).norm(), 1e-15);
  const auto f = post::jet_frame(Vec3::Zero(), Vec3(3, 4, 12), Vec3(0, 0, -9.81), 0.1, 0.2);
  EXPECT_LT((f.axis - Vec3(0.6, 0.8, 0)).norm(), 1e-15);
  EXPECT_EQ(f.up, Vec3(0, 0, 1));
  EXPECT_THROW(post::jet_frame(Vec3::Zero(), Vec3(0, 0, -1), Vec3(0, 0, -9.81), 0.1, 0.2),
               InputError);
  EXPECT_THROW(post::jet_frame(Vec3::Zero(), Vec3(1, 0, 0), Vec3::Zero(), 0.1, 0.2), InputError);
}

TEST(ConvexHull2d, IndicesCounterClockwiseInteriorDropped) {
  const std::vector<Eigen::Vector2d> p{{0, 0}, {1, 0}, {0.5, 0.2}, {1, 1}, {0, 1}, {0.5, 0}};
  const auto h = geometry::convex_hull_2d(p);
  ASSERT_EQ(h.size(), 4u);  // (0.5, 0) lies on an edge, (0.5, 0.2) inside
  double area = 0;
  for (std::size_t k = 0; k < h.size(); ++k) {
    const auto& a = p[h[k]];
    const auto& b = p[h[(k + 1) % h.size()]];
    area += 0.5 * (a.x() * b.y() - b.x() * a.y());
  }
  EXPECT_NEAR(area, 1.0, 1e-15);  // positive: counter-clockwise
}

TEST(JetAcceptance, BallisticCloudLandsWhereTheParabolaMeetsTheTerrain) {
  const double dr = 0.05, V = 6.0, z0 = 2.0;
  for (const double theta_deg : {30.0, 0.0, -15.0}) {
    const double theta = theta_deg * std::numbers::pi / 180;
    const auto c = ballistic_cloud(V, theta, z0, dr);
    const auto r = analyse_over_flat(c.ps, frame_at(theta, z0, dr));
    const auto& L = r.landing;
    std::cerr << "theta " << theta_deg << " deg: ballistic landing x = " << c.x_land
              << " m; found " << L.point.transpose() << ", throw " << L.throw_distance
              << " m, " << L.count << " landing particles, footprint " << L.area << " m^2\n";
    ASSERT_GT(L.count, 9u);
    EXPECT_NEAR(L.point.x(), c.x_land, dr);
    EXPECT_NEAR(L.point.y(), 0.0, dr);
    EXPECT_NEAR(L.point.z(), 0.0, 1e-9);  // impact points lie on the terrain
    EXPECT_NEAR(L.throw_distance, c.x_land, dr);
    EXPECT_GE(L.footprint.size(), 3u);
    EXPECT_GT(L.area, 0.0);
    EXPECT_EQ(L.peak_wall_pressure, 5000.0);  // the downstream wall particle is outside
    EXPECT_GT(L.peak_fluid_pressure, 0.0);
    // Centreline: the bins follow the centre parabola; 3 particles wide (y offsets) and 3
    // thick, the vertical offsets seen normal to the path (cos of its inclination).
    ASSERT_GT(r.centreline.size(), 20u);
    const double vx = V * std::cos(theta), vz = V * std::sin(theta);
    for (std::size_t k = 1; k + 2 < r.centreline.size(); ++k) {  // end bins are partly filled
      const auto& b = r.centreline[k];
      const double t = b.centroid.x() / vx;
      EXPECT_NEAR(b.centroid.z(), z0 + vz * t - 0.5 * kG * t * t, 0.5 * dr) << b.s;
      EXPECT_NEAR(b.centroid.y(), 0.0, 1e-9);
      const double cos_path = vx / b.velocity.norm();
      EXPECT_NEAR(b.thickness, std::sqrt(8.0) * dr * cos_path, 0.25 * dr) << b.s;
      EXPECT_NEAR(b.width, std::sqrt(8.0) * dr, 0.25 * dr) << b.s;
      EXPECT_NEAR(b.velocity.x(), vx, 1e-9);
    }
  }
}

TEST(JetTakeoff, FirstBinGivesTheLaunchAndTheBallisticRangeItsLanding) {
  // The ballistic range: level launch U sqrt(2h/g); 45° to the launch level U^2/g; a jet that
  // never comes down that far has none.
  EXPECT_NEAR(post::ballistic_range(6, 0, 2, kG), 6 * std::sqrt(4 / kG), 1e-12);
  EXPECT_NEAR(post::ballistic_range(6, std::numbers::pi / 4, 0, kG), 36 / kG, 1e-12);
  EXPECT_TRUE(std::isnan(post::ballistic_range(6, std::numbers::pi / 6, -2, kG)));
  const double dr = 0.05, V = 6.0, z0 = 2.0;
  for (const double theta_deg : {30.0, 0.0, -15.0}) {
    const double theta = theta_deg * std::numbers::pi / 180;
    const auto c = ballistic_cloud(V, theta, z0, dr);
    const auto f = frame_at(theta, z0, dr);
    const auto r = analyse_over_flat(c.ps, f);
    const auto t = post::takeoff(r, f);
    // The first bin's particles left within the 2 dr past the lip: gravity has bent their path
    // by under 1° and slowed or sped them by under 0.1 m/s at these speeds.
    EXPECT_NEAR(t.speed, V, 0.1) << theta_deg;
    EXPECT_NEAR(t.angle, theta_deg, 1.0) << theta_deg;
    // The centroid sits mid-bin, a little along the path.
    EXPECT_NEAR(t.height, z0 + std::tan(theta) * r.centreline.front().centroid.x(), 0.1 * dr)
        << theta_deg;
    std::cerr << "theta " << theta_deg << " deg: take-off " << t.speed << " m/s at " << t.angle
              << " deg from z = " << t.height << " m; ballistic range "
              << post::ballistic_range(t.speed, theta, t.height - r.landing.point.z(), kG)
              << " m, throw " << r.landing.throw_distance << " m\n";
    // From the take-off measured so, the ballistic range is where the cloud lands.
    EXPECT_NEAR(post::ballistic_range(t.speed, theta, t.height - r.landing.point.z(), kG),
                r.landing.throw_distance, 2 * dr)
        << theta_deg;
  }
  // Splash thrown back under the jet as far as the lip (fast enough to carry the lip's energy
  // head) is not the jet: the take-off is the clean cloud's.
  {
    auto c = ballistic_cloud(V, 0.5, z0, dr);
    const auto f = frame_at(0.5, z0, dr);
    const auto clean = post::takeoff(analyse_over_flat(c.ps, f), f);
    const std::size_t n = c.ps.size();
    c.ps.resize(n + 5);
    for (std::size_t k = n; k < n + 5; ++k) {
      c.ps.id[k] = k;
      c.ps.kind[k] = Kind::Fluid;
      c.ps.body[k] = -1;
      c.ps.position[k] = Vec3(0.02 * static_cast<double>(k - n + 1), 0, z0 - 1);
      c.ps.velocity[k] = Vec3(-10, 0, 1);
    }
    c.ps.set_owned(c.ps.size());
    const auto splashed = post::takeoff(analyse_over_flat(c.ps, f), f);
    EXPECT_DOUBLE_EQ(splashed.speed, clean.speed);
    EXPECT_DOUBLE_EQ(splashed.angle, clean.angle);
  }
  // No bin at the lip (nothing airborne within 2 dr of it): no take-off.
  post::JetResult far;
  far.centreline.push_back({});
  far.centreline.back().s = 1.0;
  const auto f = post::jet_frame(Vec3::Zero(), Vec3::UnitX(), Vec3(0, 0, -kG), 0.1, 0.15);
  EXPECT_TRUE(std::isnan(post::takeoff(far, f).speed));
}

TEST(JetAcceptance, NoLandingWithoutTerrainBelow) {
  const double dr = 0.05;
  auto c = ballistic_cloud(6.0, 0.3, 2.0, dr);
  // A terrain far below: every particle is airborne, nothing lands.
  TriangleMesh low = flat(-1, 12, -2, 2);
  for (auto& v : low.vertices) v.z() = -50;
  const auto f = post::jet_frame(Vec3(0, 0, 2), Vec3(1, 0, 0), Vec3(0, 0, -kG), 2 * dr, 3 * dr);
  const auto r = post::analyse_jet(c.ps, f, post::Terrain(low), 0, true);
  EXPECT_EQ(r.landing.count, 0u);
  EXPECT_TRUE(std::isnan(r.landing.throw_distance));
  EXPECT_GT(r.centreline.size(), 20u);
}

// Water that has landed and runs on meets a bank (a valley's bend): it moves into the terrain
// but level, so it is not a landing; only the falling jet is (the landing point stays on the
// parabola's, within 1 dr). Before the falling criterion these particles pulled it downstream.
TEST(JetAcceptance, RunoffMeetingABankIsNoLanding) {
  const double dr = 0.05, V = 6.0, z0 = 2.0;
  auto c = ballistic_cloud(V, 0.0, z0, dr);
  const double xb = c.x_land + 1.5;  // the foot of a 45° bank
  TriangleMesh m;
  m.vertices = {{-1, -2, 0}, {xb, -2, 0}, {xb, 2, 0}, {-1, 2, 0}, {xb + 3, -2, 3}, {xb + 3, 2, 3}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}, {1, 4, 5}, {1, 5, 2}};
  std::size_t bank = 0;
  for (int a = -1; a <= 1; ++a)
    for (int k = 0; k < 20; ++k) {  // runoff climbing onto the bank, level, a spacing above it
      const double x = xb + (k + 0.5) * dr;
      const std::size_t n = c.ps.size();
      c.ps.resize(n + 1);
      c.ps.id[n] = n;
      c.ps.kind[n] = Kind::Fluid;
      c.ps.position[n] = Vec3(x, a * dr, (x - xb) + dr * std::sqrt(2.0));
      c.ps.velocity[n] = Vec3(V, 0, 0);
      c.ps.body[n] = -1;
      ++bank;
    }
  c.ps.set_owned(c.ps.size());
  const auto f = post::jet_frame(Vec3(0, 0, z0), Vec3(1, 0, 0), Vec3(0, 0, -kG), 2 * dr, 3 * dr);
  const auto r = post::analyse_jet(c.ps, f, post::Terrain(m), 0, true);
  ASSERT_GT(r.landing.count, 9u);
  EXPECT_NEAR(r.landing.throw_distance, c.x_land, dr) << bank << " runoff particles at the bank";
}

// Water thrown up where the jet lands falls back further downstream, into the terrain and
// falling like the jet, but with little of its energy: z + |u|^2 / 2g below the lip's
// elevation, while the jet keeps the lip's z + U^2 / 2g. It is no landing; the landing point
// stays on the parabola's.
TEST(JetAcceptance, SplashFallingBackIsNoLanding) {
  const double dr = 0.05, V = 6.0, z0 = 2.0, theta = 30 * std::numbers::pi / 180;
  auto c = ballistic_cloud(V, theta, z0, dr);
  std::size_t splash = 0;
  for (int a = -1; a <= 1; ++a)
    for (int k = 0; k < 30; ++k) {  // 2-3.5 m past the landing, 1 dr up, falling at 3.6 m/s
      const std::size_t n = c.ps.size();
      c.ps.resize(n + 1);
      c.ps.id[n] = n;
      c.ps.kind[n] = Kind::Fluid;
      c.ps.position[n] = Vec3(c.x_land + 2 + k * dr, a * dr, dr);
      c.ps.velocity[n] = Vec3(2, 0, -3);
      c.ps.body[n] = -1;
      ++splash;
    }
  c.ps.set_owned(c.ps.size());
  const double splash_head = dr + 13.0 / (2 * kG);
  ASSERT_LT(splash_head, z0);  // the case the criterion is for
  const auto f = post::jet_frame(Vec3(0, 0, z0), Vec3(std::cos(theta), 0, std::sin(theta)),
                                 Vec3(0, 0, -kG), 2 * dr, 3 * dr);
  const auto r = post::analyse_jet(c.ps, f, post::Terrain(flat(-1, 12, -2, 2)), 0, true);
  ASSERT_GT(r.landing.count, 9u);
  EXPECT_NEAR(r.landing.throw_distance, c.x_land, dr) << splash << " splash particles";
}

// A pool of spent water (at rest) 0.3 m deep over the terrain around the landing: the jet meets
// the pool's surface, where the parabola reaches z = 0.3 m, not the terrain under it (the jet's
// particles below the surface have given their energy to the pool and are part of it).
TEST(JetAcceptance, JetLandsOnThePoolNotTheTerrainUnderIt) {
  const double dr = 0.05, V = 6.0, z0 = 2.0, theta = 30 * std::numbers::pi / 180, depth = 0.3;
  auto c = ballistic_cloud(V, theta, z0, dr);
  for (std::size_t i = 0; i < c.ps.size(); ++i)  // jet below the surface: stopped in the pool
    if (c.ps.kind[i] == Kind::Fluid && c.ps.position[i].z() < depth)
      c.ps.velocity[i] = Vec3::Zero();
  for (int a = -6; a < 6; ++a)      // the pool: 0.3 m (6 layers) over x = 3-8 m, y = -0.3-0.3 m
    for (int k = 0; k < 100; ++k)
      for (int l = 0; l < 6; ++l) {
        const std::size_t n = c.ps.size();
        c.ps.resize(n + 1);
        c.ps.id[n] = n;
        c.ps.kind[n] = Kind::Fluid;
        c.ps.position[n] = Vec3(3 + (k + 0.5) * dr, (a + 0.5) * dr, (l + 0.5) * dr);
        c.ps.velocity[n] = Vec3::Zero();
        c.ps.body[n] = -1;
      }
  c.ps.set_owned(c.ps.size());
  const double vx = V * std::cos(theta), vz = V * std::sin(theta);
  const double x_pool = vx * (vz + std::sqrt(vz * vz + 2 * kG * (z0 - depth))) / kG;
  auto f = post::jet_frame(Vec3(0, 0, z0), Vec3(std::cos(theta), 0, std::sin(theta)),
                           Vec3(0, 0, -kG), 2 * dr, 3 * dr);
  f.particle_volume = dr * dr * dr;
  const auto r = post::analyse_jet(c.ps, f, post::Terrain(flat(-1, 12, -2, 2)), 0, true);
  ASSERT_GT(r.landing.count, 9u);
  EXPECT_NEAR(r.landing.throw_distance, x_pool, dr) << "the terrain's landing: " << c.x_land;
  EXPECT_NEAR(r.landing.point.z(), depth, dr);
  for (const auto& b : r.centreline) EXPECT_GT(b.centroid.z(), depth) << b.s;  // not the pool
}
