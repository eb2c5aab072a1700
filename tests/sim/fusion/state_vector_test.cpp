#include "sim/fusion/state_vector.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "sim/sim_test_util.hpp"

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

// A 270-degree lidar leaves sectors 9-14 (135-225 degrees) blind. With blind_from_map they read
// the known walls behind, as a 360-degree lidar sees them; without, far.
TEST(StateVector, BlindSectorsFromTheMap) {
  GridMap m = parse_ascii_map(test::room_text(20, 20), "room");  // free inside [0.25, 4.75]^2
  m.resolution = 0.25;
  const Raycaster2D rc(m);
  LaserScan scan;
  scan.angle_min = -0.75 * std::numbers::pi;
  scan.angle_increment = std::numbers::pi / 180;
  scan.range_max = 3.5;
  scan.range_min = 0.12;
  scan.ranges.assign(270, INFINITY);
  StateInputs in;
  in.scan = &scan;
  in.pose = {1.0, 2.5, 0.0};  // the wall behind is 0.75 m away (x = 0.25)
  in.map_rays = &rc;
  in.lidar_x = -0.032;  // the Burger's lidar sits 3.2 cm behind the base
  StateVectorConfig c;
  c.ultrasonic = false;
  std::vector<double> far, filled;
  build_state(c, in, far);
  c.blind_from_map = true;
  build_state(c, in, filled);
  ASSERT_EQ(far.size(), filled.size());
  for (int k = 0; k < 24; ++k) {
    if (k >= 9 && k <= 14) {
      EXPECT_DOUBLE_EQ(far[k], 1.0) << k;
      // The nearest wall point in the sector, at the ray one degree-step nearest to 180 degrees.
      const double lo = k * 15.0;
      double best = INFINITY;
      for (int j = 0; j < 15; ++j) {
        const double a = (lo + j + 0.5) * std::numbers::pi / 180;
        best = std::min(best, test::box_distance(1.0 - 0.032, 2.5, a, 0.25, 4.75));
      }
      EXPECT_NEAR(filled[k], std::min(best / 3.5, 1.0), 1e-9) << k;
      EXPECT_LT(filled[k], 1.0) << k;
    } else {
      EXPECT_DOUBLE_EQ(filled[k], far[k]) << k;  // seen sectors are the scan's alone
    }
  }
  EXPECT_NEAR(filled[12], (0.75 - 0.032) / 3.5 / std::cos(0.5 * std::numbers::pi / 180), 1e-9);
  // Turned around at the other wall: the wall ahead is in the field of view, so only the (empty)
  // scan counts there; the one behind is filled, 3.2 cm nearer the lidar than the base again.
  in.pose = {4.0, 2.5, std::numbers::pi};
  std::vector<double> turned;
  build_state(c, in, turned);
  EXPECT_DOUBLE_EQ(turned[0], 1.0);
  EXPECT_NEAR(turned[12], (0.75 - 0.032) / 3.5 / std::cos(0.5 * std::numbers::pi / 180), 1e-9);
  // A 360-degree scan has no blind sector: the setting changes nothing.
  scan.angle_min = 0;
  scan.ranges.assign(360, INFINITY);
  build_state(c, in, filled);
  c.blind_from_map = false;
  build_state(c, in, far);
  EXPECT_EQ(filled, far);
}

}  // namespace rlnav
