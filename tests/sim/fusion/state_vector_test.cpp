#include "sim/fusion/state_vector.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace rlnav {

TEST(StateVector, NamesMatchValuesAndParts) {
  StateVectorConfig c;
  const auto names = state_names(c, {"sonar_front", "sonar_left"});
  ASSERT_EQ(names.size(), 24u + 2 + 3 + 2 + 2);
  EXPECT_EQ(names[0], "lidar_s00");
  EXPECT_EQ(names[23], "lidar_s23");
  EXPECT_EQ(names[24], "us_sonar_front");
  EXPECT_EQ(names[26], "goal_dist");
  EXPECT_EQ(names.back(), "prev_omega");
  c.lidar_sectors = 8;
  c.ultrasonic = c.prev_action = false;
  EXPECT_EQ(state_names(c, {"a"}).size(), 8u + 3 + 2);
}

TEST(StateVector, SectorsGoalAndNormalisation) {
  LaserScan scan;
  scan.angle_min = 0;
  scan.angle_increment = 2 * std::numbers::pi / 360;
  scan.range_max = 3.5;
  scan.range_min = 0.12;
  scan.ranges.assign(360, INFINITY);
  scan.ranges[100] = 0.7;  // 100 degrees: sector 6 of 24 (90-105)
  scan.ranges[359] = 1.75; // sector 23
  std::vector<RangeReading> sonar(1);
  sonar[0].range = 2.0;
  sonar[0].max_range = 4.0;
  sonar[0].field_of_view = 0.26;
  sonar[0].yaw_in_base = 100 * std::numbers::pi / 180;  // looks where the lidar sees 0.7 m
  StateInputs in;
  in.scan = &scan;
  in.sonar = &sonar;
  in.pose = {1.0, 1.0, std::numbers::pi / 2};
  in.goal_x = 1.0;
  in.goal_y = 4.0;  // straight ahead, 3 m
  in.v = 0.11;
  in.omega = -1.42;
  in.prev_v = 0.22;
  in.prev_omega = 2.84;
  StateVectorConfig c;
  std::vector<double> s;
  build_state(c, in, s);
  ASSERT_EQ(s.size(), 24u + 1 + 3 + 2 + 2);
  EXPECT_DOUBLE_EQ(s[6], 0.2);
  EXPECT_DOUBLE_EQ(s[23], 0.5);
  EXPECT_DOUBLE_EQ(s[0], 1.0);  // no return counts as far
  EXPECT_DOUBLE_EQ(s[24], 0.7 / 4.0);  // sonar fused with the lidar's nearer beam in its cone
  EXPECT_NEAR(s[25], 0.3, 1e-12);
  EXPECT_NEAR(s[26], 0.0, 1e-12);  // bearing 0: sin 0, cos 1
  EXPECT_NEAR(s[27], 1.0, 1e-12);
  EXPECT_NEAR(s[28], 0.5, 1e-12);
  EXPECT_NEAR(s[29], -0.5, 1e-12);
  EXPECT_NEAR(s[30], 1.0, 1e-12);
  EXPECT_NEAR(s[31], 1.0, 1e-12);
  // Too close a sonar reading (-inf) maps to 0.
  sonar[0].range = -INFINITY;
  build_state(c, in, s);
  EXPECT_DOUBLE_EQ(s[24], 0.0);
}

}  // namespace rlnav
