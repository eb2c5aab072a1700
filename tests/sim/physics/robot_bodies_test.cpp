#include "sim/physics/robot_bodies.hpp"

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "test_util.hpp"

namespace rlnav {

TEST(RobotBodies, BurgerMergesIntoBaseAndTwoWheels) {
  const RobotModel r = load_robot(test::source_dir() + "/robots/turtlebot3_burger/turtlebot3_burger.urdf");
  const RobotBodies b = merge_fixed_links(r);
  ASSERT_EQ(b.bodies.size(), 3u);
  EXPECT_EQ(b.bodies[0].name, "base_footprint");
  EXPECT_EQ(b.joints.size(), 2u);
  double mass = 0;
  for (const auto& B : b.bodies) {
    mass += B.mass;
    EXPECT_TRUE((B.principal_inertia.array() > 0).all()) << B.name;
    EXPECT_NEAR(B.X_LB.linear().determinant(), 1.0, 1e-12);
  }
  EXPECT_NEAR(mass, r.total_mass(), 1e-12);  // nothing invented for massless links
  // Massless frames stay on the base body at their URDF poses.
  for (const char* f : {"imu_link", "base_scan", "sonar_front", "caster_back_link"}) EXPECT_EQ(b.body_of.at(f), 0) << f;
  EXPECT_NEAR(b.X_GL.at("base_scan").translation().z(), 0.172, 1e-12);
  // The base's COM: mass-weighted from base_link, caster and lidar (base_link 0.010 above the footprint).
  const double m0 = 0.825 + 0.005 + 0.114;
  const double cx = (0.825 * -0.032 + 0.005 * -0.081 + 0.114 * -0.032) / m0;
  const double cz = (0.825 * 0.0915 + 0.005 * 0.010 + 0.114 * 0.172) / m0;
  EXPECT_NEAR(b.bodies[0].X_LB.translation().x(), cx, 1e-12);
  EXPECT_NEAR(b.bodies[0].X_LB.translation().z(), cz, 1e-12);
  EXPECT_EQ(b.bodies[0].colliders.size(), 3u);  // base box, caster, lidar
  // Joint frames agree on the pivot: parent side and child side map to the same root point.
  for (const auto& J : b.joints) {
    const auto& P = b.bodies[J.parent];
    const auto& C = b.bodies[J.child];
    const Eigen::Vector3d a = (r.X_RL.at(P.name) * P.X_LB * J.X_PJ).translation();
    const Eigen::Vector3d c = (r.X_RL.at(C.name) * C.X_LB * J.X_CJ).translation();
    EXPECT_LT((a - c).norm(), 1e-12) << J.name;
  }
}

TEST(RobotBodies, InertiaCombinesWithTheParallelAxisTheorem) {
  // Two 1 kg point-like cubes 1 m apart on x, fixed together: Izz about the middle = 2 * 0.5^2 + 2 * I0.
  const auto d = test::temp_dir();
  const std::string f = test::write(d / "two.urdf", R"(<robot name="two">
    <link name="a"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
      <collision><geometry><box size="0.1 0.1 0.1"/></geometry></collision></link>
    <link name="b"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
    <joint name="j" type="fixed"><parent link="a"/><child link="b"/><origin xyz="1 0 0"/></joint></robot>)");
  const RobotBodies b = merge_fixed_links(load_robot(f));
  ASSERT_EQ(b.bodies.size(), 1u);
  EXPECT_NEAR(b.bodies[0].mass, 2.0, 1e-12);
  EXPECT_NEAR(b.bodies[0].X_LB.translation().x(), 0.5, 1e-12);
  Eigen::Vector3d I = b.bodies[0].principal_inertia;
  std::sort(I.data(), I.data() + 3);
  EXPECT_NEAR(I[0], 0.02, 1e-12);  // about x: the two parts' own
  EXPECT_NEAR(I[1], 0.52, 1e-12);
  EXPECT_NEAR(I[2], 0.52, 1e-12);
}

TEST(RobotBodies, PrismaticJointsAreRefused) {
  const auto d = test::temp_dir();
  const std::string f = test::write(d / "p.urdf", R"(<robot name="p">
    <link name="a"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
    <link name="b"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
    <joint name="slide" type="prismatic"><parent link="a"/><child link="b"/><axis xyz="1 0 0"/>
      <limit lower="0" upper="1" effort="1" velocity="1"/></joint></robot>)");
  try {
    merge_fixed_links(load_robot(f));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("slide"), std::string::npos);
  }
}

}  // namespace rlnav
