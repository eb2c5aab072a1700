#include "sim/physics/obstacle_path.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace rlnav {

static GridMap open_map() { return parse_ascii_map(std::string(10, '.') + "\n" + std::string(10, '.') + "\n", "t"); }

TEST(ObstaclePath, LoopsAtConstantSpeed) {
  GridMap m = open_map();
  m.resolution = 0.5;
  DynamicObstacleSpec s;
  s.waypoints = {{0, 0}, {4, 0}};  // 2 m out, 2 m back
  const ObstaclePath p(s, m, 0.5);
  EXPECT_DOUBLE_EQ(p.length(), 4.0);
  EXPECT_NEAR(p.at(0).x, 0.25, 1e-12);
  EXPECT_NEAR(p.at(2).x, 1.25, 1e-12);
  EXPECT_NEAR(p.at(2).yaw, 0.0, 1e-12);
  EXPECT_NEAR(p.at(6).x, 1.25, 1e-12);  // on the way back
  EXPECT_NEAR(std::abs(p.at(6).yaw), M_PI, 1e-12);
  EXPECT_NEAR(p.at(8).x, 0.25, 1e-9);
  EXPECT_NEAR(p.at(10).x, 1.25, 1e-9);
}

TEST(ObstaclePath, StopsAtTheLastWaypointWithoutLoop) {
  GridMap m = open_map();
  DynamicObstacleSpec s;
  s.waypoints = {{0, 0}, {3, 0}, {3, 1}};
  s.loop = false;
  const ObstaclePath p(s, m, 1.0);
  EXPECT_DOUBLE_EQ(p.length(), 4.0);
  EXPECT_NEAR(p.at(3.5).y, 1.0, 1e-12);
  EXPECT_NEAR(p.at(100).x, 3.5, 1e-12);
  EXPECT_NEAR(p.at(100).y, 1.5, 1e-12);
}

TEST(ObstaclePath, SingleWaypointStandsStill) {
  GridMap m = open_map();
  DynamicObstacleSpec s;
  s.waypoints = {{2, 1}};
  const ObstaclePath p(s, m, 1.0);
  EXPECT_NEAR(p.at(5).x, 2.5, 1e-12);
  EXPECT_NEAR(p.at(5).y, 1.5, 1e-12);
}

TEST(PlanarPose, AnglesWrapToPlusMinusPiAndMountsSeenFromAbove) {
  const double pi = std::numbers::pi;
  EXPECT_NEAR(wrap_angle(1.5 * pi), -0.5 * pi, 1e-12);
  EXPECT_NEAR(wrap_angle(-7.0), -7.0 + 2 * pi, 1e-12);
  EXPECT_EQ(wrap_angle(0.25), 0.25);
  const PlanarPose p = planar_from_3d(planar_to_3d({0.3, -0.2, 2.5}));
  EXPECT_NEAR(p.x, 0.3, 1e-12);
  EXPECT_NEAR(p.y, -0.2, 1e-12);
  EXPECT_NEAR(p.yaw, 2.5, 1e-12);
}

}  // namespace rlnav
