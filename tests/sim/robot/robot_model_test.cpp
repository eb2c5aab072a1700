#include "sim/robot/robot_model.hpp"

#include <gtest/gtest.h>

#include <set>

#include "core/error.hpp"
#include "sim/physics/physics_sim.hpp"
#include "sim/robot/footprint.hpp"
#include "test_util.hpp"

namespace rlnav {

static std::string ours() { return test::source_dir() + "/robots/turtlebot3_burger/turtlebot3_burger.urdf"; }

TEST(RobotModel, OurBurgerMatchesItsSpecification) {
  const RobotModel r = load_robot(ours());
  EXPECT_NEAR(r.total_mass(), 1.0, 0.01);
  ASSERT_TRUE(r.wheels);
  EXPECT_DOUBLE_EQ(r.wheels->radius, 0.033);
  EXPECT_NEAR(r.wheels->separation, 0.160, 1e-9);
  EXPECT_EQ(r.wheels->left_joint, "wheel_left_joint");
  EXPECT_EQ(r.root, "base_footprint");
  EXPECT_NEAR(r.X_RL.at("base_scan").translation().z(), 0.172, 1e-9);
  // Wheels touch the ground: centre height equals the radius.
  EXPECT_NEAR(r.X_RL.at("wheel_left_link").translation().z(), 0.033, 1e-9);
  const auto frames = r.sensor_frames();
  for (const char* f : {"base_scan", "imu_link", "sonar_front", "sonar_front_left", "sonar_front_right"})
    EXPECT_NE(std::find(frames.begin(), frames.end(), f), frames.end()) << f;
  EXPECT_TRUE(r.warnings.empty());
  const RobotLink* wheel = r.link("wheel_left_link");
  ASSERT_TRUE(wheel && wheel->visual.size() == 1 && wheel->visual[0].geometry.mesh);
  EXPECT_NEAR(wheel->visual[0].geometry.mesh->max().x(), 0.033, 1e-6);
}

// Our Waffle: the published size, mass and wheels, the Burger's sensor frames (so both give one
// state vector), and the published drive limits.
TEST(RobotModel, OurWaffleMatchesItsSpecification) {
  const RobotModel r = load_robot(test::source_dir() + "/robots/turtlebot3_waffle/turtlebot3_waffle.urdf");
  EXPECT_EQ(r.name, "turtlebot3_waffle");
  EXPECT_NEAR(r.total_mass(), 1.8, 0.01);
  ASSERT_TRUE(r.wheels);
  EXPECT_DOUBLE_EQ(r.wheels->radius, 0.033);
  EXPECT_NEAR(r.wheels->separation, 0.287, 1e-9);
  EXPECT_NEAR(r.X_RL.at("wheel_left_link").translation().z(), 0.033, 1e-9);
  double x0 = 0, x1 = 0, y0 = 0, y1 = 0;
  footprint_box(r, x0, x1, y0, y1);
  EXPECT_NEAR(x1 - x0, 0.281, 0.01);  // 281 x 306 mm
  EXPECT_NEAR(y1 - y0, 0.306, 0.002);
  const auto burger = load_robot(ours()).sensor_frames(), waffle = r.sensor_frames();
  EXPECT_EQ(std::set<std::string>(waffle.begin(), waffle.end()), std::set<std::string>(burger.begin(), burger.end()));
  EXPECT_TRUE(r.warnings.empty());
  const DiffDriveLimits lim = options_for_robot(r).limits;
  EXPECT_DOUBLE_EQ(lim.v_max, 0.26);
  EXPECT_DOUBLE_EQ(lim.omega_max, 1.82);
}

TEST(RobotModel, RobotisBurgerLoadsFromThePackagePath) {
  const std::string root = test::testdata_dir() + "/turtlebot3";
  const std::string f = root + "/turtlebot3_description/urdf/turtlebot3_burger.urdf";
  if (!std::filesystem::exists(f)) GTEST_SKIP() << "shared testdata absent";
  RobotLoadOptions o;
  o.package_path = {root};
  const RobotModel r = load_robot(f, o);
  ASSERT_TRUE(r.wheels);
  EXPECT_DOUBLE_EQ(r.wheels->radius, 0.033);
  EXPECT_NEAR(r.wheels->separation, 0.160, 1e-9);
  EXPECT_EQ(r.link("base_scan") != nullptr, true);  // ${namespace} resolved to ""
  ASSERT_EQ(r.warnings.size(), 1u);                  // the absent base mesh
  EXPECT_NE(r.warnings[0].find("burger_base.stl"), std::string::npos);
  const RobotLink* lds = r.link("base_scan");
  ASSERT_TRUE(lds->visual[0].geometry.mesh);  // real STL, millimetres scaled to metres
  EXPECT_LT(lds->visual[0].geometry.mesh->max().cwiseAbs().maxCoeff(), 0.1f);
  EXPECT_THROW(load_robot(f), InputError);  // no package path: package not found
}

// Its URDF keeps xacro leftovers (properties and arithmetic in comments, ${namespace}): it loads,
// with its wheels; the meshes not in testdata are warnings. (It drives and senses:
// tests/sim/sensors/sensors_test.cpp.)
TEST(RobotModel, RobotisWaffleLoadsWithItsWheels) {
  const std::string root = test::testdata_dir() + "/turtlebot3";
  const std::string f = root + "/turtlebot3_description/urdf/turtlebot3_waffle.urdf";
  if (!std::filesystem::exists(f)) GTEST_SKIP() << "shared testdata absent";
  RobotLoadOptions o;
  o.package_path = {root};
  const RobotModel r = load_robot(f, o);
  ASSERT_TRUE(r.wheels);
  EXPECT_DOUBLE_EQ(r.wheels->radius, 0.033);
  EXPECT_NEAR(r.wheels->separation, 0.288, 1e-9);  // its wheel joints at y = +-0.144
  EXPECT_NEAR(r.total_mass(), 1.5539, 1e-3);
  EXPECT_TRUE(r.link("base_scan") && r.link("imu_link"));
}

class BadUrdf : public ::testing::Test {
 protected:
  std::filesystem::path d;
  void SetUp() override { d = test::temp_dir(); }
  std::string error_of(const std::string& body) {
    const std::string f = test::write(d / "r.urdf", "<?xml version=\"1.0\"?>\n<robot name=\"r\">\n" + body + "</robot>\n");
    try {
      load_robot(f);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  }
  static std::string link(const std::string& name, const std::string& mass = "1", const std::string& inertia =
                              "ixx=\"0.1\" ixy=\"0\" ixz=\"0\" iyy=\"0.1\" iyz=\"0\" izz=\"0.1\"",
                          const std::string& extra = "") {
    return "<link name=\"" + name + "\"><inertial><mass value=\"" + mass + "\"/><inertia " + inertia +
           "/></inertial>" + extra + "</link>\n";
  }
};

TEST_F(BadUrdf, ValidOneLinkRobotLoads) { EXPECT_EQ(error_of(link("a")), ""); }

TEST_F(BadUrdf, ErrorsNameTheProblem) {
  // A floating or planar joint was refused as "axis must be a non-zero finite vector".
  for (const char* type : {"floating", "planar"}) {
    const std::string e = error_of(link("a") + link("b") + "<joint name=\"j\" type=\"" + type +
                                   "\"><parent link=\"a\"/><child link=\"b\"/></joint>");
    EXPECT_NE(e.find("joint 'j': type '" + std::string(type) + "' is not supported"), std::string::npos) << e;
    EXPECT_EQ(e.find("axis"), std::string::npos) << e;
  }
  EXPECT_NE(error_of(link("a") + "<joint name=\"j\" type=\"fixed\"><parent link=\"nope\"/><child link=\"a\"/></joint>")
                .find("invalid URDF"),
            std::string::npos);
  EXPECT_NE(error_of(link("a", "-1")).find("mass must be positive"), std::string::npos);
  EXPECT_NE(error_of(link("a", "1", "ixx=\"-0.1\" ixy=\"0\" ixz=\"0\" iyy=\"0.1\" iyz=\"0\" izz=\"0.1\"")).find("positive definite"),
            std::string::npos);
  EXPECT_NE(error_of(link("a", "1", "ixx=\"0.1\" ixy=\"0\" ixz=\"0\" iyy=\"0.1\" iyz=\"0\" izz=\"0.5\"")).find("triangle"),
            std::string::npos);
  EXPECT_NE(error_of(link("a", "nan")).find("mass"), std::string::npos);
  EXPECT_NE(error_of(link("a", "1", "ixx=\"0.1\" ixy=\"0\" ixz=\"0\" iyy=\"0.1\" iyz=\"0\" izz=\"0.1\"",
                          "<collision><geometry><mesh filename=\"missing.stl\"/></geometry></collision>"))
                .find("collision mesh"),
            std::string::npos);
  EXPECT_NE(error_of(link("a", "1", "ixx=\"0.1\" ixy=\"0\" ixz=\"0\" iyy=\"0.1\" iyz=\"0\" izz=\"0.1\"",
                          "<visual><geometry><mesh filename=\"package://no_such_pkg/m.stl\"/></geometry></visual>"))
                .find("no_such_pkg"),
            std::string::npos);
  EXPECT_NE(error_of(link("a", "1", "ixx=\"0.1\" ixy=\"0\" ixz=\"0\" iyy=\"0.1\" iyz=\"0\" izz=\"0.1\"",
                          "<collision><geometry><box size=\"0.1 0 0.1\"/></geometry></collision>"))
                .find("box size"),
            std::string::npos);
  EXPECT_NE(error_of(link("a") + link("b") +
                     "<joint name=\"j\" type=\"continuous\"><parent link=\"a\"/><child link=\"b\"/><axis xyz=\"0 0 0\"/></joint>")
                .find("axis"),
            std::string::npos);
  EXPECT_NE(error_of(link("a") + "<link name=\"b\"/>" +
                     "<joint name=\"j\" type=\"continuous\"><parent link=\"a\"/><child link=\"b\"/><axis xyz=\"0 0 1\"/></joint>")
                .find("no <inertial>"),
            std::string::npos);
  EXPECT_NE(error_of("<link name=\"${unknown}a\"/>").find("${unknown}"), std::string::npos);
  EXPECT_NE(error_of("<link name=\"a\"/>").find("no link with mass"), std::string::npos);
  // urdfdom drops a <collision> it cannot read without failing: the chassis must not vanish.
  const std::string nan_box = error_of(link("a", "1", "ixx=\"0.1\" ixy=\"0\" ixz=\"0\" iyy=\"0.1\" iyz=\"0\" izz=\"0.1\"",
                                            "<collision><geometry><box size=\"nan 1 1\"/></geometry></collision>"));
  EXPECT_NE(nan_box.find("link 'a': 1 <collision> element(s), of which urdfdom read 0"), std::string::npos) << nan_box;
  std::string deep;
  for (int i = 0; i < 5000; ++i) deep += "<x>";
  EXPECT_NE(error_of(link("a") + deep).find("nest deeper than 64"), std::string::npos);
}

// Joint loops are refused before urdfdom links them into shared pointers it never frees (a leak
// fuzz_urdf found: tests/fuzz/regressions/urdf_joint_loop.urdf, which the sanitizer pass replays).
TEST_F(BadUrdf, JointLoopsAreRefusedBeforeUrdfdom) {
  auto joint = [](const std::string& n, const std::string& p, const std::string& c) {
    return "<joint name=\"" + n + "\" type=\"fixed\"><parent link=\"" + p + "\"/><child link=\"" + c + "\"/></joint>\n";
  };
  EXPECT_NE(error_of(link("a") + joint("j", "a", "a")).find("joint 'j': its parent and child are the same link 'a'"),
            std::string::npos);
  const std::string two = error_of(link("r") + link("a") + link("b") + joint("j1", "r", "a") + joint("j2", "a", "b") +
                                   joint("j3", "b", "a"));
  EXPECT_NE(two.find("joints form a loop through link 'a'"), std::string::npos) << two;
  EXPECT_NE(error_of(link("a") + link("b") + joint("j1", "a", "b") + joint("j2", "b", "a")).find("form a loop"),
            std::string::npos);
  // A tree with branches is no loop.
  EXPECT_EQ(error_of(link("r") + link("a") + link("b") + link("c") + joint("j1", "r", "a") + joint("j2", "r", "b") +
                     joint("j3", "b", "c")),
            "");
  const std::string found = test::source_dir() + "/tests/fuzz/regressions/urdf_joint_loop.urdf";
  try {
    load_robot(found);
    ADD_FAILURE() << "the fuzzer's URDF loaded";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("joint 'scan_joint': its parent and child are the same link 'base_scan'"),
              std::string::npos)
        << e.what();
  }
}

// Text that is not UTF-8 is refused before urdfdom: TinyXML skips a multi-byte character by its
// lead byte and read past the end of a cut one (ASan, fuzz_urdf: tests/fuzz/regressions/urdf_cut_utf8.urdf).
TEST_F(BadUrdf, TextThatIsNotUtf8IsRefusedNamingLineAndColumn) {
  EXPECT_NE(error_of(link("a") + "<!-- caf\xE9 -->\n").find("r.urdf:4: not UTF-8 text (byte 0xE9 at column 9)"),
            std::string::npos)
      << error_of(link("a") + "<!-- caf\xE9 -->\n");
  EXPECT_EQ(error_of(link("a") + "<!-- caf\xC3\xA9 -->\n"), "");  // UTF-8 is fine
  const std::string found = test::source_dir() + "/tests/fuzz/regressions/urdf_cut_utf8.urdf";
  try {
    load_robot(found);
    ADD_FAILURE() << "the fuzzer's URDF loaded";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("not UTF-8 text (byte 0x93"), std::string::npos) << e.what();
  }
}

TEST_F(BadUrdf, MissingVisualMeshIsAWarning) {
  const std::string f = test::write(d / "v.urdf", "<?xml version=\"1.0\"?><robot name=\"r\">" +
                                                       link("a", "1", "ixx=\"0.1\" ixy=\"0\" ixz=\"0\" iyy=\"0.1\" iyz=\"0\" izz=\"0.1\"",
                                                            "<visual><geometry><mesh filename=\"gone.obj\"/></geometry></visual>") +
                                                       "</robot>");
  const RobotModel r = load_robot(f);
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_NE(r.warnings[0].find("gone.obj"), std::string::npos);
}

TEST(PackagePath, FromEnvironment) {
  setenv("RLNAV_PACKAGE_PATH", "/a:/b::/c", 1);
  const auto p = package_path({"/x"});
  unsetenv("RLNAV_PACKAGE_PATH");
  EXPECT_EQ(p, (std::vector<std::string>{"/x", "/a", "/b", "/c"}));
}

}  // namespace rlnav
