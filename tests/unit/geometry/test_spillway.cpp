// The parametric spillway (issue 9; docs/spillway.md): its profile against hand geometry, its
// OpenCASCADE solid closed with the volume of the profile and the side walls, the STEP and STL
// exports readable again, the landmarks in the case's frame, the refusals.
#include "sphworks/core/error.hpp"
#include "sphworks/geometry/mesh_import.hpp"
#include "sphworks/geometry/mesh_repair.hpp"
#include "sphworks/geometry/spillway.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace fs = std::filesystem;
using namespace sphworks;
using namespace sphworks::geometry;

namespace {

constexpr double kPi = 3.14159265358979323846;
double rad(double d) { return d * kPi / 180; }

SpillwayShape shipped() {  // cases/spillway's shape, dr = 0.5 m
  SpillwayShape s;
  s.reservoir_length = 12;
  s.crest_height = 4;
  s.crest_length = 3;
  s.chute_slope = 35;
  s.chute_length = 12;
  s.bucket_radius = 5;
  s.lip_angle = 30;
  s.width = 6;
  s.wall_height = 3;
  s.wall_thickness = 2;
  s.base = -6;
  return s;
}

// The profile's area: the polygon with the bucket's arc sampled finely (shoelace).
double profile_area(const SpillwayShape& s, const SpillwayProfile& p) {
  std::vector<std::array<double, 2>> v = {{-s.reservoir_length, s.base}, {-s.reservoir_length, 0},
                                          {0, 0}, {0, p.crest_z}, {p.crest_x1, p.crest_z}};
  const double a0 = std::atan2(p.bucket_start_z - p.centre_z, p.bucket_start_x - p.centre_x);
  const double a1 = std::atan2(p.lip_z - p.centre_z, p.lip_x - p.centre_x);
  for (int k = 0; k <= 2000; ++k) {
    const double a = a0 + (a1 - a0) * k / 2000.0;
    v.push_back({p.centre_x + s.bucket_radius * std::cos(a), p.centre_z + s.bucket_radius * std::sin(a)});
  }
  v.push_back({p.lip_x, s.base});
  double twice = 0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const auto& a = v[i];
    const auto& b = v[(i + 1) % v.size()];
    twice += a[0] * b[1] - b[0] * a[1];
  }
  return 0.5 * std::abs(twice);
}

}  // namespace

TEST(Spillway, ProfileFollowsTheChuteTheBucketAndTheLip) {
  const auto s = shipped();
  const auto p = spillway_profile(s, "geometry.spillway");
  EXPECT_NEAR(p.bucket_start_x, 3 + 12 * std::cos(rad(35)), 1e-12);
  EXPECT_NEAR(p.bucket_start_z, 4 - 12 * std::sin(rad(35)), 1e-12);
  // The centre is R from the chute's end and from the lip, and the lip's tangent is 30° up.
  EXPECT_NEAR(std::hypot(p.bucket_start_x - p.centre_x, p.bucket_start_z - p.centre_z), 5, 1e-12);
  EXPECT_NEAR(std::hypot(p.lip_x - p.centre_x, p.lip_z - p.centre_z), 5, 1e-12);
  EXPECT_NEAR(std::atan2(p.lip_x - p.centre_x, p.centre_z - p.lip_z), rad(30), 1e-12);
  EXPECT_NEAR(p.lowest_z, p.centre_z - 5, 1e-12);
  EXPECT_NEAR(p.lip_x, 18.2, 0.05);  // the landmarks the case's comments give
  EXPECT_NEAR(p.lip_z, -3.11, 0.01);
}

