#include "sim/plan/astar.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "sim/world/moves.hpp"
#include "sim/world/world.hpp"
#include "test_util.hpp"

namespace rlnav {

static void expect_valid_path(const GridMap& m, const GridPath& p) {
  double len = 0;
  for (std::size_t i = 1; i < p.cells.size(); ++i) {
    const int dx = p.cells[i].x - p.cells[i - 1].x, dy = p.cells[i].y - p.cells[i - 1].y;
    int move = -1;
    for (int k = 0; k < kNumMoves; ++k)
      if (kMoveDx[k] == dx && kMoveDy[k] == dy) move = k;
    ASSERT_GE(move, 0);
    ASSERT_TRUE(move_legal(m, p.cells[i - 1], move)) << "illegal step " << i;
    len += move_length(move);
  }
  EXPECT_NEAR(len, p.length, 1e-9);
}

TEST(AStar, StraightAndDiagonalOptimum) {
  const GridMap m = parse_ascii_map("......\n......\n......\n......\n", "t");
  const auto p = astar(m, {0, 0}, {5, 3});
  ASSERT_TRUE(p);
  EXPECT_NEAR(p->length, 3 * kSqrt2 + 2, 1e-12);  // octile distance in open space
  expect_valid_path(m, *p);
  EXPECT_NEAR(astar(m, {0, 0}, {0, 3})->length, 3.0, 1e-12);
}

TEST(AStar, NoCornerCutting) {
  // The only diagonal through the gap would cut two wall corners.
  const GridMap m = parse_ascii_map("#.\n.#\n", "t");
  EXPECT_FALSE(astar(m, {0, 0}, {1, 1}));
  const GridMap m2 = parse_ascii_map("..\n.#\n", "t");
  const auto p = astar(m2, {0, 0}, {1, 1});
  ASSERT_TRUE(p);
  EXPECT_NEAR(p->length, 2.0, 1e-12);  // around the corner, not sqrt(2) across it
}

TEST(AStar, KnownDetourLength) {
  const GridMap m = parse_ascii_map(".....\n.###.\n.#...\n.#.#.\n...#.\n", "t");
  //  y=4 .....
  //  y=3 .###.
  //  y=2 .#...
  //  y=1 .#.#.
  //  y=0 ...#.
  // (1, 0) -> (2, 1) would cut the corner (1, 1): the path is (0,0) (1,0) (2,0) (2,1).
  const auto p = astar(m, {0, 0}, {2, 1});
  ASSERT_TRUE(p);
  expect_valid_path(m, *p);
  EXPECT_NEAR(p->length, 3.0, 1e-12);
  // Into the pocket (2, 2) from the top-left: every diagonal on the way would cut a corner, and
  // both ways round (over the top and in from the right, or down the left and up) take 8 moves.
  const auto q = astar(m, {0, 4}, {2, 2});
  ASSERT_TRUE(q);
  expect_valid_path(m, *q);
  EXPECT_NEAR(q->length, 8.0, 1e-12);
}

TEST(AStar, UnreachableAndBlockedEndpoints) {
  const GridMap m = parse_ascii_map("..#..\n..#..\n", "t");
  EXPECT_FALSE(astar(m, {0, 0}, {4, 0}));
  EXPECT_FALSE(astar(m, {2, 0}, {4, 0}));
  EXPECT_FALSE(astar(m, {0, 0}, {9, 9}));
}

TEST(AStar, AgreesWithDistanceFieldEverywhere) {
  const auto w = load_world(test::source_dir() + "/worlds/paper30.yaml");
  const auto d = distance_field(w->map, w->goal);
  for (int y = 0; y < w->map.height; y += 3)
    for (int x = 0; x < w->map.width; x += 3) {
      const auto p = astar(w->map, {x, y}, w->goal);
      const double f = d[w->map.index({x, y})];
      if (!p) {
        EXPECT_TRUE(std::isinf(f));
        continue;
      }
      EXPECT_NEAR(p->length, f, 1e-9) << x << "," << y;
    }
}

TEST(AStar, PaperWorldIsARealDetour) {
  const auto w = load_world(test::source_dir() + "/worlds/paper30.yaml");
  const auto p = astar(w->map, w->start, w->goal);
  ASSERT_TRUE(p);
  expect_valid_path(w->map, *p);
  EXPECT_GT(p->length, 1.5 * 24.0);  // the straight line is 24 cells
}

TEST(AStar, RosMapPlans) {
  const std::string f = test::testdata_dir() + "/turtlebot3/map/map.yaml";
  if (!std::filesystem::exists(f)) GTEST_SKIP() << "shared testdata absent";
  const GridMap m = load_map(f);
  // Any two mutually reachable free cells: the first free cell and the farthest cell it reaches.
  CellXY s{-1, -1};
  for (int i = 0; i < static_cast<int>(m.cells.size()) && s.x < 0; ++i)
    if (m.cells[i] == Cell::Free) s = m.cell_of(i);
  const auto d = distance_field(m, s);
  int far = -1;
  for (int i = 0; i < static_cast<int>(d.size()); ++i)
    if (std::isfinite(d[i]) && (far < 0 || d[i] > d[far])) far = i;
  const auto p = astar(m, s, m.cell_of(far));
  ASSERT_TRUE(p);
  EXPECT_NEAR(p->length, d[far], 1e-9);
  expect_valid_path(m, *p);
}

}  // namespace rlnav
