// The wall constraint of both schemes (libs/solver/src/step_guards.hpp, docs/wcsph.md "The wall
// constraint"): a fluid particle behind a wall particle's plane, within the tile sideways, is
// put back 0.1 dr in front of it and loses its velocity into the wall; farther sideways it is
// left alone (beside a convex edge).
#include "step_guards.hpp"

#include <gtest/gtest.h>

#include <vector>

using namespace sphworks;
using solver::detail::constrain_to_walls;
using solver::detail::kNoSlot;
using solver::detail::kWallGap;

namespace {

constexpr double kDr = 0.55 / 30;

struct Walls {
  std::vector<Vec3> position, normal;
  std::vector<std::uint8_t> flags;
  std::uint32_t add(const Vec3& x, const Vec3& n) {
    position.push_back(x);
    normal.push_back(n);
    flags.push_back(0);
    return static_cast<std::uint32_t>(position.size() - 1);
  }
};

}  // namespace

TEST(WallConstraint, ConcaveCornerHoldsAParticleOffBothFaces) {
  // The SPHERIC tank's x = 0 / y = 1 edge at the paper's spacing, as sph-wall lays it out: the
  // x = 0 face's last column 0.045 dr from the edge (it took the y = 1 face's corner particle
  // in the merge), the y = 1 face's first column 1.14 dr from it. A particle held 0.1 dr off
  // x = 0 is 1.04 dr sideways of the y = 1 column; it had slipped 0.45 dr behind y = 1 in the
  // ISPH dam break (docs/isph.md) and went on through the wall.
  Walls w;
  const std::uint32_t slots[3] = {w.add(Vec3(0, 1 - 0.045 * kDr, 0.28), Vec3(1, 0, 0)),
                                  w.add(Vec3(1.136 * kDr, 1, 0.28), Vec3(0, -1, 0)), kNoSlot};
  Vec3 x(0.00193, 1.00822, 0.2767), u(0.0009, 1.378, 0.527);
  EXPECT_TRUE(constrain_to_walls(slots, w.position.data(), w.normal.data(), w.flags.data(), kDr,
                                 x, u));
  EXPECT_LE(x.y(), 1 - kWallGap * kDr + 1e-12);
  EXPECT_GE(x.x(), kWallGap * kDr - 1e-12);
  EXPECT_LE(u.y(), 0.0);          // the velocity into the y = 1 wall is gone
  EXPECT_DOUBLE_EQ(u.z(), 0.527);  // along the walls it is kept
}

TEST(WallConstraint, ParticleBesideAConvexEdgeIsLeftAlone) {
  // A box's top face ends at its last column; a particle 1.3 dr beyond it sideways and half a
  // spacing below the top's plane is beside the box, not inside it.
  Walls w;
  const std::uint32_t slots[3] = {w.add(Vec3(0, 0, 0), Vec3(0, 0, 1)), kNoSlot, kNoSlot};
  const Vec3 x0(1.3 * kDr, 0.2 * kDr, -0.5 * kDr), u0(1, 0, -1);
  Vec3 x = x0, u = u0;
  EXPECT_FALSE(constrain_to_walls(slots, w.position.data(), w.normal.data(), w.flags.data(), kDr,
                                  x, u));
  EXPECT_EQ(x, x0);
  EXPECT_EQ(u, u0);
  // Within the tile it is lifted onto the plane.
  x = Vec3(1.1 * kDr, 0.2 * kDr, -0.5 * kDr);
  EXPECT_TRUE(constrain_to_walls(slots, w.position.data(), w.normal.data(), w.flags.data(), kDr,
                                 x, u));
  EXPECT_NEAR(x.z(), kWallGap * kDr, 1e-15);
}
