#include "sim/control/dwa.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "core/rng.hpp"

namespace rlnav {
namespace {

constexpr double kDt = 0.1;
// The Burger's rectangle (footprint_box of robots/turtlebot3_burger).
constexpr FootprintBox kBox{-0.102, 0.038, -0.089, 0.089};

// The world's points in the frame of a robot at p.
std::vector<Eigen::Vector2d> in_robot_frame(const std::vector<Eigen::Vector2d>& world, const PlanarPose& p) {
  std::vector<Eigen::Vector2d> out;
  const double c = std::cos(p.yaw), s = std::sin(p.yaw);
  for (const auto& q : world) out.emplace_back(c * (q.x() - p.x) + s * (q.y() - p.y), -s * (q.x() - p.x) + c * (q.y() - p.y));
  return out;
}

// A unicycle that does what it is told for one control step.
void drive(PlanarPose& p, double v, double w) {
  p.x += v * kDt * std::cos(p.yaw + 0.5 * w * kDt);
  p.y += v * kDt * std::sin(p.yaw + 0.5 * w * kDt);
  p.yaw += w * kDt;
}

std::vector<PlanarPose> line(double x0, double y0, double x1, double y1, int n) {
  std::vector<PlanarPose> r;
  for (int i = 0; i <= n; ++i) r.push_back({x0 + (x1 - x0) * i / n, y0 + (y1 - y0) * i / n, 0});
  return r;
}


// A wall across the route: the robot slows and stops short of it, its footprint never touching it.
TEST(Dwa, StopsShortOfAWallItFaces) {
  std::vector<Eigen::Vector2d> wall;
  for (int i = -40; i <= 40; ++i) wall.emplace_back(1.0, 0.025 * i);
  Dwa dwa({}, DiffDriveLimits{}, kBox, kDt);
  PlanarPose p;
  const auto route = line(0, 0, 3, 0, 60);
  double closest = 1e9;
  for (int k = 0; k < 300; ++k) {
    const DwaCommand c = dwa.command(p, in_robot_frame(wall, p), route);
    drive(p, c.v, c.omega);
    closest = std::min(closest, 1.0 - (p.x + kBox.x_max));  // the wall's face less the front of the footprint
  }
  EXPECT_GT(closest, 0.0);                        // never touched
  EXPECT_LT(1.0 - (p.x + kBox.x_max), 0.3);  // but went up to it
  EXPECT_LT(std::abs(dwa.v()), 1e-9);         // and stands
  EXPECT_LT(std::abs(p.yaw), 0.1);            // facing it (the clearance above assumes so)
}

// No obstacle: along a bent route to its end.
TEST(Dwa, ReachesTheGoalOfAnEmptyWorld) {
  Dwa dwa({}, DiffDriveLimits{}, kBox, kDt);
  PlanarPose p{0, 0, 0};
  auto route = line(0, 0, 2, 0, 20);
  const auto up = line(2, 0, 2, 2, 20);
  route.insert(route.end(), up.begin() + 1, up.end());
  int k = 0;
  for (; k < 400 && std::hypot(p.x - 2, p.y - 2) > 0.2; ++k) {
    const DwaCommand c = dwa.command(p, {}, route);
    ASSERT_TRUE(c.found);
    drive(p, c.v, c.omega);
  }
  EXPECT_LT(std::hypot(p.x - 2, p.y - 2), 0.2) << p.x << " " << p.y;
  EXPECT_LT(k, 4.0 / 0.2 / kDt * 1.5);  // about the route at top speed
}

// Successive commands never step more than the acceleration limits allow, among random clutter.
TEST(Dwa, RespectsTheAccelerationLimits) {
  const DiffDriveLimits lim;
  Rng rng(7, "dwa clutter");
  for (int world = 0; world < 20; ++world) {
    std::vector<Eigen::Vector2d> pts;
    for (int i = 0; i < 60; ++i) pts.emplace_back(rng.uniform(0.5, 3.0), rng.uniform(-1.5, 1.5));
    Dwa dwa({}, lim, kBox, kDt);
    PlanarPose p;
    double v0 = 0, w0 = 0;
    const auto route = line(0, 0, 3.5, 0, 70);
    for (int k = 0; k < 200; ++k) {
      const DwaCommand c = dwa.command(p, in_robot_frame(pts, p), route);
      ASSERT_LE(std::abs(c.v - v0), lim.a_max * kDt + 1e-12);
      ASSERT_LE(std::abs(c.omega - w0), lim.alpha_max * kDt + 1e-12);
      ASSERT_GE(c.v, 0.0);
      ASSERT_LE(c.v, lim.v_max);
      ASSERT_LE(std::abs(c.omega), lim.omega_max);
      v0 = c.v, w0 = c.omega;
      drive(p, c.v, c.omega);
    }
  }
}

}  // namespace
}  // namespace rlnav
