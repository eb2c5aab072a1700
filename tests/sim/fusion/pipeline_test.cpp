#include "sim/fusion/pipeline.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "sim/sim_test_util.hpp"

namespace rlnav {

TEST(Perception, StateOfThePaperWorldAtTheStart) {
  auto w = load_world(test::source_dir() + "/worlds/paper30.yaml");
  PhysicsSim sim(w, std::make_shared<const RobotModel>(load_robot(w->robot)));
  SensorConfig sc;
  sc.noise = false;
  SensorSuite sensors(sim, sc, 1);
  Perception p(sensors, sim);
  ASSERT_EQ(p.state().size(), p.names().size());
  ASSERT_EQ(p.names().size(), 24u + 3 + 3 + 2 + 2);
  // Goal 24 cells (6 m) east, straight ahead.
  const auto idx = [&](const std::string& n) { return std::find(p.names().begin(), p.names().end(), n) - p.names().begin(); };
  EXPECT_NEAR(p.state()[static_cast<std::size_t>(idx("goal_dist"))], 0.6, 1e-9);
  EXPECT_NEAR(p.state()[static_cast<std::size_t>(idx("goal_bearing_cos"))], 1.0, 1e-9);
  for (int k = 0; k < 10; ++k) {
    sim.step(0.2, 0.0, &sensors);
    sensors.sense();
    p.update(0.2, 0.0);
  }
  EXPECT_NEAR(p.state()[static_cast<std::size_t>(idx("v"))], 0.2 / 0.22, 0.02);
  EXPECT_NEAR(p.state()[static_cast<std::size_t>(idx("prev_v"))], 0.2 / 0.22, 1e-12);
  for (double v : p.state()) EXPECT_TRUE(std::isfinite(v) && v >= -1.0 && v <= 1.0);
}

namespace {

struct Drift {
  double ekf_m, ekf_yaw, odom_m;
  int fixes;
};

// 60 s around a 0.6 m circle in a 6 x 5 m room with blocks, noise on, on a miscalibrated robot:
// the odometry believes the wheels 3 % larger, and the gyro reads 0.002 rad/s too much.
Drift drive_miscalibrated(bool localize) {
  const auto d = test::temp_dir();
  test::write(d / "r.txt", test::room_text(24, 20, {{3, 16, 4, 17}, {19, 16, 20, 17}, {3, 2, 3, 3}, {20, 2, 21, 3}}));
  auto w = load_world(test::write(d / "r.yaml", "map: r.txt\ncell_size: 0.25\nstart: {cell: [12, 6], yaw: 0}\n"
                                                 "goal: {cell: [12, 14]}\nrobot: " + test::burger_urdf() + "\n"));
  PhysicsSim sim(w, test::burger());
  SensorSuite sensors(sim, SensorConfig{}, 5);
  SensorPerturbation bias;
  bias.gyro_bias = Eigen::Vector3d(0, 0, 0.002);
  sensors.reset(5, bias);
  LocalizationConfig loc;
  loc.map = localize;
  Perception per(sensors, sim, {}, loc);
  per.reset(sim.pose(), 1.03, 1.0);
  for (int k = 0; k < 600; ++k) {
    sim.step(0.15, 0.25, &sensors);
    sensors.sense();
    per.update(0.15, 0.25);
  }
  const PlanarPose t = sim.pose(), e = per.ekf().pose(), o = per.odometry().pose();
  return {std::hypot(e.x - t.x, e.y - t.y), std::abs(std::remainder(e.yaw - t.yaw, 2 * std::numbers::pi)),
          std::hypot(o.x - t.x, o.y - t.y), per.fixes()};
}

}  // namespace

TEST(Perception, LocalizationOnTheMapBoundsTheDriftOfAMiscalibratedRobot) {
  const Drift odo = drive_miscalibrated(false), map = drive_miscalibrated(true);
  // Dead reckoning: the radius error and the bias add up to centimetres in a minute of circling
  // (8 cm measured; a straight drive would not cancel them in part).
  EXPECT_GT(odo.ekf_m, 0.05);
  EXPECT_EQ(odo.fixes, 0);
  // On the map: millimetres (2 measured), and the heading within half a degree.
  EXPECT_LT(map.ekf_m, 0.015);
  EXPECT_LT(map.ekf_yaw, 0.01);
  EXPECT_GT(map.fixes, 550);
  // The odometry itself is not corrected (it is the EKF's input).
  EXPECT_NEAR(map.odom_m, odo.odom_m, 1e-9);
  std::printf("odometry-only EKF %.3f m; on the map %.4f m, %.4f rad, %d fixes\n", odo.ekf_m, map.ekf_m, map.ekf_yaw, map.fixes);
}

namespace {

struct Mounted {
  double ekf_yaw, correction;
  int fixes;
};

// 60 s along a 1.9 m circle in an 8 x 8 m room, noise on, with the lidar turned 5 degrees from
// its URDF mount.
Mounted drive_turned_lidar(bool calibrate) {
  const auto d = test::temp_dir();
  test::write(d / "r.txt", test::room_text(32, 32, {{4, 26, 5, 27}, {26, 24, 27, 25}, {5, 4, 5, 5}, {25, 6, 26, 7}}));
  auto w = load_world(test::write(d / "r.yaml", "map: r.txt\ncell_size: 0.25\nstart: {cell: [16, 6], yaw: 0}\n"
                                                 "goal: {cell: [16, 20]}\nrobot: " + test::burger_urdf() + "\n"));
  PhysicsSim sim(w, test::burger());
  SensorSuite sensors(sim, SensorConfig{}, 5);
  SensorPerturbation turned;
  turned.lidar_yaw_offset = 5 * std::numbers::pi / 180;
  sensors.reset(5, turned);
  LocalizationConfig loc;
  loc.map = true;
  loc.calibrate_mount_yaw = calibrate;
  Perception per(sensors, sim, {}, loc);
  per.reset(sim.pose());
  for (int k = 0; k < 600; ++k) {
    sim.step(0.15, 0.08, &sensors);
    sensors.sense();
    per.update(0.15, 0.08);
  }
  return {std::remainder(per.ekf().pose().yaw - sim.pose().yaw, 2 * std::numbers::pi), per.lidar_yaw_correction(), per.fixes()};
}

}  // namespace

TEST(Perception, TheLidarsMountingYawIsCalibratedOnTheMap) {
  const double deg = std::numbers::pi / 180;
  const Mounted off = drive_turned_lidar(false), on = drive_turned_lidar(true);
  // Uncalibrated, the fixes turn the EKF's heading by the mount's 5 degrees.
  EXPECT_NEAR(off.ekf_yaw, 5 * deg, 0.5 * deg);
  EXPECT_EQ(off.correction, 0.0);
  // Calibrated: the mount's error is found and the heading is the base's.
  EXPECT_NEAR(on.correction, 5 * deg, 0.5 * deg);
  EXPECT_NEAR(on.ekf_yaw, 0.0, 0.5 * deg);
  EXPECT_GT(on.fixes, 550);
  std::printf("heading error %.2f deg uncalibrated, %.2f deg calibrated (mount %.2f deg found)\n", off.ekf_yaw / deg,
              on.ekf_yaw / deg, on.correction / deg);
}

}  // namespace rlnav
