#include "sim/physics/wall_boxes.hpp"

#include <gtest/gtest.h>

#include "sim/world/world.hpp"
#include "test_util.hpp"

namespace rlnav {

// Every blocked cell is covered exactly once and no free cell is covered.
static void expect_exact_cover(const GridMap& m, const std::vector<CellRect>& rects, bool unknown_blocks) {
  std::vector<int> cover(m.cells.size(), 0);
  for (const auto& r : rects) {
    ASSERT_GT(r.width, 0);
    ASSERT_GT(r.height, 0);
    for (int y = r.y; y < r.y + r.height; ++y)
      for (int x = r.x; x < r.x + r.width; ++x) {
        ASSERT_TRUE(m.in_bounds(x, y));
        ++cover[static_cast<std::size_t>(m.index({x, y}))];
      }
  }
  for (std::size_t i = 0; i < m.cells.size(); ++i) {
    const bool blocked = m.cells[i] == Cell::Occupied || (unknown_blocks && m.cells[i] == Cell::Unknown);
    ASSERT_EQ(cover[i], blocked ? 1 : 0) << "cell " << i;
  }
}

TEST(WallBoxes, SmallMapExactCover) {
  const GridMap m = parse_ascii_map("###.\n#.##\n####\n", "t");
  const auto r = merge_blocked_cells(m);
  expect_exact_cover(m, r, true);
  EXPECT_LE(r.size(), 4u);
}

TEST(WallBoxes, PaperWorldMergesIntoFewBoxes) {
  const auto w = load_world(test::source_dir() + "/worlds/paper30.yaml");
  const auto r = merge_blocked_cells(w->map);
  expect_exact_cover(w->map, r, true);
  EXPECT_LT(r.size(), 12u);  // 178 blocked cells: border, barrier, two blocks
}

TEST(WallBoxes, RosMapWithUnknownCells) {
  const std::string f = test::testdata_dir() + "/turtlebot3/map/map.yaml";
  if (!std::filesystem::exists(f)) GTEST_SKIP() << "shared testdata absent";
  const GridMap m = load_map(f);
  for (bool unknown : {true, false}) {
    const auto r = merge_blocked_cells(m, unknown);
    expect_exact_cover(m, r, unknown);
    EXPECT_LT(r.size(), m.count(Cell::Occupied) / 2);
  }
}

}  // namespace rlnav
