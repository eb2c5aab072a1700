#include "sim/control/pure_pursuit.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace rlnav {
namespace {

std::vector<PlanarPose> straight(double dx, double dy, int n) {
  std::vector<PlanarPose> r;
  for (int i = 0; i <= n; ++i) r.push_back({dx * i / n, dy * i / n, 0});
  return r;
}

TEST(PurePursuit, DrivesStraightAlongAStraightRoute) {
  const auto route = straight(3, 0, 30);
  std::size_t i = 0;
  double v = 0, w = 0;
  pure_pursuit({0, 0, 0}, route, i, DiffDriveLimits{}, PursuitConfig{}, v, w);
  EXPECT_DOUBLE_EQ(v, 0.22);
  EXPECT_NEAR(w, 0, 1e-12);
}

// The arc through the lookahead point: curvature 2 sin(alpha) / L.
TEST(PurePursuit, SteersOnTheArcThroughTheLookaheadPoint) {
  const auto route = straight(3, 0, 300);
  std::size_t i = 0;
  double v = 0, w = 0;
  pure_pursuit({0, 0.1, 0}, route, i, DiffDriveLimits{}, PursuitConfig{}, v, w);
  EXPECT_LT(w, 0);  // towards the route, below
  // The first point at least 0.35 m away: x = 0.34 on this route (0.01 m apart).
  const double dx = 0.34, dy = -0.1;
  EXPECT_NEAR(w / v, 2 * std::sin(std::atan2(dy, dx)) / std::hypot(dx, dy), 1e-9);
}

TEST(PurePursuit, TurnsInPlaceTowardsARouteBehind) {
  const auto route = straight(-3, 0, 30);
  std::size_t i = 0;
  double v = 1, w = 0;
  pure_pursuit({0, 0, 0.1}, route, i, DiffDriveLimits{}, PursuitConfig{}, v, w);
  EXPECT_EQ(v, 0);
  EXPECT_DOUBLE_EQ(std::abs(w), 2.84);  // clamped to omega_max
  EXPECT_GT(w, 0);                      // the short way round from yaw 0.1
}

TEST(PurePursuit, AdvancesAlongTheRouteAndEndsAtItsLastPoint) {
  const auto route = straight(1, 0, 10);
  std::size_t i = 0;
  double v = 0, w = 0;
  pure_pursuit({0.75, 0, 0}, route, i, DiffDriveLimits{}, PursuitConfig{}, v, w);
  EXPECT_GE(i, 7u);
  EXPECT_GT(v, 0);
  EXPECT_NEAR(w, 0, 1e-12);
}

}  // namespace
}  // namespace rlnav
