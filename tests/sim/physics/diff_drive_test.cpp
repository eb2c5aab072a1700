#include "sim/physics/diff_drive.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace rlnav {

TEST(DiffDrive, WheelSpeedsAndInverse) {
  const DiffDrive d(0.033, 0.160);
  const WheelSpeeds w = d.wheels_for(0.2, 1.0);
  EXPECT_NEAR(w.left, (0.2 - 0.08) / 0.033, 1e-12);
  EXPECT_NEAR(w.right, (0.2 + 0.08) / 0.033, 1e-12);
  double v, om;
  d.twist_from(w, v, om);
  EXPECT_NEAR(v, 0.2, 1e-12);
  EXPECT_NEAR(om, 1.0, 1e-12);
}

// The XL430-W250 turns at most 61 rev/min: 6.388 rad/s, 0.2108 m/s at the wheel's rim.
constexpr double kRim = 61.0 * 2 * 3.14159265358979323846 / 60 * 0.033;

TEST(DiffDrive, NoWheelExceedsItsServosSpeed) {
  DiffDrive d(0.033, 0.160);
  // The box alone would give (0.22, -2.84): the left wheel's rim at 0.447 m/s.
  d.command(5.0, 9.0);
  const WheelSpeeds w = d.wheels_for(d.target_v(), d.target_omega());
  EXPECT_NEAR(std::max(std::abs(w.left), std::abs(w.right)) * 0.033, kRim, 1e-12);
  EXPECT_NEAR(d.target_v() / d.target_omega(), 0.22 / 2.84, 1e-12);  // same turning radius
  // Every command on a fine lattice stays inside the diamond and the box.
  for (double v = -1; v <= 1; v += 0.05)
    for (double om = -10; om <= 10; om += 0.25) {
      d.command(v, om);
      EXPECT_LE(std::abs(d.target_v()) + std::abs(d.target_omega()) * 0.08, kRim + 1e-12);
      EXPECT_LE(std::abs(d.target_v()), 0.22);
      EXPECT_LE(std::abs(d.target_omega()), 2.84);
    }
}

TEST(DiffDrive, ReachableCommandsAreLeftAlone) {
  DiffDrive d(0.033, 0.160);
  d.command(0.1, 1.0);  // rims at 0.02 and 0.18 m/s
  EXPECT_DOUBLE_EQ(d.target_v(), 0.1);
  EXPECT_DOUBLE_EQ(d.target_omega(), 1.0);
}

TEST(DiffDrive, CommandsAreClampedToTheBurgersLimits) {
  DiffDrive d(0.033, 0.160);
  d.command(1.0, 0.0);
  EXPECT_NEAR(d.target_v(), kRim, 1e-12);  // straight: the servo binds before 0.22 m/s
  d.command(0.0, -10.0);
  EXPECT_NEAR(d.target_omega(), -kRim / 0.08, 1e-12);  // in place: 2.63 rad/s, below 2.84
  DiffDriveLimits fast;
  fast.wheel_speed_max = 100;  // a stronger servo: the published box binds
  DiffDrive e(0.033, 0.160, fast);
  e.command(1.0, -10.0);
  EXPECT_DOUBLE_EQ(e.target_v(), 0.22);
  EXPECT_DOUBLE_EQ(e.target_omega(), -2.84);
  for (int i = 0; i < 100; ++i) e.step(0.01);
  EXPECT_DOUBLE_EQ(e.v(), 0.22);
  EXPECT_DOUBLE_EQ(e.omega(), -2.84);
}

TEST(DiffDrive, AccelerationIsLimited) {
  DiffDriveLimits lim;
  lim.a_max = 1.0;
  lim.alpha_max = 2.0;
  lim.wheel_speed_max = 100;  // the servos out of the way: this is about the ramp
  DiffDrive d(0.033, 0.160, lim);
  d.command(0.2, 1.0);
  d.step(0.1);
  EXPECT_NEAR(d.v(), 0.1, 1e-12);
  EXPECT_NEAR(d.omega(), 0.2, 1e-12);
  d.step(0.1);
  EXPECT_NEAR(d.v(), 0.2, 1e-12);  // reached, not overshot
  d.command(0.0, 0.0);
  d.step(0.05);
  EXPECT_NEAR(d.v(), 0.15, 1e-12);
  d.reset();
  EXPECT_EQ(d.v(), 0.0);
}

}  // namespace rlnav
