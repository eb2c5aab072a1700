#include "sim/fusion/ekf.hpp"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>

#include <cmath>
#include <numbers>

#include "sim/fusion/pipeline.hpp"
#include "sim/sim_test_util.hpp"

namespace rlnav {

namespace {

// An open 15 m x 15 m room (0.25 m cells), start in the west half facing east.
std::shared_ptr<const World> big_room() {
  const auto d = test::temp_dir();
  test::write(d / "big.txt", test::room_text(60, 60));
  return load_world(test::write(d / "big.yaml", "map: big.txt\ncell_size: 0.25\nstart: {cell: [10, 30], yaw: 0}\n"
                                                "goal: {cell: [50, 30]}\nrobot: " + test::burger_urdf() + "\n"));
}

struct RouteResult {
  double ekf_error, odom_error, ekf_yaw_error, length;
};

// The known 9 m route: 50 s at 0.18 m/s, turning +-0.3 rad/s in 5 s blocks (the faster wheel at
// 0.204 m/s, within its servo's 0.211).
RouteResult drive_route(bool noise, std::uint64_t seed) {
  auto w = big_room();
  PhysicsSim sim(w, std::make_shared<const RobotModel>(load_robot(w->robot)));
  SensorConfig sc;
  sc.noise = noise;
  SensorSuite sensors(sim, sc, seed);
  Perception per(sensors, sim);
  double length = 0;
  PlanarPose prev = sim.pose();
  for (int k = 0; k < 500; ++k) {
    const double w_cmd = (k / 50) % 2 == 0 ? 0.3 : -0.3;
    sim.step(0.18, w_cmd, &sensors);
    sensors.sense();
    per.update(0.18, w_cmd);
    const PlanarPose p = sim.pose();
    length += std::hypot(p.x - prev.x, p.y - prev.y);
    prev = p;
  }
  const PlanarPose t = sim.pose(), e = per.ekf().pose(), o = per.odometry().pose();
  return {std::hypot(e.x - t.x, e.y - t.y), std::hypot(o.x - t.x, o.y - t.y),
          std::abs(std::remainder(e.yaw - t.yaw, 2 * std::numbers::pi)), length};
}

}  // namespace

TEST(PoseEkf, ConsistentInputsIntegrateTheArc) {
  PoseEkf ekf;
  ekf.reset({1.0, 2.0, 0.5});
  double x = 1.0, y = 2.0, th = 0.5;
  for (int k = 0; k < 100; ++k) {
    ekf.step(0.1, 0.2, 0.4, 0.4);
    x += 0.02 * std::cos(th + 0.02);
    y += 0.02 * std::sin(th + 0.02);
    th += 0.04;
  }
  EXPECT_NEAR(ekf.v(), 0.2, 1e-9);
  EXPECT_NEAR(ekf.omega(), 0.4, 1e-9);
  // Exact but for the first step, where the filter still trusts its at-rest prior a little.
  EXPECT_NEAR(ekf.pose().x, x, 1e-4);
  EXPECT_NEAR(ekf.pose().y, y, 1e-4);
  EXPECT_NEAR(std::remainder(ekf.pose().yaw - th, 2 * std::numbers::pi), 0.0, 1e-4);
  // Covariance stays symmetric positive definite and grows along the route.
  const auto& P = ekf.covariance();
  EXPECT_LT((P - P.transpose()).norm(), 1e-12);
  EXPECT_GT(P(0, 0) + P(1, 1), 0.0);
  using M5 = Eigen::Matrix<double, 5, 5>;
  const Eigen::LLT<M5> llt(P + 1e-15 * M5::Identity());
  EXPECT_EQ(llt.info(), Eigen::Success);
}

TEST(PoseEkf, GyroOutweighsNoisyEncodersOnYawRate) {
  EkfNoise n;
  n.enc_omega_sigma = 0.1;
  n.gyro_sigma = 1e-3;
  PoseEkf ekf(n);
  ekf.reset({});
  ekf.step(0.1, 0.0, 0.5, 0.3);
  EXPECT_NEAR(ekf.omega(), 0.3, 0.01);
}

TEST(WheelOdometry, TicksToDistanceAndTurn) {
  WheelOdometry o(0.033, 0.160, 4096);
  o.reset({0, 0, 0});
  o.update(4096, 4096, 1.0);  // one revolution each
  EXPECT_NEAR(o.pose().x, 2 * std::numbers::pi * 0.033, 1e-12);
  EXPECT_NEAR(o.v(), 2 * std::numbers::pi * 0.033, 1e-12);
  o.update(4096 - 1024, 4096 + 1024, 1.0);  // a quarter revolution each way
  EXPECT_NEAR(o.omega(), 2 * 0.25 * 2 * std::numbers::pi * 0.033 / 0.160, 1e-12);
}

TEST(PoseEkf, NoiseOffReproducesGroundTruth) {
  const RouteResult r = drive_route(false, 1);
  std::printf("noise off: EKF %.4f m (yaw %.4f rad), odometry %.4f m over %.3f m\n", r.ekf_error, r.ekf_yaw_error,
              r.odom_error, r.length);
  EXPECT_GT(r.length, 8.7);
  // Heading exact (the gyro); position within the physics tier's own wheel slip in turns, about
  // 0.6% of the distance on this route (docs/simulation.md#fusion).
  EXPECT_LT(r.ekf_yaw_error, 1e-3);
  EXPECT_LT(r.ekf_error, 0.01 * r.length);
  EXPECT_LT(r.ekf_error, r.odom_error);
}

// docs/simulation.md#fusion: over the 9 m route with the default noise the EKF's final position
// error stays under 0.10 m (mean over seeds) and below raw odometry's.
TEST(PoseEkf, NoiseOnBeatsRawOdometryOnTheKnownRoute) {
  double ekf = 0, odom = 0;
  const int seeds = 5;
  for (int s = 1; s <= seeds; ++s) {
    const RouteResult r = drive_route(true, static_cast<std::uint64_t>(s));
    ekf += r.ekf_error / seeds;
    odom += r.odom_error / seeds;
  }
  EXPECT_LT(ekf, 0.10);
  EXPECT_LT(ekf, odom);
  std::printf("9 m route, mean final position error over %d seeds: EKF %.4f m, odometry %.4f m\n", seeds, ekf, odom);
}

TEST(PoseEkf, APoseFixPullsThePoseByItsWeight) {
  auto prepared = [] {
    PoseEkf ekf;
    ekf.reset({1.0, 2.0, 3.1});
    ekf.step(0.1, 0.0, 0.0, 0.0);
    ekf.add_pose_noise(Eigen::Vector3d(0.01, 0.01, 0.01).asDiagonal());
    return ekf;
  };
  // A sure fix (sigma 1 mm) moves the pose onto it and shrinks the covariance to its own; the
  // yaw innovation is the short way round (3.1 -> -3.1 is 0.083 rad, not -6.2).
  PoseEkf sure = prepared();
  ASSERT_TRUE(sure.correct_pose({1.1, 1.95, -3.1}, Eigen::Vector3d(1e-6, 1e-6, 1e-6).asDiagonal(), 1e9));
  EXPECT_NEAR(sure.pose().x, 1.1, 1e-3);
  EXPECT_NEAR(sure.pose().y, 1.95, 1e-3);
  EXPECT_NEAR(std::remainder(sure.pose().yaw + 3.1, 2 * std::numbers::pi), 0.0, 1e-3);
  EXPECT_LT(sure.covariance()(0, 0), 1.1e-6);
  // As sure as the prediction: half way.
  PoseEkf even = prepared();
  ASSERT_TRUE(even.correct_pose({1.1, 2.0, 3.1}, Eigen::Vector3d(0.01, 0.01, 0.01).asDiagonal(), 1e9));
  EXPECT_NEAR(even.pose().x, 1.05, 1e-6);
  EXPECT_NEAR(even.covariance()(0, 0), 0.005, 1e-6);
  // An open direction (variance 1e4) leaves the pose alone there.
  PoseEkf open = prepared();
  ASSERT_TRUE(open.correct_pose({1.5, 2.0, 3.1}, Eigen::Vector3d(1e4, 1e-6, 1e-6).asDiagonal(), 1e9));
  EXPECT_NEAR(open.pose().x, 1.0, 1e-5);
  // Beyond the gate: refused, nothing changes.
  PoseEkf gated = prepared();
  EXPECT_FALSE(gated.correct_pose({1.5, 2.0, 3.1}, Eigen::Vector3d(1e-6, 1e-6, 1e-6).asDiagonal(), 9.0));
  EXPECT_EQ(gated.pose().x, 1.0);
  EXPECT_EQ(gated.covariance(), prepared().covariance());
}

}  // namespace rlnav
