#include "sim/fusion/mount_yaw.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>

#include "core/rng.hpp"

namespace rlnav {

namespace {

constexpr double kDt = 0.1;

// Drives a differential drive at (v, omega(t)) and feeds the calibrator every step's fix: the true
// position and the heading plus the mount's error, matched (as the matcher would) with the mount
// turned by the calibrator's estimate; noise on the fixes when rng is given.
struct Drive {
  PlanarPose truth{1, 2, 0.7};
  MountYawCalibrator cal;
  double error = 0;
  Rng* rng = nullptr;
  double pos_sigma = 0, yaw_sigma = 0;

  void run(int steps, double v, const std::function<double(int)>& omega) {
    for (int k = 0; k < steps; ++k) {
      const double w = omega(k), th = truth.yaw + w * kDt / 2;
      truth.x += v * kDt * std::cos(th);
      truth.y += v * kDt * std::sin(th);
      truth.yaw += w * kDt;
      PlanarPose fix{truth.x, truth.y, truth.yaw + error - cal.estimate()};
      if (rng) {
        fix.x += rng->normal(0, pos_sigma);
        fix.y += rng->normal(0, pos_sigma);
        fix.yaw += rng->normal(0, yaw_sigma);
      }
      cal.step(v * kDt, w * kDt, kDt, &fix);
    }
  }
};

}  // namespace

TEST(MountYawCalibrator, AStraightStretchGivesTheErrorExactly) {
  Drive d;
  d.error = 5 * std::numbers::pi / 180;
  d.run(10, 0.2, [](int) { return 0.0; });  // 0.18 m from the first fix: short of a stretch
  EXPECT_EQ(d.cal.samples(), 0);
  EXPECT_EQ(d.cal.estimate(), 0.0);
  d.run(7, 0.2, [](int) { return 0.0; });  // 0.32 m from the first fix
  ASSERT_EQ(d.cal.samples(), 1);
  EXPECT_NEAR(d.cal.estimate(), d.error, 1e-12);
  // Later fixes, matched with the mount corrected, leave it there.
  d.run(60, 0.2, [](int) { return 0.0; });
  EXPECT_GE(d.cal.samples(), 3);
  EXPECT_NEAR(d.cal.estimate(), d.error, 1e-12);
}

TEST(MountYawCalibrator, ACurvingPathIsAveragedAlongIt) {
  // Turning that changes every step, up to 0.25 rad within a stretch: the chord against the
  // path-averaged heading is off by the cube of the turn only.
  Drive d;
  d.error = -3 * std::numbers::pi / 180;
  d.run(400, 0.2, [](int k) { return 0.12 * std::sin(0.05 * k) + 0.05; });
  EXPECT_GE(d.cal.samples(), 20);
  EXPECT_NEAR(d.cal.estimate(), d.error, 5e-4);
}

TEST(MountYawCalibrator, NoisyFixesAverageOut) {
  Rng rng(7, "mount_yaw_test");
  Drive d;
  d.error = 4 * std::numbers::pi / 180;
  d.rng = &rng;
  d.pos_sigma = 0.003;
  d.yaw_sigma = 0.005;
  d.run(1500, 0.22, [](int k) { return 0.1 * std::sin(0.02 * k); });  // 33 m
  EXPECT_GE(d.cal.samples(), 60);
  EXPECT_NEAR(d.cal.estimate(), d.error, 0.3 * std::numbers::pi / 180);
}

TEST(MountYawCalibrator, TurningInPlaceReversingOrSharpTurnsGiveNoSample) {
  Drive d;
  d.error = 0.1;
  d.run(100, 0.0, [](int) { return 0.5; });   // in place
  d.run(100, -0.2, [](int) { return 0.0; });  // backwards: the chord points behind
  d.run(100, 0.2, [](int) { return 1.0; });   // 0.1 rad a step: 0.3 rad before 0.06 m
  EXPECT_EQ(d.cal.samples(), 0);
  EXPECT_EQ(d.cal.estimate(), 0.0);
  // A stop ends a stretch: 0.2 m, a stop, 0.2 m is no 0.3 m stretch.
  d.run(10, 0.2, [](int) { return 0.0; });
  d.run(3, 0.0, [](int) { return 0.0; });
  d.run(10, 0.2, [](int) { return 0.0; });
  EXPECT_EQ(d.cal.samples(), 0);
}

TEST(MountYawCalibrator, AnErrorBeyondTheGateIsAWrongMatchAndResetForgetsAll) {
  Drive d;
  d.error = 0.5;
  d.run(50, 0.2, [](int) { return 0.0; });
  EXPECT_EQ(d.cal.samples(), 0);
  d.error = 0.05;
  d.run(50, 0.2, [](int) { return 0.0; });
  EXPECT_GT(d.cal.samples(), 0);
  d.cal.reset();
  EXPECT_EQ(d.cal.samples(), 0);
  EXPECT_EQ(d.cal.estimate(), 0.0);
}

}  // namespace rlnav
