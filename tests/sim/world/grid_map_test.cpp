#include "sim/world/grid_map.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <functional>

#include "core/error.hpp"
#include "sim/world/world.hpp"
#include "test_util.hpp"

namespace rlnav {

static std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(AsciiMap, CoordinatesAreColumnAndRowFromBottom) {
  const GridMap m = parse_ascii_map("; comment\n#..G\n....\nS..#\n", "t.txt");
  EXPECT_EQ(m.width, 4);
  EXPECT_EQ(m.height, 3);
  EXPECT_EQ(m.at(0, 2), Cell::Occupied);  // top-left '#' is y = 2
  EXPECT_EQ(m.at(3, 0), Cell::Occupied);  // bottom-right
  ASSERT_TRUE(m.start && m.goal);
  EXPECT_EQ(*m.start, (CellXY{0, 0}));
  EXPECT_EQ(*m.goal, (CellXY{3, 2}));
  EXPECT_TRUE(m.free(0, 0));
  EXPECT_FALSE(m.free(-1, 0));
  EXPECT_EQ(m.count(Cell::Free), 10u);
}

TEST(AsciiMap, RaggedRowsNameTheLine) {
  const std::string e = error_of([] { parse_ascii_map("...\n..\n", "r.txt"); });
  EXPECT_NE(e.find("r.txt:2"), std::string::npos) << e;
}

TEST(AsciiMap, UnknownCharacterNamesLineAndColumn) {
  const std::string e = error_of([] { parse_ascii_map("...\n.x.\n", "u.txt"); });
  EXPECT_NE(e.find("u.txt:2"), std::string::npos) << e;
  EXPECT_NE(e.find("column 2"), std::string::npos) << e;
}

// A UTF-8 byte order mark before the first row (Windows editors write one) is not three cells;
// elsewhere a non-ASCII byte is named by its value, not printed raw.
TEST(AsciiMap, AByteOrderMarkIsSkippedAndOtherBytesNamedByValue) {
  const GridMap a = parse_ascii_map("\xEF\xBB\xBF#..G\nS..#\n", "b.txt"), b = parse_ascii_map("#..G\nS..#\n", "b.txt");
  EXPECT_EQ(a.width, 4);
  EXPECT_EQ(a.cells, b.cells);
  const std::string e = error_of([] { parse_ascii_map("#..G\nS.\xEF#\n", "u.txt"); });
  EXPECT_NE(e.find("u.txt:2: column 3"), std::string::npos) << e;
  EXPECT_EQ(e.find('\xEF'), std::string::npos) << e;
}

TEST(AsciiMap, EmptyAndDuplicateStart) {
  EXPECT_THROW(parse_ascii_map("; only comments\n", "e.txt"), InputError);
  EXPECT_THROW(parse_ascii_map("S.S\n", "d.txt"), InputError);
  EXPECT_THROW(parse_ascii_map("...\n\n...\n", "b.txt"), InputError);
}

TEST(AsciiMap, CellCentresInMetres) {
  GridMap m = parse_ascii_map("...\n...\n", "t.txt");
  m.resolution = 0.25;
  EXPECT_DOUBLE_EQ(m.center_x(2), 0.625);
  EXPECT_EQ(m.cell_at(0.625, 0.3), (CellXY{2, 1}));
}

class RosMap : public ::testing::Test {
 protected:
  std::filesystem::path d;
  void SetUp() override { d = test::temp_dir(); }
  std::string yaml(const std::string& extra = "", const std::string& image = "m.pgm") {
    return test::write(d / "m.yaml", "image: " + image +
                                         "\nresolution: 0.1\norigin: [-1.0, -2.0, 0.0]\nnegate: 0\n"
                                         "occupied_thresh: 0.65\nfree_thresh: 0.196\n" + extra);
  }
};

TEST_F(RosMap, TrinaryInterpretationP5) {
  // 3x2 image, top row first: 0 (occupied), 254 (free), 205 (unknown) / 255, 100, 50.
  std::string px = "P5\n# c\n3 2\n255\n";
  for (int v : {0, 254, 205, 255, 100, 50}) px.push_back(static_cast<char>(v));
  test::write(d / "m.pgm", px);
  const GridMap m = load_ros_map(yaml());
  ASSERT_EQ(m.width, 3);
  ASSERT_EQ(m.height, 2);
  EXPECT_EQ(m.at(0, 1), Cell::Occupied);
  EXPECT_EQ(m.at(1, 1), Cell::Free);
  EXPECT_EQ(m.at(2, 1), Cell::Unknown);  // p = 0.196 exactly is not < free_thresh
  EXPECT_EQ(m.at(0, 0), Cell::Free);
  EXPECT_EQ(m.at(1, 0), Cell::Unknown);   // p = 0.61
  EXPECT_EQ(m.at(2, 0), Cell::Occupied);  // p = 0.80
  EXPECT_DOUBLE_EQ(m.origin_x, -1.0);
  EXPECT_DOUBLE_EQ(m.center_y(0), -1.95);
}

TEST_F(RosMap, NegateAndP2) {
  test::write(d / "m.pgm", "P2\n2 1\n255\n0 255\n");
  const GridMap m = load_ros_map(test::write(
      d / "n.yaml", "image: m.pgm\nresolution: 0.1\norigin: [0, 0, 0]\nnegate: 1\noccupied_thresh: 0.65\nfree_thresh: 0.196\n"));
  EXPECT_EQ(m.at(0, 0), Cell::Free);      // negate: p = v / 255 = 0
  EXPECT_EQ(m.at(1, 0), Cell::Occupied);  // p = 1
}

TEST_F(RosMap, BadHeaderAndTruncatedData) {
  test::write(d / "m.pgm", "P7\n2 2\n255\n");
  EXPECT_NE(error_of([&] { load_ros_map(yaml()); }).find("magic"), std::string::npos);
  test::write(d / "m.pgm", std::string("P5\n3 3\n255\n") + "abc");
  EXPECT_NE(error_of([&] { load_ros_map(yaml()); }).find("truncated"), std::string::npos);
  test::write(d / "m.pgm", "P2\n2 2\n255\n1 2 3\n");
  EXPECT_NE(error_of([&] { load_ros_map(yaml()); }).find("truncated"), std::string::npos);
  test::write(d / "m.pgm", "P5\n2 x\n255\n");
  EXPECT_NE(error_of([&] { load_ros_map(yaml()); }).find("header"), std::string::npos);
}

// A header promising a huge image is refused before anything is allocated for it, and an image
// error names the chain: the world, the map YAML, then the image.
TEST_F(RosMap, HeaderSizesAreCheckedFirstAndErrorsNameTheChain) {
  test::write(d / "m.pgm", "P5\n5000 5000\n255\n" + std::string(16, 'x'));
  const std::string big = error_of([&] { load_ros_map(yaml()); });
  EXPECT_NE(big.find("the header promises 5000 x 5000 pixels, the file has 16 bytes"), std::string::npos) << big;
  test::write(d / "m.pgm", "P5\n20000 2\n255\n");
  EXPECT_NE(error_of([&] { load_ros_map(yaml()); }).find("exceeds the limit"), std::string::npos);
  test::write(d / "m.pgm", "P7\n2 2\n255\n");
  const std::string m = yaml();
  const std::string w = test::write(d / "w.yaml", "map: m.yaml\nstart: {cell: [0, 0]}\ngoal: {cell: [1, 1]}\n");
  const std::string chain = error_of([&] { load_map(w.substr(0, 0) + m); });
  EXPECT_EQ(chain.rfind(m + ": image " + (d / "m.pgm").string() + ": bad PGM header", 0), 0u) << chain;
  EXPECT_NE(error_of([&] { load_world(w); }).find("w.yaml:1: key 'map': " + m + ": image "), std::string::npos)
      << error_of([&] { load_world(w); });
}

TEST(AsciiMap, SizesAreCheckedBeforeAllocatingAndBytesArePrintable) {
  // A first row of 100,000 cells and a second of one: refused as ragged before any grid exists.
  EXPECT_NE(error_of([] { parse_ascii_map(std::string(100000, '.') + "\n.\n", "m.txt"); }).find("m.txt:2: row has 1 cells"),
            std::string::npos);
  EXPECT_NE(error_of([] { parse_ascii_map(std::string(20000, '.') + "\n", "m.txt"); }).find("exceeds the limit"),
            std::string::npos);
  // A byte order mark is skipped at the start (AByteOrderMarkIsSkipped...), named by value elsewhere.
  EXPECT_NE(error_of([] { parse_ascii_map("..\xef\xbb\xbf\n", "m.txt"); }).find("unknown character byte 0xEF"),
            std::string::npos);
}

TEST_F(RosMap, BadYamlValues) {
  test::write(d / "m.pgm", "P2\n1 1\n255\n0\n");
  EXPECT_THROW(load_ros_map(yaml("mode: scale\n")), InputError);
  EXPECT_THROW(load_ros_map(yaml("extra_key: 1\n")), InputError);
  EXPECT_THROW(load_ros_map(yaml("", "missing.pgm")), InputError);
  test::write(d / "bad.yaml", "image: m.pgm\nresolution: -0.1\norigin: [0, 0, 0]\nnegate: 0\n"
                              "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
  EXPECT_NE(error_of([&] { load_ros_map((d / "bad.yaml").string()); }).find("resolution"), std::string::npos);
  // An origin at 1e300 put the robot where nothing works: bounded.
  test::write(d / "far.yaml", "image: m.pgm\nresolution: 0.1\norigin: [1e300, 0, 0]\nnegate: 0\n"
                              "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
  const std::string far = error_of([&] { load_ros_map((d / "far.yaml").string()); });
  EXPECT_NE(far.find("'origin': must lie within 1000000 m"), std::string::npos) << far;
  test::write(d / "near.yaml", "image: m.pgm\nresolution: 0.1\norigin: [-999999, 1000, 0]\nnegate: 0\n"
                               "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
  EXPECT_NO_THROW(load_ros_map((d / "near.yaml").string()));
}

TEST(RosMapReal, TurtleBot3MapLoads) {
  const std::string f = test::testdata_dir() + "/turtlebot3/map/map.yaml";
  if (!std::filesystem::exists(f)) GTEST_SKIP() << "shared testdata absent";
  const GridMap m = load_map(f);
  EXPECT_EQ(m.width, 384);
  EXPECT_EQ(m.height, 384);
  EXPECT_DOUBLE_EQ(m.resolution, 0.05);
  EXPECT_GT(m.count(Cell::Free), 1000u);
  EXPECT_GT(m.count(Cell::Occupied), 100u);
  EXPECT_GT(m.count(Cell::Unknown), 1000u);
}

TEST(LoadMap, UnknownExtension) { EXPECT_THROW(load_map("x.png"), InputError); }

}  // namespace rlnav
