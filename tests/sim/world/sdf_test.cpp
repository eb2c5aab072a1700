#include "sim/world/sdf.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "core/error.hpp"
#include "core/fs.hpp"
#include "test_util.hpp"

namespace rlnav {
namespace {

std::string cylinder(const std::string& name, const std::string& pose, const std::string& radius = "0.075") {
  return "    <model name='" + name + "'>\n      <static>1</static>\n      <pose frame=''>" + pose +
         "</pose>\n      <link name='link'>\n        <collision name='collision'>\n          <geometry>\n"
         "            <cylinder>\n              <radius>" + radius + "</radius>\n              <length>1</length>\n"
         "            </cylinder>\n          </geometry>\n        </collision>\n        <visual name='visual'>\n"
         "          <geometry><cylinder><radius>9</radius><length>9</length></cylinder></geometry>\n"
         "        </visual>\n      </link>\n    </model>\n";
}

const std::string kGround =
    "    <model name='ground_plane'>\n      <static>1</static>\n      <link name='link'>\n"
    "        <collision name='collision'><geometry><plane><normal>0 0 1</normal><size>100 100</size></plane></geometry>"
    "</collision>\n      </link>\n    </model>\n";

std::string world(const std::string& models, const std::string& state = "") {
  return "<?xml version='1.0'?>\n<sdf version='1.6'>\n  <world name='default'>\n    <!-- <model name='x'> -->\n" + models +
         state + "  </world>\n</sdf>\n";
}

std::string error_of(const std::string& text) {
  try {
    parse_sdf_world(text, "w.world");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Sdf, ReadsTheModelDefinitionsNotTheState) {
  // The state section repeats the poses (elsewhere, here): only the definitions count.
  const std::string state =
      "    <state world_name='default'>\n      <model name='unit_cylinder_0'><pose>5 5 0 0 0 0</pose></model>\n";
  const std::string text = world(kGround + cylinder("unit_cylinder_0", "-0.075 0.075 0 0 -0 0") +
                                     cylinder("unit_cylinder_1", " -4.425\t5.175 0.5 0 0 1.2 "),
                                 state);
  // The state is the last thing read: a file cut inside it is still fine.
  const SdfWorld w = parse_sdf_world(text, "w.world");
  ASSERT_EQ(w.cylinders.size(), 2u);
  EXPECT_EQ(w.planes, 1);
  EXPECT_EQ(w.cylinders[0].model, "unit_cylinder_0");
  EXPECT_DOUBLE_EQ(w.cylinders[0].x, -0.075);
  EXPECT_DOUBLE_EQ(w.cylinders[0].y, 0.075);
  EXPECT_DOUBLE_EQ(w.cylinders[0].radius, 0.075);  // the collision's, not the visual's 9
  EXPECT_DOUBLE_EQ(w.cylinders[0].length, 1);
  EXPECT_EQ(w.cylinders[0].line, 11);
  EXPECT_DOUBLE_EQ(w.cylinders[1].x, -4.425);
  EXPECT_DOUBLE_EQ(w.cylinders[1].z, 0.5);
  // Without a state section the whole file is read.
  EXPECT_EQ(parse_sdf_world(world(cylinder("a", "1 2 0 0 0 0")), "w").cylinders.size(), 1u);
}

TEST(Sdf, EveryMalformationNamesTheFileLineAndModel) {
  const std::string c = cylinder("c", "1 2 0 0 0 0");
  const std::pair<std::string, std::string> cases[] = {
      {world(cylinder("c", "1 2 0 0 0")), "w.world: line 7: model 'c': a <pose> needs six numbers (x y z roll pitch yaw), got 5"},
      {world(cylinder("c", "1 2 0 0 0 0 7")), "line 7: model 'c': a <pose> of more than six numbers"},
      {world(cylinder("c", "1 two 0 0 0 0")), "line 7: model 'c': pose value 'two' is not a number"},
      {world(cylinder("c", "1 2 0 0.3 0 0")), "line 5: model 'c': a tilted cylinder"},
      {world(cylinder("c", "1e9 2 0 0 0 0")), "line 5: model 'c': its pose is not within 1e6"},
      {world(cylinder("c", "1 2 0 0 0 0", "-1")), "line 12: model 'c': cylinder radius must be in (0, 1e6] metres, got -1"},
      {world(cylinder("c", "1 2 0 0 0 0", "")), "model 'c': cylinder radius '' is"},
      {world("    <model name='b'><pose>0 0 0 0 0 0</pose><link name='l'><collision name='c'><geometry><box><size>1 1 1</size>"
             "</box></geometry></collision></link></model>\n"),
       "line 5: model 'b': <box> collision geometry is not read (only cylinders and planes)"},
      {world("    <model name='o'><model name='i'></model></model>\n"), "line 5: model 'i' inside model 'o': nested models are not read"},
      {world("    <model name='n'><link name='l'><collision name='c'><geometry><cylinder><radius>1</radius><length>1</length>"
             "</cylinder></geometry></collision></link></model>\n"),
       "line 5: model 'n' has a cylinder but no <pose>"},
      {world("    <model name='n'><pose>0 0 0 0 0 0</pose><link name='l'><pose>0 1 0 0 0 0</pose></link></model>\n"),
       "a link pose off the model's is not read"},
      {world(c).substr(0, world(c).find("</model>")), "line 21: the file ends inside <model> (opened at line 5)"},
      {world(c + "    </link>\n"), "line 22: </link> closes <world> (opened at line 3)"},
      {world("    <model name=c>\n"), "line 5: attribute 'name' of <model> is not quoted"},
      {world("    <model name='c\n"), "attribute 'name' of <model> does not close"},
      {world("    <model name>\n"), "attribute 'name' of <model> has no value"},
      {world("    < model>\n"), "line 5: '<' that starts no tag"},
      {world("    <!-- open\n"), "a comment does not close"},
      {"<world name='x'></world>", "line 1: <world> where <sdf> should be the root"},
      {"<sdf version='1.6'></sdf>", "no <sdf><world> element"},
      {"<sdf>" + std::string(70, '<') + "x", "'<' that starts no tag"},
      {std::string("<sdf>\xff</sdf>"), "w.world: byte 5: not UTF-8 text"},
  };
  for (const auto& [text, want] : cases) {
    const std::string e = error_of(text);
    EXPECT_NE(e.find(want), std::string::npos) << "want '" << want << "', got '" << e << "'";
    EXPECT_EQ(e.rfind("w.world: ", 0), 0u) << e;
  }
  std::string deep = "<sdf><world name='w'>";
  for (int i = 0; i < kMaxSdfDepth; ++i) deep += "<a>";
  EXPECT_NE(error_of(deep).find("tags nest deeper than 64 levels"), std::string::npos) << error_of(deep);
}

// BARN's worlds: every unit_cylinder defined before <state>, each of radius 0.075 m, plus one ground plane.
TEST(Sdf, ReadsBarnsWorlds) {
  const std::string dir = test::testdata_dir() + "/barn/worlds";
  if (!std::filesystem::exists(dir)) GTEST_SKIP() << "shared testdata absent: " << dir;
  for (int i : {0, 1, 137, 299}) {
    const std::string f = dir + "/world_" + std::to_string(i) + ".world";
    const std::string text = read_text_file(f);
    const std::string defs = text.substr(0, text.find("<state"));
    std::size_t want = 0;
    for (std::size_t at = defs.find("<model name='unit_cylinder_"); at != std::string::npos;
         at = defs.find("<model name='unit_cylinder_", at + 1))
      ++want;
    const SdfWorld w = load_sdf_world(f);
    EXPECT_EQ(w.cylinders.size(), want) << f;
    EXPECT_GT(want, 96u) << f;  // the containment's 96 and the field's
    EXPECT_EQ(w.planes, 1) << f;
    for (const SdfCylinder& c : w.cylinders) ASSERT_DOUBLE_EQ(c.radius, 0.075) << f << " " << c.model;
  }
}

}  // namespace
}  // namespace rlnav
