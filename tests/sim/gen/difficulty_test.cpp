#include "sim/gen/difficulty.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace rlnav {
namespace {

GridMap map_of(const std::string& text, double res) {
  GridMap m = parse_ascii_map(text, "test");
  m.resolution = res;
  return m;
}

TEST(Difficulty, RaysStopAtTheFirstBlockedCell) {
  const GridMap m = map_of("######\n#....#\n#....#\n######\n", 0.5);
  const Raycaster2D rays(m);
  // From (1.25, 0.75) m, the centre of cell (2, 1): the east wall's face is at x = 2.5 m.
  EXPECT_NEAR(free_ray_m(rays, m, 1.25, 0.75, 0), 1.25, 1e-12);
  EXPECT_NEAR(free_ray_m(rays, m, 1.25, 0.75, std::numbers::pi), 0.75, 1e-12);
  EXPECT_NEAR(free_ray_m(rays, m, 1.25, 0.75, std::numbers::pi / 2), 0.75, 1e-12);
  EXPECT_NEAR(free_ray_m(rays, m, 1.25, 0.75, std::atan2(0.75, 1.25)), std::hypot(1.25, 0.75), 1e-9);
  EXPECT_EQ(free_ray_m(rays, m, 0.25, 0.25, 0), 0.0);  // from inside a wall
  // Without a border the map's edge stops the ray.
  const GridMap open = map_of("....\n....\n", 0.5);
  EXPECT_NEAR(free_ray_m(Raycaster2D(open), open, 0.25, 0.25, 0), 1.75, 1e-12);
  EXPECT_NEAR(free_ray_m(Raycaster2D(open), open, 0.25, 0.25, std::numbers::pi / 2), 0.75, 1e-12);
}

// A straight corridor two cells wide: the metrics as geometry gives them.
TEST(Difficulty, AStraightCorridor) {
  std::string t = std::string(22, '#') + "\n";
  for (int k = 0; k < 2; ++k) t += "#" + std::string(20, '.') + "#\n";
  t += std::string(22, '#') + "\n";
  const GridMap m = map_of(t, 0.25);
  std::vector<CellXY> route;
  for (int x = 4; x <= 17; ++x) route.push_back({x, 1});  // away from the ends, whose chords are shorter
  const Difficulty d = difficulty(m, route);
  EXPECT_NEAR(d.closest_wall_m, 0.125, 1e-12);             // the wall below, half a cell off
  EXPECT_NEAR(d.characteristic_dimension_m, 0.5, 1e-9);     // the corridor's width, across it
  EXPECT_NEAR(d.tortuosity, 1.0, 1e-12);
  EXPECT_LT(d.visibility_m, 2.0);
  EXPECT_GT(d.visibility_m, 0.3);
  EXPECT_GT(d.dispersion, 1.5);  // open along the corridor both ways, closed across it
}

TEST(Difficulty, AWallMakesTheRouteTortuousAndTheRoomOpenIsNot) {
  const std::string open = "#######\n#.....#\n#.....#\n#.....#\n#######\n";
  const std::string wall = "#######\n#.....#\n#..#..#\n#..#..#\n#######\n";
  const std::vector<CellXY> straight{{1, 1}, {2, 1}, {3, 1}, {4, 1}, {5, 1}};
  const std::vector<CellXY> around{{1, 1}, {2, 2}, {3, 3}, {4, 2}, {5, 1}};
  EXPECT_NEAR(difficulty(map_of(open, 1), straight).tortuosity, 1.0, 1e-12);
  const Difficulty d = difficulty(map_of(wall, 1), around);
  EXPECT_NEAR(d.tortuosity, (2 * std::hypot(1.5, 1.5) + 1) / 4.0, 1e-9);  // over the wall's top corners
  EXPECT_LT(d.characteristic_dimension_m, difficulty(map_of(open, 1), straight).characteristic_dimension_m + 1e-12);
}

}  // namespace
}  // namespace rlnav
