// RecentRate: the rate behind the solver's ETA follows the recent progress, not the mean since
// the start.
#include "sphworks/core/progress.hpp"

#include <gtest/gtest.h>

using sphworks::RecentRate;

TEST(RecentRate, UnknownBeforeTheFirstReport) {
  const RecentRate r;
  EXPECT_EQ(r.rate(), 0.0);
  EXPECT_EQ(r.eta(10.0), -1.0);
}

TEST(RecentRate, ConstantRateGivesTheExactEta) {
  RecentRate r(120.0);
  for (int k = 1; k <= 30; ++k) r.add(10.0 * k, 1.0 * k);  // 10 units per second
  EXPECT_NEAR(r.rate(), 10.0, 1e-12);
  EXPECT_NEAR(r.eta(50.0), 5.0, 1e-12);
}

TEST(RecentRate, FollowsASlowdownWithinAFewMemories) {
  // 10 units/s for 600 s, then 2 units/s (a shrinking time step, or a shared machine), a report
  // every 10 s: after five memories (600 s) the rate is within 3 % of 2 where the mean since
  // the start is 6 (an ETA three times too short).
  RecentRate r(120.0);
  double done = 0, wall = 0;
  for (int k = 0; k < 60; ++k) r.add(done += 100.0, wall += 10.0);
  EXPECT_NEAR(r.rate(), 10.0, 1e-9);
  for (int k = 0; k < 60; ++k) r.add(done += 20.0, wall += 10.0);
  EXPECT_NEAR(r.rate(), 2.0, 0.06);
  EXPECT_NEAR(done / wall, 6.0, 1e-12);
  EXPECT_NEAR(r.eta(100.0), 50.0, 1.5);
}

TEST(RecentRate, IgnoresAReportWithoutWallTime) {
  RecentRate r(60.0);
  r.add(5.0, 1.0);
  r.add(7.0, 1.0);  // same wall time: no rate from a zero span
  EXPECT_NEAR(r.rate(), 5.0, 1e-12);
}
