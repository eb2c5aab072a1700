#include "sim/gen/barn.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <set>

#include "core/error.hpp"
#include "core/fs.hpp"
#include "sim/world/world.hpp"
#include "test_util.hpp"

namespace rlnav {
namespace {

namespace fs = std::filesystem;

void add(SdfWorld& w, double x, double y) {
  w.cylinders.push_back({"unit_cylinder_" + std::to_string(w.cylinders.size()), x, y, 0, 0.075, 1, 10});
}
void add_field(SdfWorld& w, int r, int c) { add(w, -4.425 + 0.15 * r, 5.175 + 0.15 * c); }

// BARN's layout (README there): the U-shaped containment, the field's solid rows 0 and 29, and
// two blobs as the writer leaves them: a 3 x 3 without its centre, a 5 x 5 without its 3 x 3 core.
SdfWorld synthetic() {
  SdfWorld w;
  for (int r = 0; r < 30; ++r) add(w, -4.425 + 0.15 * r, 0.075);
  for (int k = 0; k < 33; ++k) add(w, -4.425, 0.225 + 0.15 * k), add(w, -0.075, 0.225 + 0.15 * k);
  for (int c = 0; c < 30; ++c) add_field(w, 0, c), add_field(w, 29, c);
  for (int r = 4; r <= 6; ++r)
    for (int c = 10; c <= 12; ++c)
      if (r != 5 || c != 11) add_field(w, r, c);
  for (int r = 20; r <= 24; ++r)
    for (int c = 10; c <= 14; ++c)
      if (r == 20 || r == 24 || c == 10 || c == 14) add_field(w, r, c);
  return w;
}

NpyArray straight_path(int row) {
  NpyArray a;
  a.shape = {30, 2};
  for (int c = 0; c < 30; ++c) a.data.push_back(row), a.data.push_back(c);
  return a;
}

std::string error_of(const SdfWorld& w, const NpyArray& p, double inflate_m = 0.155) {
  try {
    barn_world(w, "w.world", p, "p.npy", BarnLayout::Arena, inflate_m, 0.22, 3);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Barn, ArenaIsBarnsTaskInBarnsFrame) {
  const BarnWorld b = barn_world(synthetic(), "w.world", straight_path(15), "p.npy", BarnLayout::Arena, 0.155, 0.22, 3);
  const GridMap& m = b.map;
  EXPECT_EQ(m.width, 50);
  EXPECT_EQ(m.height, 100);
  EXPECT_DOUBLE_EQ(m.resolution, 0.15);
  EXPECT_NEAR(m.origin_x, -6.0, 1e-12);
  EXPECT_NEAR(m.origin_y, 0.0, 1e-12);
  // Every cylinder's centre is a blocked cell's centre.
  for (const SdfCylinder& c : synthetic().cylinders) {
    const CellXY k = m.cell_at(c.x, c.y);
    ASSERT_FALSE(m.free(k)) << c.x << " " << c.y;
    EXPECT_NEAR(m.center_x(k.x), c.x, 1e-9);
    EXPECT_NEAR(m.center_y(k.y), c.y, 1e-9);
  }
  // The 3 x 3's centre filled; the 5 x 5's hollow core stays free (enclosed, unreachable).
  EXPECT_EQ(b.filled, 1);
  EXPECT_FALSE(m.free(m.cell_at(-4.425 + 0.15 * 5, 5.175 + 0.15 * 11)));
  EXPECT_TRUE(m.free(m.cell_at(-4.425 + 0.15 * 22, 5.175 + 0.15 * 12)));
  EXPECT_TRUE(m.free(m.cell_at(-4.425 + 0.15 * 8, 5.175 + 0.15 * 12)));
  // The closing wall (the back wall is its first row), the side walls, the field's rows, the blobs.
  EXPECT_EQ(m.count(Cell::Occupied), 2 * 50 + 2 * 98 + 2 * 33 + 2 * 30 + 8 + 16 + 1u);
  // Start and goal: BARN's start lies on a cell corner, its goal on an edge; the cells above and right of them.
  EXPECT_NEAR(m.center_x(m.start->x), -2.175, 1e-9);
  EXPECT_NEAR(m.center_y(m.start->y), 3.075, 1e-9);
  EXPECT_NEAR(m.center_x(m.goal->x), -2.175, 1e-9);
  EXPECT_NEAR(m.center_y(m.goal->y), 12.975, 1e-9);
  EXPECT_DOUBLE_EQ(b.goal_radius, 1.0);
  EXPECT_NEAR(b.start_yaw, 1.5707963, 1e-6);
  // Open beyond the field: a straight route up the middle, 66 cells, within the containment's walls.
  EXPECT_NEAR(b.route_m, 66 * 0.15, 1e-9);
  EXPECT_EQ(b.time_limit_s, 140);  // 3 x 9.9 m / 0.22 m/s = 135 s, in tens
  // BARN's path on the field alone, for its metrics.
  EXPECT_EQ(b.field.width, 30);
  EXPECT_EQ(b.field_path.front(), (CellXY{15, 0}));
  EXPECT_EQ(b.path.front(), (CellXY{25, 34}));
}

TEST(Barn, FieldLayoutRunsThePathBetweenAprons) {
  const BarnWorld b = barn_world(synthetic(), "w.world", straight_path(15), "p.npy", BarnLayout::Field, 0.155, 0.22, 3);
  const GridMap& m = b.map;
  EXPECT_EQ(m.width, 30);
  EXPECT_EQ(m.height, 30 + 2 * (kBarnFieldApronCells + 1));
  EXPECT_NEAR(m.origin_x, -4.5, 1e-12);
  EXPECT_NEAR(m.center_y(kBarnFieldApronCells + 1), 5.175, 1e-9);  // field column 0
  EXPECT_EQ(*m.start, (CellXY{15, kBarnFieldApronCells + 1}));
  EXPECT_EQ(*m.goal, (CellXY{15, kBarnFieldApronCells + 30}));
  for (int y = 1; y <= kBarnFieldApronCells; ++y) EXPECT_TRUE(m.free(15, y));
  for (int x = 0; x < 30; ++x) {
    EXPECT_FALSE(m.free(x, 0));
    EXPECT_FALSE(m.free(x, m.height - 1));
  }
  for (int y = 0; y < m.height; ++y) {
    EXPECT_FALSE(m.free(0, y));
    EXPECT_FALSE(m.free(29, y));
  }
  EXPECT_DOUBLE_EQ(b.goal_radius, kBarnFieldGoalRadiusM);
}

TEST(Barn, BadInputNamesTheFileModelAndCell) {
  SdfWorld off = synthetic();
  off.cylinders[100].x += 0.01;
  EXPECT_NE(error_of(off, straight_path(15)).find("w.world: line 10: model 'unit_cylinder_100' at (-4.415"), std::string::npos)
      << error_of(off, straight_path(15));
  EXPECT_NE(error_of(off, straight_path(15)).find("off BARN's 0.15 m lattice"), std::string::npos);
  SdfWorld wide = synthetic();
  wide.cylinders[3].radius = 0.1;
  EXPECT_NE(error_of(wide, straight_path(15)).find("model 'unit_cylinder_3' has radius 0.1 m"), std::string::npos);
  SdfWorld far = synthetic();
  add(far, -2.175, 12.075);
  EXPECT_NE(error_of(far, straight_path(15)).find("is outside BARN's arena"), std::string::npos);
  NpyArray flat = straight_path(15);
  flat.shape = {60};
  EXPECT_NE(error_of(synthetic(), flat).find("p.npy: a path must have shape (n, 2)"), std::string::npos);
  EXPECT_NE(error_of(synthetic(), straight_path(5)).find("p.npy: path cell 10 (5, 10) is blocked in w.world"), std::string::npos)
      << error_of(synthetic(), straight_path(5));
  NpyArray out = straight_path(15);
  out.data[7] = 30;
  EXPECT_NE(error_of(synthetic(), out).find("path cell 3 (15, 30) is outside the 30 x 30 field"), std::string::npos);
  SdfWorld closed = synthetic();
  for (int r = 1; r < 29; ++r) add_field(closed, r, 2);
  EXPECT_NE(error_of(closed, straight_path(15), 0.155).find("p.npy: path cell 2 (15, 2) is blocked"), std::string::npos);
  EXPECT_NE(error_of(synthetic(), straight_path(0)).find("p.npy: path cell 0 (0, 0) is blocked"), std::string::npos);
  try {  // a path along the solid edge, with no cylinders there (found by fuzz_npy)
    barn_world(SdfWorld{}, "w.world", straight_path(29), "p.npy", BarnLayout::Field, 0.155, 0.22, 3);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("p.npy: path cell 0 (29, 0) lies on the field's solid edge (rows 0 and 29)"),
              std::string::npos) << e.what();
  }
  SdfWorld on_start = synthetic();
  add(on_start, -2.175, 3.075);
  EXPECT_NE(error_of(on_start, straight_path(15)).find("w.world: a cylinder stands on BARN's start (-2.25, 3)"), std::string::npos);
  EXPECT_NE(error_of(synthetic(), straight_path(15), 2.0).find("no route from start to goal for a robot of radius 2 m"),
            std::string::npos);
}

// The files as every command reads them: the map_server map in BARN's frame, start and goal.
TEST(Barn, WrittenFilesLoadAsTheSameWorld) {
  const BarnWorld b = barn_world(synthetic(), "w.world", straight_path(15), "p.npy", BarnLayout::Arena, 0.155, 0.22, 3);
  const fs::path d = test::temp_dir();
  fs::create_directories(d / "maps");
  write_file_atomic(d / "maps" / "world_7.pgm", pgm_image(b.map));
  write_file_atomic(d / "maps" / "world_7.yaml", map_server_yaml(b.map, "world_7.pgm"));
  write_file_atomic(d / "world_7.yaml", barn_world_yaml(b, 7, BarnLayout::Arena, "maps/world_7.yaml", ""));
  const auto w = load_world((d / "world_7.yaml").string());
  EXPECT_EQ(w->map.cells, b.map.cells);
  EXPECT_NEAR(w->map.origin_x, -6.0, 1e-12);
  EXPECT_EQ(w->start, *b.map.start);
  EXPECT_EQ(w->goal, *b.map.goal);
  EXPECT_NEAR(w->start_yaw, b.start_yaw, 1e-6);
  EXPECT_DOUBLE_EQ(w->goal_radius, 1.0);
  EXPECT_DOUBLE_EQ(w->time_limit_s, b.time_limit_s);
}

TEST(Barn, SplitsAreThePublishedLists) {
  const auto ch = barn_challenge_50(), te = barn_ros_jackal_test_50(), tr = barn_ros_jackal_train_250();
  ASSERT_EQ(ch.size(), 50u);
  EXPECT_EQ(ch[1], 6);
  EXPECT_EQ(ch.back(), 294);
  ASSERT_EQ(te.size(), 50u);
  EXPECT_EQ(te.front(), 250);
  EXPECT_EQ(te.back(), 48);
  ASSERT_EQ(tr.size(), 250u);
  std::set<int> all(te.begin(), te.end());
  EXPECT_EQ(all.size(), 50u);
  for (int i : tr) EXPECT_TRUE(all.insert(i).second) << i;
  EXPECT_EQ(all.size(), 300u);
  EXPECT_EQ(*all.rbegin(), 299);
}

// The published worlds: what the README there measured, and a route for the Burger in every one.
TEST(Barn, ImportsEveryPublishedWorld) {
  const std::string dir = test::testdata_dir() + "/barn";
  if (!fs::exists(dir + "/worlds")) GTEST_SKIP() << "shared testdata absent: " << dir;
  int with_holes = 0, most = 0;
  double lo = 1e9, hi = 0, sum = 0;
  for (int i = 0; i < 300; ++i) {
    const std::string n = std::to_string(i);
    const std::string sf = dir + "/worlds/world_" + n + ".world", pf = dir + "/path_files/path_" + n + ".npy";
    const BarnWorld b = barn_world(load_sdf_world(sf), sf, load_npy(pf), pf, BarnLayout::Field, 0.155, 0.22, 3);
    with_holes += b.filled > 0;
    most = std::max(most, b.filled);
    lo = std::min(lo, b.barn_path_m);
    hi = std::max(hi, b.barn_path_m);
    sum += b.barn_path_m;
    EXPECT_EQ(b.field_path.front().y, 0) << i;
    EXPECT_EQ(b.field_path.back().y, 29) << i;
  }
  EXPECT_EQ(with_holes, 166);
  EXPECT_EQ(most, 7);
  EXPECT_NEAR(lo, 10.05, 0.005);
  EXPECT_NEAR(hi, 13.74, 0.005);
  EXPECT_NEAR(sum / 300, 11.42, 0.005);
}

}  // namespace
}  // namespace rlnav
