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

}  // namespace rlnav
