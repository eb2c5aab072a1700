#include "sim/plan/costmap.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "sim/plan/geodesic.hpp"
#include "sim/world/grid_map.hpp"

namespace rlnav {
namespace {

GridMap ascii(const std::string& s, double cell) {
  GridMap m = parse_ascii_map(s, "test");
  m.resolution = cell;
  return m;
}

// The distance from (x, y) to the nearest blocked cell's square.
double clearance_at(const GridMap& m, double x, double y) {
  double best = 1e9;
  for (int cy = 0; cy < m.height; ++cy)
    for (int cx = 0; cx < m.width; ++cx)
      if (!m.free(cx, cy)) {
        double dx, dy;
        m.offset_to_cell(x, y, cx, cy, dx, dy);
        best = std::min(best, std::hypot(dx, dy));
      }
  return best;
}

// A doorway two cells wide in a wall: the 8-connected route on the inflated map is closed there
// and the raw route passes 0.125 m from a jamb; the costmap route goes through its middle.
TEST(Costmap, CentresTheRouteInATwoCellDoorway) {
  const GridMap m = ascii(
      "##########\n"
      "#........#\n"
      "#........#\n"
      "#........#\n"
      "####..####\n"
      "#........#\n"
      "#........#\n"
      "#........#\n"
      "##########\n", 0.25);
  // From the lower left room's corner to the upper right's.
  const auto r = costmap_route(m, 0.09, 0.375, 0.375, 2.125, 1.875);
  ASSERT_FALSE(r.empty());
  EXPECT_DOUBLE_EQ(r.front().x, 0.375);
  EXPECT_DOUBLE_EQ(r.back().y, 1.875);
  double in_door = 1e9;
  for (const auto& p : r) {
    EXPECT_GE(clearance_at(m, p.x, p.y), 0.09 - 1e-9) << p.x << " " << p.y;
    if (p.y > 1.0 && p.y < 1.25) in_door = std::min(in_door, std::abs(p.x - 1.25));
  }
  EXPECT_LT(in_door, 0.04);  // within a fine cell of the doorway's middle (x = 1.25 m)
  // Too wide a body: no route.
  EXPECT_TRUE(costmap_route(m, 0.26, 0.375, 0.375, 2.125, 1.875).empty());
}

// In open space it is the straight line (up to the fine lattice), and it keeps off a wall it
// could graze: the route beside a pillar passes it by more than the body's half-width.
TEST(Costmap, StraightInTheOpenAndOffThePillars) {
  const GridMap m = ascii(
      "##########\n"
      "#........#\n"
      "#........#\n"
      "#...#....#\n"
      "#........#\n"
      "#........#\n"
      "##########\n", 0.25);
  const auto r = costmap_route(m, 0.09, 0.375, 0.875, 2.125, 0.875);
  ASSERT_GE(r.size(), 2u);
  double len = 0, closest = 1e9;
  for (std::size_t i = 1; i < r.size(); ++i) len += std::hypot(r[i].x - r[i - 1].x, r[i].y - r[i - 1].y);
  for (const auto& p : r)
    if (p.x > 0.75 && p.x < 1.5) closest = std::min(closest, clearance_at(m, p.x, p.y));  // start and goal lie by the walls
  EXPECT_GT(closest, 0.2);  // it swings wide of the pillar at (1.0-1.25, 0.75-1.0), 0.25 from each side
  EXPECT_LT(len, 1.75 * 1.3);
  // Start or goal in a blocked cell: no route.
  EXPECT_TRUE(costmap_route(m, 0.09, 1.1, 0.9, 2.125, 0.875).empty());
}

}  // namespace
}  // namespace rlnav
