#include "sim/world/world.hpp"

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "test_util.hpp"

namespace rlnav {

class WorldFile : public ::testing::Test {
 protected:
  std::filesystem::path d;
  void SetUp() override {
    d = test::temp_dir();
    test::write(d / "m.txt", "S....\n.###.\n....G\n");
  }
  std::string world(const std::string& body) { return test::write(d / "w.yaml", body); }
  std::string error_of(const std::string& body) {
    try {
      load_world(world(body));
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  }
};

TEST_F(WorldFile, DefaultsFromMapLetters) {
  const auto w = load_world(world("map: m.txt\ncell_size: 0.5\n"));
  EXPECT_EQ(w->start, (CellXY{0, 2}));
  EXPECT_EQ(w->goal, (CellXY{4, 0}));
  EXPECT_DOUBLE_EQ(w->map.resolution, 0.5);
  EXPECT_EQ(w->max_steps, 400);
}

TEST_F(WorldFile, ExplicitPlacesCellAndXy) {
  const auto w = load_world(world("map: m.txt\ncell_size: 0.5\nstart: {cell: [0, 0], yaw: 1.5}\n"
                                  "goal: {xy: [2.2, 1.3]}\nmax_steps: 50\n"
                                  "dynamic_obstacles:\n  - {speed_ratio: 0.5, waypoints: [[1, 2], [4, 2]], loop: false}\n"));
  EXPECT_EQ(w->start, (CellXY{0, 0}));
  EXPECT_DOUBLE_EQ(w->start_yaw, 1.5);
  EXPECT_EQ(w->goal, (CellXY{4, 2}));
  ASSERT_EQ(w->dynamic_obstacles.size(), 1u);
  EXPECT_FALSE(w->dynamic_obstacles[0].loop);
}

TEST_F(WorldFile, PhysicsSteps) {
  const auto def = load_world(world("map: m.txt\ncell_size: 0.5\n"));
  EXPECT_DOUBLE_EQ(def->physics_dt, 1.0 / 50);
  EXPECT_DOUBLE_EQ(def->control_dt, 0.1);
  EXPECT_EQ(def->substeps, 5);
  const auto w = load_world(world("map: m.txt\ncell_size: 0.5\nphysics: {rate_hz: 500, control_dt: 0.05}\n"));
  EXPECT_EQ(w->substeps, 25);
  EXPECT_NE(error_of("map: m.txt\ncell_size: 1\nphysics: {rate_hz: 240, control_dt: 0.01}\n").find("whole multiple"),
            std::string::npos);
  EXPECT_NE(error_of("map: m.txt\ncell_size: 1\nphysics: {rate_hz: 0}\n").find("rate_hz"), std::string::npos);
  EXPECT_NE(error_of("map: m.txt\ncell_size: 1\nphysics: {control_dt: -1}\n").find("control_dt"), std::string::npos);
  EXPECT_NE(error_of("map: m.txt\ncell_size: 1\nphysics: {dt: 0.1}\n").find("unknown key 'physics.dt'"), std::string::npos);
  EXPECT_NE(error_of("map: m.txt\ncell_size: 1\nrobot: none.urdf\n").find("none.urdf"), std::string::npos);
}

TEST_F(WorldFile, ValidationErrors) {
  EXPECT_NE(error_of("map: m.txt\n").find("cell_size"), std::string::npos);
  EXPECT_NE(error_of("map: m.txt\ncell_size: 0\n").find("must be in [0.001, 1000] metres"), std::string::npos);
  // A denormal is a number out of range, not "not a number"; a number beyond double's range says so.
  EXPECT_NE(error_of("map: m.txt\ncell_size: 1e-310\n").find("'cell_size': must be in [0.001, 1000] metres, got 1e-310"),
            std::string::npos)
      << error_of("map: m.txt\ncell_size: 1e-310\n");
  EXPECT_NE(error_of("map: m.txt\ncell_size: 1e999\n").find("'1e999' (out of range"), std::string::npos);
  EXPECT_NE(error_of("map: m.txt\ncell_size: 0x10\n").find("(not a number)"), std::string::npos);
  EXPECT_NE(error_of("map: m.txt\ncell_size: 1\ngoal_radius: 4.9e-324\n").find("'goal_radius': must be in"), std::string::npos);
  EXPECT_NE(error_of("map: m.txt\ncell_size: .nan\n").find("finite"), std::string::npos);
  EXPECT_NE(error_of("map: m.txt\ncell_size: 1\nstart: {cell: [9, 9]}\n").find("outside"), std::string::npos);
  EXPECT_NE(error_of("map: m.txt\ncell_size: 1\ngoal: {cell: [1, 1]}\n").find("not a free cell"), std::string::npos);
  EXPECT_NE(error_of("map: m.txt\ncell_size: 1\ncolour: red\n").find("unknown key 'colour'"), std::string::npos);
  EXPECT_NE(error_of("map: m.txt\ncell_size: 1\ndynamic_obstacles:\n  - {radius: 1e300, waypoints: [[1, 2], [4, 2]]}\n")
                .find("must be in (0, 100] metres, got 1e+300"),
            std::string::npos)
      << error_of("map: m.txt\ncell_size: 1\ndynamic_obstacles:\n  - {radius: 1e300, waypoints: [[1, 2], [4, 2]]}\n");
  EXPECT_NE(error_of("map: m.txt\ncell_size: 1\ndynamic_obstacles:\n  - {height: 1e300, speed_ratio: 0.5, waypoints: [[1, 2]]}\n")
                .find("'dynamic_obstacles[0].height': must be in (0, 100] metres"),
            std::string::npos);
  EXPECT_NE(error_of("map: m.txt\ncell_size: 1\nstart: {cell: [1, 1], yaw: 1e300}\n").find("'start.yaw': must be in ["),
            std::string::npos);
  EXPECT_NE(error_of("map: m.txt\ncell_size: [1]\n").find("cell_size"), std::string::npos);
  EXPECT_NE(error_of("map: nope.txt\ncell_size: 1\n").find("nope.txt"), std::string::npos);
  EXPECT_NE(error_of("map: m.txt\ncell_size: 1\ndynamic_obstacles:\n  - {speed_ratio: 0.5, waypoints: [[2, 1]]}\n")
                .find("waypoints[0]"),
            std::string::npos);
  EXPECT_NE(error_of("map: m.txt\ncell_size: 1\ndynamic_obstacles:\n  - {speed_ratio: 1.5, waypoints: [[0, 1]]}\n")
                .find("speed_ratio"),
            std::string::npos);
  EXPECT_NE(error_of("map: m.txt\ncell_size: 1\ndynamic_obstacles:\n  - {speed_ratio: 0.5, waypoints: [[0, 2], [4, 2]], wobble: 1}\n")
                .find("wobble"),
            std::string::npos);
  EXPECT_NE(error_of("map: m.txt\ncell_size: 1\nstart: {cell: [0, 0], xy: [0, 0]}\n").find("exactly one"),
            std::string::npos);
}

// Episode lengths have a documented maximum, in control steps, whichever way they are given.
TEST_F(WorldFile, EpisodeLengthsAreBounded) {
  EXPECT_NE(error_of("map: m.txt\ncell_size: 1\nmax_steps: 2000000\n").find("max_steps': must be in 1..1000000"),
            std::string::npos);
  EXPECT_NE(error_of("map: m.txt\ncell_size: 1\ntime_limit_s: 1000000\n").find("10000000 control steps; the limit is 1000000"),
            std::string::npos);
  EXPECT_NE(error_of("map: m.txt\ncell_size: 1\ntime_limit_s: 2000\nphysics: {rate_hz: 1000, control_dt: 0.001}\n")
                .find("2000000 control steps; the limit is 1000000"),
            std::string::npos);
  EXPECT_EQ(error_of("map: m.txt\ncell_size: 1\nmax_steps: 1000000\ntime_limit_s: 100000\n"), "");
}

// Found by tests/fuzz/fuzz_world: a cell coordinate beyond int was cast first (undefined, and the
// message showed the wrapped value). Now the value given is named; far-off metres too.
TEST_F(WorldFile, HugeCellCoordinatesAreNamedNotWrapped) {
  const std::string e = error_of("map: m.txt\ncell_size: 0.25\nstart: {cell: [2222222222221, 1], yaw: 1.57}\n");
  EXPECT_NE(e.find("cell 2222222222221 is outside any map"), std::string::npos) << e;
  EXPECT_NE(error_of("map: m.txt\ncell_size: 1\ngoal: {xy: [1.0e300, 0]}\n").find("outside"), std::string::npos);
  EXPECT_NE(error_of("map: m.txt\ncell_size: 1\ndynamic_obstacles:\n  - {speed_ratio: 0.5, waypoints: [[1.0e12, 0]]}\n")
                .find("[1e+12, 0] is outside the map"),
            std::string::npos);
}

TEST_F(WorldFile, ClosingLoopSegmentThroughWallIsRejected) {
  test::write(d / "m3.txt", "S...\n.#..\n...G\n");
  // (0, 2) -> (2, 2) -> (2, 0) is clear, but closing back (2, 0) -> (0, 2) passes (1, 1).
  const std::string body = "map: m3.txt\ncell_size: 1\ngoal: {cell: [3, 0]}\ndynamic_obstacles:\n"
                           "  - {speed_ratio: 0.5, waypoints: [[0, 2], [2, 2], [2, 0]], loop: true}\n";
  EXPECT_NE(error_of(body).find("closing segment"), std::string::npos) << error_of(body);
  std::string open = body;
  open.replace(open.find("loop: true"), 10, "loop: false");
  EXPECT_EQ(error_of(open), "");
}

TEST_F(WorldFile, WaypointSegmentThroughWallIsRejected) {
  test::write(d / "m2.txt", "S...\n.##.\n...G\n");
  const std::string e = [&] {
    try {
      load_world(world("map: m2.txt\ncell_size: 1\ndynamic_obstacles:\n  - {speed_ratio: 0.5, waypoints: [[0, 1], [3, 1]]}\n"));
    } catch (const InputError& ex) {
      return std::string(ex.what());
    }
    return std::string();
  }();
  EXPECT_NE(e.find("crosses a blocked cell"), std::string::npos) << e;
}

TEST(World, PaperWorldLoads) {
  const auto w = load_world(test::source_dir() + "/worlds/paper30.yaml");
  EXPECT_EQ(w->map.width, 30);
  EXPECT_EQ(w->map.height, 30);
  EXPECT_EQ(w->start, (CellXY{2, 2}));
  EXPECT_EQ(w->goal, (CellXY{26, 2}));
  ASSERT_EQ(w->dynamic_obstacles.size(), 1u);
  EXPECT_LT(w->dynamic_obstacles[0].speed_ratio, 1.0);
}

TEST(LineCells, EightConnectedAndInclusive) {
  const auto c = line_cells({0, 0}, {3, 1});
  ASSERT_EQ(c.size(), 4u);
  EXPECT_EQ(c.front(), (CellXY{0, 0}));
  EXPECT_EQ(c.back(), (CellXY{3, 1}));
  for (std::size_t i = 1; i < c.size(); ++i) {
    EXPECT_LE(std::abs(c[i].x - c[i - 1].x), 1);
    EXPECT_LE(std::abs(c[i].y - c[i - 1].y), 1);
  }
}

// A folder is its .yaml worlds by name; a .txt list its entries relative to the list, in its
// order, comments and blank lines skipped; anything else itself.
TEST(WorldList, FoldersAndListsExpand) {
  const auto d = test::temp_dir();
  test::write(d / "f" / "b.yaml", "x");
  test::write(d / "f" / "a.yaml", "x");
  test::write(d / "f" / "a.txt", "x");
  test::write(d / "f" / "l" / "s.txt", "# split\r\n../b.yaml\r\n\n\t../a.yaml\n" + (d / "f" / "a.yaml").string() + "\n");
  const std::string f = (d / "f").string();
  EXPECT_EQ(expand_world_arg(f), (std::vector<std::string>{f + "/a.yaml", f + "/b.yaml"}));
  EXPECT_EQ(expand_world_arg(f + "/l/s.txt"),
            (std::vector<std::string>{f + "/l/../b.yaml", f + "/l/../a.yaml", f + "/a.yaml"}));
  EXPECT_EQ(read_world_list(f + "/l/s.txt"), (std::vector<std::string>{"../b.yaml", "../a.yaml", f + "/a.yaml"}));
  EXPECT_EQ(expand_world_arg(f + "/a.yaml"), (std::vector<std::string>{f + "/a.yaml"}));
  test::write(d / "f" / "l" / "bad.txt", "../a.yaml\n../l\n");
  try {
    read_world_list(f + "/l/bad.txt");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.txt: line 2: " + f + "/l/../l is a folder, not a world file"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(folder_worlds(f + "/l"), InputError);
}

}  // namespace rlnav

