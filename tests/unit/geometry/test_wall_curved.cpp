// Walls on a curved surface (the Poisson-disk path of sph-wall): normals, layers, volumes on a
// sphere with the fluid outside (an obstacle) and inside (a vessel).
#include "sphworks/geometry/primitives.hpp"
#include "sphworks/geometry/wall_sampling.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace sphworks;
using namespace sphworks::geometry;

namespace {

struct Case {
  ParticleSet p;
  WallReport report;
};

Case sphere_walls(io::FluidSide side, double R, double dr, int layers) {
  io::SurfaceSet s;
  s.dr = dr;
  io::SurfaceBody b;
  b.name = "ball";
  b.fluid_side = side;
  b.mesh = icosphere_mesh(Vec3::Zero(), R, 5);  // 20,480 facets, outward
  if (side == io::FluidSide::Inside) flip_winding(b.mesh);  // normals into the water inside
  s.bodies.push_back(b);
  WallBodySpec spec;
  spec.name = "ball";
  spec.side = side;
  spec.layers = layers;
  spec.layer_spacing = dr;
  WallOptions o;
  o.dr = dr;
  Case c;
  c.p = generate_walls(s, {spec}, o, c.report);
  return c;
}

}  // namespace

TEST(WallCurved, SphereWithFluidOutside) {
  const double R = 0.5, dr = 0.05;  // 20 dr across
  const auto c = sphere_walls(io::FluidSide::Outside, R, dr, 3);
  ASSERT_EQ(c.report.bodies.size(), 1u);
  EXPECT_GT(c.report.bodies[0].curved_regions, 0u);
  std::size_t walls = 0;
  double area = 0;
  for (std::size_t i = 0; i < c.p.size(); ++i) {
    const Vec3& x = c.p.position[i];
    EXPECT_NEAR(c.p.normal[i].norm(), 1.0, 1e-12);
    // Into the fluid: outwards, nearly radial on a fine sphere.
    EXPECT_GT(c.p.normal[i].dot(x.normalized()), 0.98) << i;
    if (c.p.kind[i] == Kind::Wall) {
      ++walls;
      EXPECT_NEAR(x.norm(), R, 2e-3) << i;  // on the (faceted) surface
      area += c.p.volume[i];
    } else {
      EXPECT_LT(x.norm(), R - 0.5 * dr) << i;  // behind the wall, inside the ball
      EXPECT_GE(c.p.parent[i], 0);
    }
  }
  // Poisson-disk at radius 0.85 dr leaves about one particle per 1.1-1.2 dr^2 of surface
  // (1,091 here against 1,257 dr^2); the particles' volumes add up to area x layer fraction.
  const double sphere_area = 4 * M_PI * R * R;
  EXPECT_GT(walls, 0.7 * sphere_area / (dr * dr));
  EXPECT_LT(walls, 1.3 * sphere_area / (dr * dr));
  const auto f = layer_fractions(WallVolumeRule::EndCorrected, dr, dr, 3);
  EXPECT_NEAR(area, sphere_area * dr * f.wall, 0.02 * sphere_area * dr * f.wall);
}

TEST(WallCurved, SphereWithFluidInside) {
  const double R = 0.5, dr = 0.05;
  const auto c = sphere_walls(io::FluidSide::Inside, R, dr, 2);
  std::size_t fict = 0;
  for (std::size_t i = 0; i < c.p.size(); ++i) {
    const Vec3& x = c.p.position[i];
    EXPECT_GT(-c.p.normal[i].dot(x.normalized()), 0.98) << i;  // inwards, into the water
    if (c.p.kind[i] == Kind::Fictitious) {
      ++fict;
      EXPECT_GT(x.norm(), R + 0.5 * dr) << i;  // behind the vessel's wall, outside it
    }
  }
  EXPECT_GT(fict, 0u);
}
