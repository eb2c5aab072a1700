#include "sim/physics/obstacle_path.hpp"

#include <gtest/gtest.h>

#include <cmath>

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

}  // namespace rlnav
