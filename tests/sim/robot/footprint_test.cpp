#include "sim/robot/footprint.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "sim/sim_test_util.hpp"

namespace rlnav {

TEST(Footprint, HoldsTheBurgersCollisionShapes) {
  // Chassis 0.140 x 0.140 centred 0.032 m behind the base origin: its far corners at
  // hypot(0.102, 0.070) = 0.124 m; the wheels reach less far.
  const double r = footprint_radius(*test::burger());
  EXPECT_NEAR(r, std::hypot(0.102, 0.070), 0.01);
  double x0, x1, y0, y1;
  footprint_box(*test::burger(), x0, x1, y0, y1);
  EXPECT_NEAR(x0, -0.102, 1e-3);
  EXPECT_NEAR(x1, 0.038, 1e-3);
  EXPECT_NEAR(y1, 0.089, 1e-3);  // the wheels: 0.08 + 0.018 / 2
  EXPECT_NEAR(y0, -0.089, 1e-3);
}

}  // namespace rlnav
