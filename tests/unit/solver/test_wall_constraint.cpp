// The wall constraint shared by WCSPH and ISPH (libs/solver/src/step_guards.hpp): a fluid
// particle is kept kWallGap dr in front of a nearby wall particle's plane, within that
// particle's tile; in a concave edge the tile of one face reaches the other face.
#include "step_guards.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <vector>

using namespace sphworks;
using solver::detail::constrain_to_walls;
using solver::detail::kNoSlot;
using solver::detail::kWallGap;

namespace {

struct Walls {
  std::vector<Vec3> position, normal;
  std::vector<std::uint8_t> flags;
  std::array<std::uint32_t, solver::detail::kWallSlots> slots{kNoSlot, kNoSlot, kNoSlot};

  void add(const Vec3& x, const Vec3& n) {
    slots[position.size()] = static_cast<std::uint32_t>(position.size());
    position.push_back(x);
    normal.push_back(n.normalized());
    flags.push_back(0);
  }
  bool constrain(double dr, Vec3& x, Vec3& u) const {
    return constrain_to_walls(slots.data(), position.data(), normal.data(), flags.data(), dr, x, u);
  }
};

constexpr double kDr = 0.01833;

}  // namespace

TEST(WallConstraint, PushesAParticleBackInFrontOfAFace) {
  Walls w;
  w.add({0, 0, 0}, {0, 0, 1});  // a floor particle
  Vec3 x{0.3 * kDr, -0.4 * kDr, -0.2 * kDr}, u{0.5, 0, -2.0};
  EXPECT_TRUE(w.constrain(kDr, x, u));
  EXPECT_NEAR(x.z(), kWallGap * kDr, 1e-15);
  EXPECT_NEAR(x.x(), 0.3 * kDr, 1e-15);
  EXPECT_EQ(u.z(), 0.0);  // the velocity into the wall is removed, the rest kept
  EXPECT_EQ(u.x(), 0.5);
}

// The SPHERIC tank's x = 0 / y = 1 edge as sph-wall made it: the x = 0 face's particle took
// the edge, the y = 1 face's nearest particle is 1.14 dr from it. A particle hugging x = 0
// that crossed y = 1 lies 1.03 dr sideways of that particle: outside a one-spacing tile, and
// in front of the x = 0 face, so nothing pushed it back before (the leak of the long runs).
TEST(WallConstraint, ConcaveEdgeTileReachesTheOtherFace) {
  Walls w;
  w.add({0, 1.0 - 0.045 * kDr, 0}, {1, 0, 0});  // x = 0 face, at the edge
  w.add({1.14 * kDr, 1.0, 0}, {0, -1, 0});       // y = 1 face, its first column
  Vec3 x{0.11 * kDr, 1.0 + 0.3 * kDr, 0.2 * kDr}, u{0, 1.5, 0};
  EXPECT_TRUE(w.constrain(kDr, x, u));
  EXPECT_NEAR(x.y(), 1.0 - kWallGap * kDr, 1e-12);
  EXPECT_NEAR(x.x(), 0.11 * kDr, 1e-15);
  EXPECT_LE(u.y(), 0.0);
}

// The same edge with the particle farther along it than the tile (beside no y = 1 particle of
// its slots) is left alone: the extension reaches across the edge, not along it.
TEST(WallConstraint, ConcaveEdgeExtensionStaysWithinTheTileAlongTheEdge) {
  Walls w;
  w.add({0, 1.0 - 0.045 * kDr, 0}, {1, 0, 0});
  w.add({1.14 * kDr, 1.0, 0}, {0, -1, 0});
  Vec3 x{0.11 * kDr, 1.0 + 0.3 * kDr, 1.6 * kDr}, u{0, 1.5, 0};
  const Vec3 x0 = x;
  EXPECT_FALSE(w.constrain(kDr, x, u));
  EXPECT_EQ(x, x0);
}

// A convex edge (a box's top edge, the box below z = 0 and behind x = 0): a particle running
// down the side face just below the top lies behind the top face's plane, displaced from the
// top face's particle away from the side face. It must not be lifted onto the top.
TEST(WallConstraint, ConvexEdgeIsLeftAlone) {
  Walls w;
  w.add({-1.14 * kDr, 0, 0}, {0, 0, 1});  // top face
  w.add({0, 0, -1.14 * kDr}, {1, 0, 0});  // side face
  Vec3 x{0.3 * kDr, 0, -0.3 * kDr}, u{0, 0, -1.0};
  const Vec3 x0 = x;
  EXPECT_FALSE(w.constrain(kDr, x, u));
  EXPECT_EQ(x, x0);
  EXPECT_EQ(u.z(), -1.0);
}