TEST(Spillway, SolidIsClosedWithTheVolumeOfProfileAndWallsAndExportsStepAndStl) {
  const auto s = shipped();
  const auto p = spillway_profile(s, "geometry.spillway");
  const fs::path stem = test::scratch_dir() / "geometry" / "spillway";
  TriangleMesh m = spillway_mesh(s, 0.25, "geometry.spillway", stem);
  RepairOptions opt;
  prepare_closed_mesh(m, opt, "spillway");
  const double walls = 2 * s.wall_thickness * (p.lip_x + s.reservoir_length) *
                       (p.crest_z + s.wall_height - s.base);
  const double expected = profile_area(s, p) * s.width + walls;
  EXPECT_NEAR(mesh_volume(m), expected, 0.003 * expected);
  ASSERT_TRUE(fs::exists(stem.string() + ".step"));
  ASSERT_TRUE(fs::exists(stem.string() + ".stl"));
  // Both read back through the importers a user would use, with the same volume.
  for (const char* ext : {".stl", ".step"}) {
    ImportOptions io_opt;
    io_opt.cad_mesh_size = 0.5;
    TriangleMesh back = read_mesh(stem.string() + ext, io_opt);
    prepare_closed_mesh(back, opt, ext);
    EXPECT_NEAR(mesh_volume(back), expected, 0.005 * expected) << ext;
  }
}

TEST(Spillway, RefusesImpossibleShapesNamingTheKey) {
  auto s = shipped();
  s.base = -3;  // above the bucket's bottom
  try {
    spillway_profile(s, "geometry.spillway");
    FAIL() << "accepted a base above the bucket";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("geometry.spillway.base"), std::string::npos) << e.what();
  }
  s = shipped();
  s.lip_angle = 75;
  EXPECT_THROW(spillway_profile(s, "geometry.spillway"), InputError);
  s = shipped();
  s.bucket_radius = 0;
  EXPECT_THROW(spillway_profile(s, "geometry.spillway"), InputError);
}

TEST(Spillway, LandmarksOfTheShippedCaseAreInItsFrame) {
  const auto c = io::CaseConfig::load(test::source_dir() / "cases/spillway/case.toml", "ci");
  const auto m = spillway_landmarks(c, "spillway");
  ASSERT_EQ(m.lip.size(), 2u);
  EXPECT_NEAR(m.lip[0].x(), 912002.0, 0.05);
  EXPECT_NEAR(m.lip[0].y(), 6385017.0, 1e-9);
  EXPECT_NEAR(m.lip[1].y(), 6385023.0, 1e-9);
  EXPECT_NEAR(m.lip[0].z(), 487.99, 0.01);
  EXPECT_NEAR(m.launch.x(), std::cos(rad(30)), 1e-12);
  EXPECT_NEAR(m.launch.z(), std::sin(rad(30)), 1e-12);
  const auto steeper = spillway_landmarks(
      io::CaseConfig::load(test::source_dir() / "cases/spillway/case.toml", "ci",
                           {"geometry.spillway.lip_angle=40"}),
      "spillway");
  EXPECT_GT(steeper.lip[0].x(), m.lip[0].x());  // the arc goes on further
  EXPECT_GT(steeper.lip[0].z(), m.lip[0].z());
}

// The bucket's pressure probe of every shipped variant sits on the bottom of that variant's
// bucket (the flood's 20 m bucket moves it: the default position is inside its solid), and the
// flood's lips are where its case comment says.
TEST(Spillway, EveryVariantsBucketProbeIsOnItsBucketsBottom) {
  const fs::path file = test::source_dir() / "cases/spillway/case.toml";
  for (const char* v : {"ci", "coarse", "flood", "paper", "model"}) {
    const auto c = io::CaseConfig::load(file, v);
    const auto m = spillway_landmarks(c, "spillway");
    const Vec3 probe = c.vec3("probes.bucket.position");
    EXPECT_NEAR(probe.x(), m.bucket_bottom.x(), 0.05 * c.real("lattice.dr")) << v;
    EXPECT_NEAR(probe.z(), m.bucket_bottom.z(), 0.05 * c.real("lattice.dr")) << v;
    EXPECT_NEAR(probe.y(), 0.5 * (m.lip[0].y() + m.lip[1].y()), 1e-9) << v;
  }
  const struct {
    const char* angle;
    double x, z;
  } lips[] = {{"20", 912006.75, 491.54}, {"30", 912009.9, 493.0}, {"40", 912012.8, 495.0}};
  for (const auto& l : lips) {
    const auto flood = spillway_landmarks(
        io::CaseConfig::load(file, "flood", {std::string("geometry.spillway.lip_angle=") + l.angle}),
        "spillway");
    EXPECT_NEAR(flood.lip[0].x(), l.x, 0.06) << l.angle;
    EXPECT_NEAR(flood.lip[0].z(), l.z, 0.06) << l.angle;
  }
}
