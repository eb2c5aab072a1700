#include "sim/env/safety_filter.hpp"

#include <gtest/gtest.h>

#include <numbers>

namespace rlnav {
namespace {

// An 8 x 8 room of 0.25 m cells: a wall all round, free inside [0.25, 1.75]^2.
GridMap box_room() {
  GridMap m;
  m.width = m.height = 8;
  m.resolution = 0.25;
  m.cells.assign(64, Cell::Free);
  for (int i = 0; i < 8; ++i)
    for (CellXY c : {CellXY{i, 0}, CellXY{i, 7}, CellXY{0, i}, CellXY{7, i}})
      m.cells[static_cast<std::size_t>(m.index(c))] = Cell::Occupied;
  return m;
}

SafetyConfig cfg() {
  SafetyConfig c;
  c.radius_m = 0.12;
  c.margin_m = 0.02;
  return c;
}

}  // namespace

TEST(SafetyFilter, ArcsIntoAWallAreUnsafeAndArcsAwayAreSafe) {
  const GridMap m = box_room();
  const SafetyFilter f(m, cfg(), DiffDriveLimits{});
  // 0.25 m from the east wall's face (x = 1.75), facing it at 0.2 m/s: 0.4 s covers 0.08 m.
  const PlanarPose p{1.5, 1.0, 0.0};
  EXPECT_TRUE(f.safe(p, 0.0, 0.0, 0.2, 0.0));   // 0.25 - 0.08 > 0.14
  const PlanarPose q{1.56, 1.0, 0.0};
  EXPECT_FALSE(f.safe(q, 0.2, 0.0, 0.2, 0.0));  // 0.19 - 0.08 < 0.14
  EXPECT_TRUE(f.safe(q, 0.2, 0.0, 0.0, 0.0));   // braking: 0.02 m
  const PlanarPose back{1.56, 1.0, std::numbers::pi};
  EXPECT_TRUE(f.safe(back, 0.0, 0.0, 0.2, 0.0));
  EXPECT_TRUE(f.safe(q, 0.0, 0.0, 0.0, 2.0));  // turning in place never moves the footprint circle
}

// Latency compensation: under a delay the wheels still drive the commands already sent, so each
// arc starts where they leave the robot.
TEST(SafetyFilter, ArcsStartWhereThePendingCommandsLeaveTheRobot) {
  const GridMap m = box_room();
  SafetyFilter f(m, cfg(), DiffDriveLimits{});
  // 0.19 m from the east wall at 0.2 m/s: braking now stops 0.02 m on, clear of the 0.14 m needed.
  const PlanarPose q{1.56, 1.0, 0.0};
  EXPECT_TRUE(f.safe(q, 0.2, 0.0, 0.0, 0.0));
  // With 0.2 s of full speed still to come (two periods of a 0.1 s delay chain), it cannot.
  f.set_pending({{0.2, 0.0, 0.1}, {0.2, 0.0, 0.1}});
  EXPECT_FALSE(f.safe(q, 0.2, 0.0, 0.0, 0.0));
  EXPECT_LT(f.score(q, 0.2, 0.0, 0.0, 0.0), 0.0);
  // The same 0.2 s of braking already sent: the robot stops sooner, and may even creep on.
  f.set_pending({{0.0, 0.0, 0.1}, {0.0, 0.0, 0.1}});
  EXPECT_TRUE(f.safe(q, 0.2, 0.0, 0.0, 0.0));
  // A pending turn away from the wall (at rest): a forward arc unsafe from here becomes safe.
  const PlanarPose r{1.6, 1.0, 0.0};
  f.set_pending({});
  EXPECT_FALSE(f.safe(r, 0.0, 0.0, 0.2, 0.0));
  f.set_pending({{0.0, 2.84, 0.6}});
  EXPECT_TRUE(f.safe(r, 0.0, 0.0, 0.2, 0.0));
  // Nothing pending, or pending for no time, is the plain filter.
  f.set_pending({{0.2, 0.0, 0.0}});
  EXPECT_FALSE(f.safe(r, 0.0, 0.0, 0.2, 0.0));
  EXPECT_EQ(f.score(q, 0.2, 0.0, 0.0, 0.0), [&] {
    SafetyFilter plain(m, cfg(), DiffDriveLimits{});
    return plain.score(q, 0.2, 0.0, 0.0, 0.0);
  }());
}

TEST(SafetyFilter, SeenObstaclePointsAreAvoidedWithTheirPossibleMotion) {
  const GridMap m = box_room();
  SafetyFilter f(m, cfg(), DiffDriveLimits{});
  const PlanarPose p{0.8, 1.0, 0.0};
  EXPECT_TRUE(f.safe(p, 0.0, 0.0, 0.2, 0.0));
  // 0.2 m ahead: the arc drives 0.066 m (accelerating from rest), and the point may come 0.044 m
  // closer: under radius + margin (0.14 m).
  f.set_points({}, {1.0, 1.0});
  EXPECT_FALSE(f.safe(p, 0.0, 0.0, 0.2, 0.0));
  EXPECT_TRUE(f.safe(p, 0.0, 0.0, 0.0, 0.0));
  f.set_points({1.0, 1.0});  // the same point on a wall does not move: 0.134 m left, still unsafe
  EXPECT_FALSE(f.safe(p, 0.0, 0.0, 0.2, 0.0));
  f.set_points({1.04, 1.0});  // 0.17 m left: safe as still, not when it may come 0.044 m closer
  EXPECT_TRUE(f.safe(p, 0.0, 0.0, 0.2, 0.0));
  f.set_points({}, {1.04, 1.0});
  EXPECT_FALSE(f.safe(p, 0.0, 0.0, 0.2, 0.0));
}

TEST(SafetyFilter, TurningInPlaceSweepsTheFootprintsCorners) {
  const GridMap m = box_room();
  SafetyConfig c = cfg();
  c.x_min = -0.10, c.x_max = 0.04, c.y_min = -0.07, c.y_max = 0.07;  // a Burger-like chassis
  SafetyFilter f(m, c, DiffDriveLimits{});
  const PlanarPose p{0.9, 1.0, 0.0};
  f.set_points({0.97, 1.0});  // 0.03 m ahead of the front face: clear
  EXPECT_TRUE(f.safe(p, 0.0, 0.0, 0.0, 0.0));
  // A quarter turn brings the chassis' long side, 0.07 m out, over a point 0.07 m ahead of the centre.
  EXPECT_FALSE(f.safe(p, 0.0, 0.0, 0.0, 2.0));
  EXPECT_NEAR(f.point_distance(p.x, p.y, p.yaw), 0.03, 1e-12);
}

TEST(SafetyFilter, InsideTheMarginOnlyArcsThatGetNoCloserAreSafe) {
  const GridMap m = box_room();
  const SafetyFilter f(m, cfg(), DiffDriveLimits{});
  const PlanarPose p{1.63, 1.0, 0.0};  // 0.12 m from the face: inside radius + margin
  EXPECT_FALSE(f.safe(p, 0.0, 0.0, 0.1, 0.0));
  EXPECT_TRUE(f.safe(PlanarPose{1.63, 1.0, std::numbers::pi}, 0.0, 0.0, 0.1, 0.0));
  EXPECT_NEAR(f.wall_distance(1.63, 1.0, 1.0), 0.12, 1e-12);
}

}  // namespace rlnav
