#include "sim/physics/diff_drive.hpp"

#include <gtest/gtest.h>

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

TEST(DiffDrive, CommandsAreClampedToTheBurgersLimits) {
  DiffDrive d(0.033, 0.160);
  d.command(1.0, -10.0);
  EXPECT_DOUBLE_EQ(d.target_v(), 0.22);
  EXPECT_DOUBLE_EQ(d.target_omega(), -2.84);
  for (int i = 0; i < 100; ++i) d.step(0.01);
  EXPECT_DOUBLE_EQ(d.v(), 0.22);
  EXPECT_DOUBLE_EQ(d.omega(), -2.84);
}

TEST(DiffDrive, AccelerationIsLimited) {
  DiffDriveLimits lim;
  lim.a_max = 1.0;
  lim.alpha_max = 2.0;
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
