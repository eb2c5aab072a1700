#include "sim/fusion/scan_match.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/error.hpp"
#include "core/rng.hpp"
#include "sim/sensors/raycast.hpp"
#include "sim/sensors/sensors.hpp"
#include "sim/sim_test_util.hpp"

namespace rlnav {
namespace {

// ASCII rows top first at 0.25 m cells.
GridMap map_of(const std::string& text, double cell = 0.25) {
  GridMap m = parse_ascii_map(text, "test.txt");
  m.resolution = cell;
  return m;
}

// A 6 x 5 m room with three blocks, so that no direction is left open.
GridMap room_with_blocks() {
  return map_of(test::room_text(24, 20, {{5, 15, 6, 16}, {16, 14, 18, 15}, {11, 9, 11, 11}}));
}

// Exact signed distance from (x, y) to the union of the map's blocked squares.
double exact(const GridMap& m, double x, double y) {
  double out = 1e9, in = 1e9;
  const CellXY c = m.cell_at(x, y);
  const bool inside = m.in_bounds(c) && !m.free(c);
  for (int cy = 0; cy < m.height; ++cy)
    for (int cx = 0; cx < m.width; ++cx) {
      double dx, dy;
      m.offset_to_cell(x, y, cx, cy, dx, dy);
      if (!m.free(cx, cy)) out = std::min(out, std::hypot(dx, dy));
      else in = std::min(in, std::hypot(dx, dy));
    }
  return inside ? -in : out;
}

// A 360-beam scan from the robot at `truth` with its lidar at `mount`, exact geometry.
LaserScan scan_from(const GridMap& m, const PlanarPose& truth, const PlanarPose& mount, const std::vector<Circle>& circles = {}) {
  Raycaster2D rc(m);
  LaserScan s;
  s.angle_min = -std::numbers::pi;
  s.angle_increment = 2 * std::numbers::pi / 360;
  s.angle_max = s.angle_min + 359 * s.angle_increment;
  s.range_min = 0.12;
  s.range_max = 3.5;
  const double c = std::cos(truth.yaw), sn = std::sin(truth.yaw);
  const double ox = truth.x + c * mount.x - sn * mount.y, oy = truth.y + sn * mount.x + c * mount.y;
  for (int i = 0; i < 360; ++i)
    s.ranges.push_back(rc.cast(ox, oy, truth.yaw + mount.yaw + s.angle_min + i * s.angle_increment, s.range_max, circles));
  return s;
}

const PlanarPose kBurgerLidar{-0.032, 0.0, 0.0};

}  // namespace

TEST(MapDistance, IsTheSignedDistanceToTheWalls) {
  const GridMap m = room_with_blocks();
  const MapDistance f(m);
  EXPECT_EQ(f.subdiv(), 5);  // 5 cm between vertices on 0.25 m cells
  Rng rng(1, "test");
  double near = 0, far = 0;
  for (int k = 0; k < 4000; ++k) {
    const double x = rng.uniform(0.01, 5.99), y = rng.uniform(0.01, 4.99);
    double d, gx, gy;
    ASSERT_TRUE(f.at(x, y, d, gx, gy));
    const double e = exact(m, x, y), err = std::abs(d - e);
    double& worst = e > -0.05 && e < 0.2 ? near : far;
    worst = std::max(worst, err);
  }
  // Exact at the vertices; bilinear between them: within a centimetre where returns are matched
  // (near a wall's surface; the most on the diagonal ridge of a room's corner), off by up to half a
  // vertex step on ridges between walls and inside them.
  EXPECT_LT(near, 0.012);
  EXPECT_LT(far, 0.026);
  double d, gx, gy;
  // On a vertex: exact, also inside a wall (negative).
  ASSERT_TRUE(f.at(1.85, 4.1, d, gx, gy));  // 0.1 m east of the block x in [1.25, 1.75], y in [3.75, 4.25]
  EXPECT_NEAR(d, 0.1, 1e-6);
  ASSERT_TRUE(f.at(0.1, 2.5, d, gx, gy));  // in the west wall x in [0, 0.25]
  EXPECT_NEAR(d, -0.15, 1e-6);
  EXPECT_FALSE(f.at(-0.01, 2.0, d, gx, gy));
  EXPECT_FALSE(f.at(3.0, 5.01, d, gx, gy));
}

TEST(MapDistance, GradientIsTheFieldsDerivative) {
  const MapDistance f(room_with_blocks());
  Rng rng(2, "test");
  const double e = 1e-5;
  for (int k = 0; k < 500; ++k) {
    const double x = rng.uniform(0.3, 5.7), y = rng.uniform(0.3, 4.7);
    double d, gx, gy, dp, dm, u, v;
    ASSERT_TRUE(f.at(x, y, d, gx, gy));
    // Central differences within the same bilinear patch (skip points on a patch's edge).
    const double fx = x / 0.05, fy = y / 0.05;
    if (std::abs(fx - std::round(fx)) < 1e-3 || std::abs(fy - std::round(fy)) < 1e-3) continue;
    f.at(x + e, y, dp, u, v);
    f.at(x - e, y, dm, u, v);
    EXPECT_NEAR(gx, (dp - dm) / (2 * e), 1e-5);
    f.at(x, y + e, dp, u, v);
    f.at(x, y - e, dm, u, v);
    EXPECT_NEAR(gy, (dp - dm) / (2 * e), 1e-5);
  }
  // Away from every wall in one direction, the gradient is the unit normal.
  double d, gx, gy;
  f.at(3.0, 0.5, d, gx, gy);  // 0.25 m above the south wall, far from the others
  EXPECT_NEAR(d, 0.25, 1e-6);
  EXPECT_NEAR(gx, 0.0, 1e-6);
  EXPECT_NEAR(gy, 1.0, 1e-6);
}

TEST(MapDistance, RefusesAMapTooLargeToLocalizeOn) {
  GridMap m;
  m.source = "huge.yaml";
  m.width = m.height = 7000;  // 49 M vertices
  m.resolution = 0.05;
  m.cells.assign(static_cast<std::size_t>(m.width) * m.height, Cell::Free);
  try {
    MapDistance f(m);
    FAIL() << "no error";
  } catch (const InputError& x) {
    EXPECT_NE(std::string(x.what()).find("huge.yaml: env.localization: map: the map is too large"), std::string::npos) << x.what();
  }
}

TEST(ScanMatcher, RecoversThePoseFromAnOffGuess) {
  const GridMap m = room_with_blocks();
  const ScanMatcher sm(m, {}, kBurgerLidar);
  for (const PlanarPose truth : {PlanarPose{2.0, 2.0, 0.3}, PlanarPose{4.4, 3.2, -2.5}, PlanarPose{1.0, 0.8, 1.6}}) {
    const LaserScan s = scan_from(m, truth, kBurgerLidar);
    const PoseFix f = sm.match(s, {truth.x + 0.08, truth.y - 0.06, truth.yaw + 0.05});
    ASSERT_TRUE(f.valid);
    EXPECT_NEAR(f.pose.x, truth.x, 0.005);
    EXPECT_NEAR(f.pose.y, truth.y, 0.005);
    EXPECT_NEAR(std::remainder(f.pose.yaw - truth.yaw, 2 * std::numbers::pi), 0.0, 0.003);
    EXPECT_GE(f.inliers, 60);
    // A well-posed fix: millimetres and a fraction of a degree.
    EXPECT_LT(std::sqrt(f.cov(0, 0)), 0.01);
    EXPECT_LT(std::sqrt(f.cov(2, 2)), 0.01);
  }
}

TEST(ScanMatcher, IgnoresAnObstacleTheMapDoesNotHave) {
  const GridMap m = room_with_blocks();
  const ScanMatcher sm(m, {}, kBurgerLidar);
  const PlanarPose truth{2.0, 2.0, 0.3};
  const LaserScan s = scan_from(m, truth, kBurgerLidar, {{2.6, 2.1, 0.15}, {1.5, 1.6, 0.2}});
  const PoseFix f = sm.match(s, {truth.x - 0.05, truth.y + 0.05, truth.yaw - 0.04});
  ASSERT_TRUE(f.valid);
  EXPECT_NEAR(f.pose.x, truth.x, 0.005);
  EXPECT_NEAR(f.pose.y, truth.y, 0.005);
  EXPECT_NEAR(f.pose.yaw, truth.yaw, 0.003);
}

TEST(ScanMatcher, ACorridorLeavesItsAxisOpen) {
  // 20 m of straight corridor: the lidar's 3.5 m see two parallel walls and nothing else.
  std::string t(82, '#');
  t += "\n";
  for (int k = 0; k < 4; ++k) t += "#" + std::string(80, '.') + "#\n";
  t += std::string(82, '#') + "\n";
  const GridMap m = map_of(t);
  const ScanMatcher sm(m, {}, kBurgerLidar);
  const PlanarPose truth{10.0, 0.75, 0.0};
  const PoseFix f = sm.match(scan_from(m, truth, kBurgerLidar), {truth.x + 0.1, truth.y + 0.05, 0.03});
  ASSERT_TRUE(f.valid);
  EXPECT_NEAR(f.pose.y, truth.y, 0.005);  // across: corrected
  EXPECT_NEAR(f.pose.yaw, 0.0, 0.003);
  EXPECT_NEAR(f.pose.x, truth.x + 0.1, 0.01);  // along: left where the guess put it
  EXPECT_GT(f.cov(0, 0), 1e4 * f.cov(1, 1));
}

TEST(ScanMatcher, NoFixFromTooFewReturns) {
  const GridMap m = room_with_blocks();
  const ScanMatcher sm(m, {}, kBurgerLidar);
  LaserScan s = scan_from(m, {2.0, 2.0, 0.0}, kBurgerLidar);
  for (std::size_t i = 0; i < s.ranges.size(); ++i)
    if (i % 30) s.ranges[i] = std::numeric_limits<double>::infinity();  // 12 returns left
  EXPECT_FALSE(sm.match(s, {2.0, 2.0, 0.0}).valid);
}

}  // namespace rlnav
