#include "sim/env/nav_task.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "sim/world/grid_map.hpp"

namespace rlnav {
namespace {

// 10 x 5 cells of 0.5 m: a wall at x = 5 from y = 0 to 3 (a detour over its top).
GridMap corridor() {
  GridMap m;
  m.width = 10;
  m.height = 5;
  m.resolution = 0.5;
  m.cells.assign(50, Cell::Free);
  for (int y = 0; y <= 3; ++y) m.cells[static_cast<std::size_t>(m.index({5, y}))] = Cell::Occupied;
  return m;
}

}  // namespace

TEST(GeodesicField, IsTheRouteLengthInMetres) {
  const GridMap m = corridor();
  const GeodesicField f(m, {9, 0});
  // At the goal cell centre: 0; one cell west of it: 0.5 m.
  EXPECT_NEAR(f.at(m.center_x(9), m.center_y(0)), 0.0, 1e-12);
  EXPECT_NEAR(f.at(m.center_x(8), m.center_y(0)), 0.5, 1e-12);
  // West of the wall the route goes over its top (y = 4): longer than the straight line.
  const double d = f.at(m.center_x(4), m.center_y(0));
  EXPECT_GT(d, 0.5 * 5 + 1.0);
  EXPECT_FALSE(f.route({4, 0}).empty());
  EXPECT_EQ(f.route({4, 0}).back(), (CellXY{9, 0}));
}

TEST(GeodesicField, InflationBlocksCellsNearWalls) {
  const GridMap m = corridor();
  const GridMap in = inflate(m, 0.3);  // cell centres 0.25 m from the wall's faces are within 0.3 m
  EXPECT_FALSE(in.free(4, 0));
  EXPECT_FALSE(in.free(6, 2));
  EXPECT_TRUE(in.free(2, 2));
  const auto c = clearance_field(m, 2.0);
  EXPECT_NEAR(c[static_cast<std::size_t>(m.index({4, 0}))], 0.25, 1e-12);
}

TEST(NavTask, RewardTermsAgainstHandComputedValues) {
  const GridMap m = corridor();
  const GeodesicField f(m, {9, 4});
  NavTaskConfig c;
  c.goal = 7;
  c.collision = -3;
  c.progress = 2;
  c.time = -0.5;
  c.proximity = -1;
  c.proximity_m = 0.4;
  c.heading = 0.25;
  c.shaping = true;
  c.shaping_scale = 1.5;
  c.shaping_gamma = 0.9;
  const NavTask task(c);
  const PlanarPose a{m.center_x(6), m.center_y(4), 0}, b{m.center_x(7), m.center_y(4), 0};
  const double da = f.at(a.x, a.y), db = f.at(b.x, b.y);
  EXPECT_NEAR(da - db, 0.5, 1e-12);
  const RewardTerms t = task.reward(f, a, b, Outcome::None, 0.1, 0.2, M_PI / 3, 4.0);
  EXPECT_NEAR(t.progress, 2 * 0.5, 1e-12);
  EXPECT_EQ(t.goal, 0);
  EXPECT_EQ(t.collision, 0);
  EXPECT_NEAR(t.time, -0.05, 1e-12);
  EXPECT_NEAR(t.proximity, -1 * (1 - 0.2 / 0.4) * 0.1, 1e-12);
  EXPECT_NEAR(t.heading, 0.25 * std::cos(M_PI / 3) * 0.1, 1e-12);
  EXPECT_NEAR(t.shaping, 0.9 * 1.5 * (4.0 - db) - 1.5 * (4.0 - da), 1e-12);
  EXPECT_NEAR(t.total(), t.progress + t.time + t.proximity + t.heading + t.shaping, 1e-12);
  EXPECT_EQ(task.reward(f, a, b, Outcome::Goal, 0.1, 1, 0, 4).goal, 7);
  EXPECT_EQ(task.reward(f, a, b, Outcome::Wall, 0.1, 1, 0, 4).collision, -3);
  EXPECT_EQ(task.reward(f, a, b, Outcome::Obstacle, 0.1, 1, 0, 4).collision, -3);
  EXPECT_EQ(task.reward(f, a, b, Outcome::TimeLimit, 0.1, 1, 0, 4).collision, 0);
}

TEST(NavTask, StandingStillIsNeverPaidByTheShaping) {
  const GridMap m = corridor();
  const GeodesicField f(m, {9, 4});
  NavTaskConfig c;
  c.progress = 0;
  c.time = 0;
  c.shaping = true;
  c.shaping_gamma = 0.95;
  const NavTask task(c);
  const PlanarPose a{m.center_x(1), m.center_y(1), 0};
  const double ref = f.at(a.x, a.y);
  EXPECT_LE(task.reward(f, a, a, Outcome::None, 0.1, 9, 0, ref).total(), 1e-12);
}

}  // namespace rlnav
