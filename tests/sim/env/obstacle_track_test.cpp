#include "sim/env/obstacle_track.hpp"

#include <gtest/gtest.h>

namespace rlnav {

TEST(ObstacleSchedule, PingPongAtHalfSpeedHasExactPeriod) {
  DynamicObstacleSpec o;
  o.speed_ratio = 0.5;
  o.waypoints = {{0, 0}, {4, 0}};
  o.loop = true;
  const ObstacleSchedule s({o});
  // Cycle 0 1 2 3 4 3 2 1 (8 cells) at half a cell per step: 16 steps.
  EXPECT_EQ(s.period(), 16);
  EXPECT_EQ(s.transient(), 0);
  const int expect_x[] = {0, 0, 1, 1, 2, 2, 3, 3, 4, 4, 3, 3, 2, 2, 1, 1};
  for (int t = 0; t < 40; ++t) EXPECT_EQ(s.cell(0, s.phase(t)).x, expect_x[t % 16]) << t;
}

TEST(ObstacleSchedule, NonLoopStopsAtLastWaypoint) {
  DynamicObstacleSpec o;
  o.speed_ratio = 1.0;
  o.waypoints = {{0, 0}, {3, 3}};
  o.loop = false;
  const ObstacleSchedule s({o});
  EXPECT_EQ(s.transient(), 3);
  EXPECT_EQ(s.period(), 1);
  EXPECT_EQ(s.cell(0, s.phase(2)), (CellXY{2, 2}));
  EXPECT_EQ(s.cell(0, s.phase(1000)), (CellXY{3, 3}));
}

TEST(ObstacleSchedule, TwoObstaclesCombinePeriods) {
  DynamicObstacleSpec a, b;
  a.speed_ratio = 1.0;
  a.waypoints = {{0, 0}, {1, 0}};  // period 2
  b.speed_ratio = 1.0;
  b.waypoints = {{0, 5}, {2, 5}};  // cycle 0 1 2 1: period 4
  const ObstacleSchedule s({a, b});
  EXPECT_EQ(s.period(), 4);
  EXPECT_EQ(s.num_phases(), 4);
  for (int t = 0; t < 12; ++t) {
    EXPECT_EQ(s.cell(0, s.phase(t)).x, t % 2);
    const int c[] = {0, 1, 2, 1};
    EXPECT_EQ(s.cell(1, s.phase(t)).x, c[t % 4]);
  }
}

TEST(ObstacleSchedule, NoObstacles) {
  const ObstacleSchedule s(std::vector<DynamicObstacleSpec>{});
  EXPECT_EQ(s.num_phases(), 1);
  EXPECT_EQ(s.phase(123), 0);
}

}  // namespace rlnav
