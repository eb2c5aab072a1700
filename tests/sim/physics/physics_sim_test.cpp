#include "sim/physics/physics_sim.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <numbers>

#include "core/error.hpp"
#include "sim/physics/wall_boxes.hpp"
#include "sim/sim_test_util.hpp"

namespace rlnav {

namespace fs = std::filesystem;

namespace {

using test::burger;

// A 40 x 12 room of 0.25 m cells (10 m x 3 m inside the border), start at cell (2, 6).
std::shared_ptr<const World> room(const std::string& extra = "", const std::string& rows_override = "") {
  const auto d = test::temp_dir();
  const std::string map = rows_override.empty() ? test::room_text(40, 12) : rows_override;
  test::write(d / "room.txt", map);
  return load_world(test::write(d / "room.yaml", "map: room.txt\ncell_size: 0.25\nstart: {cell: [2, 6], yaw: 0}\n"
                                                  "goal: {cell: [30, 6]}\nrobot: " + test::burger_urdf() + "\n" + extra));
}

double unwrap_add(double& total, double& prev, double yaw) {
  total += std::remainder(yaw - prev, 2 * std::numbers::pi);
  prev = yaw;
  return total;
}

}  // namespace

TEST(PhysicsSim, StraightLineCoversTheCommandedDistance) {
  PhysicsSim sim(room(), burger());
  const PlanarPose p0 = sim.pose();
  EXPECT_NEAR(p0.x, 0.625, 1e-12);
  for (int i = 0; i < 50; ++i) sim.step(0.2, 0.0);  // 5 s
  const PlanarPose p = sim.pose();
  EXPECT_NEAR(std::hypot(p.x - p0.x, p.y - p0.y), 1.0, 0.03);
  EXPECT_NEAR(p.y, p0.y, 0.01);
  EXPECT_NEAR(p.yaw, 0.0, 0.01);
  // Encoders agree with the distance: no slip on a straight line.
  EXPECT_NEAR(0.033 * (sim.wheel_angle_left() + sim.wheel_angle_right()) / 2, p.x - p0.x, 0.005);
  EXPECT_FALSE(sim.contacts().wall);
}

TEST(PhysicsSim, TurnsPiInPiSeconds) {
  // 3 substeps per control step so that pi seconds is close to whole steps.
  PhysicsSim sim(room("physics: {rate_hz: 240, control_dt: 0.0125}\n"), burger());
  double total = 0, prev = sim.pose().yaw;
  const int n = static_cast<int>(std::lround(std::numbers::pi / 0.0125));
  for (int i = 0; i < n; ++i) {
    sim.step(0.0, 1.0);
    unwrap_add(total, prev, sim.pose().yaw);
  }
  EXPECT_NEAR(total, std::numbers::pi, 0.03 * std::numbers::pi);
  EXPECT_LT(std::hypot(sim.pose().x - 0.625, sim.pose().y - 1.625), 0.01);  // turned in place
}

TEST(PhysicsSim, ArcsFollowTheUnicycleModel) {
  for (auto [v, w] : {std::pair{0.15, 0.5}, std::pair{0.2, -1.0}, std::pair{0.1, 2.0}}) {
    PhysicsSim sim(room(), burger());
    const PlanarPose p0 = sim.pose();
    // The unicycle model driven by the same limited (v, omega) profile.
    DiffDrive ref(0.033, 0.160);
    ref.command(v, w);
    double x = p0.x, y = p0.y, th = p0.yaw, path = 0;
    for (int i = 0; i < 40; ++i) {
      sim.step(v, w);
      for (int s = 0; s < 24; ++s) {
        ref.step(1.0 / 240);
        x += ref.v() * std::cos(th) / 240;
        y += ref.v() * std::sin(th) / 240;
        th += ref.omega() / 240;
        path += std::abs(ref.v()) / 240;
      }
    }
    const PlanarPose p = sim.pose();
    EXPECT_LT(std::hypot(p.x - x, p.y - y), 0.05 * path) << v << "," << w;
    EXPECT_LT(std::abs(std::remainder(p.yaw - th, 2 * std::numbers::pi)), 0.05 * std::abs(w) * 4.0) << v << "," << w;
  }
}

TEST(PhysicsSim, CommandsAboveTheLimitsAreClamped) {
  PhysicsSim sim(room(), burger());
  // The servos' 61 rev/min bind first (docs/simulation.md#drive): 0.2108 m/s straight, 2.635 rad/s in place.
  const double rim = 61.0 * 2 * std::numbers::pi / 60 * 0.033, spin = rim / 0.08;
  for (int i = 0; i < 10; ++i) sim.step(1.0, 0.0);
  EXPECT_NEAR(sim.drive().v(), rim, 1e-12);
  const double x0 = sim.pose().x;
  for (int i = 0; i < 10; ++i) sim.step(1.0, 0.0);  // 1 s at top speed
  EXPECT_NEAR(sim.pose().x - x0, rim, rim * 0.03);
  sim.reset();
  double total = 0, prev = sim.pose().yaw;
  for (int i = 0; i < 10; ++i) sim.step(0.0, -10.0);
  EXPECT_NEAR(sim.drive().omega(), -spin, 1e-12);
  const double t0 = unwrap_add(total, prev, sim.pose().yaw);
  for (int i = 0; i < 5; ++i) sim.step(0.0, -10.0);
  EXPECT_NEAR(unwrap_add(total, prev, sim.pose().yaw) - t0, -spin * 0.5, spin * 0.5 * 0.03);
}

// Each robot drives at its own published limits (every robot drove at the Burger's: a Waffle at
// 0.21 m/s and 1.46 rad/s against its published 0.26 m/s and 1.82 rad/s).
TEST(PhysicsSim, EachRobotHasItsOwnDriveLimits) {
  const PhysicsOptions b = options_for_robot(*burger());
  EXPECT_EQ(b.limits.v_max, PhysicsOptions{}.limits.v_max);  // the Burger's are the defaults, bit for bit
  EXPECT_EQ(b.limits.wheel_speed_max, PhysicsOptions{}.limits.wheel_speed_max);
  EXPECT_EQ(b.wheel_torque_max, PhysicsOptions{}.wheel_torque_max);
  // A URDF's own wheel <limit> wins over the table, and an unknown robot keeps the Burger's.
  const auto d = test::temp_dir();
  std::string urdf = test::read(test::burger_urdf());
  const std::string joint = "<joint name=\"wheel_left_joint\" type=\"continuous\">";
  ASSERT_NE(urdf.find(joint), std::string::npos);
  urdf.replace(urdf.find(joint), joint.size(), joint + "<limit velocity=\"5.0\" effort=\"0.9\"/>");
  urdf.replace(urdf.find("turtlebot3_burger"), std::strlen("turtlebot3_burger"), "my_robot");
  const std::string f = test::write(d / "robots" / "my.urdf", urdf);
  RobotLoadOptions lo;
  lo.package_path = {fs::path(test::burger_urdf()).parent_path().parent_path().string()};
  const RobotModel mine = load_robot(f, lo);
  const PhysicsOptions m = options_for_robot(mine);
  EXPECT_EQ(m.limits.v_max, 0.22);
  EXPECT_EQ(m.limits.wheel_speed_max, 5.0);
  EXPECT_EQ(m.wheel_torque_max, 0.9);
  EXPECT_NE(drive_limits_source(mine).find("<limit> from the URDF"), std::string::npos);
  const std::string root = test::testdata_dir() + "/turtlebot3";
  const std::string wf = root + "/turtlebot3_description/urdf/turtlebot3_waffle.urdf";
  if (!fs::exists(wf)) GTEST_SKIP() << "shared testdata absent";
  RobotLoadOptions o;
  o.package_path = {root};
  const auto waffle = std::make_shared<const RobotModel>(load_robot(wf, o));
  PhysicsSim sim(room(), waffle, options_for_robot(*waffle));
  for (int i = 0; i < 10; ++i) sim.step(1.0, 0.0);
  EXPECT_NEAR(sim.drive().v(), 0.26, 1e-12);
  const double x0 = sim.pose().x;
  for (int i = 0; i < 10; ++i) sim.step(1.0, 0.0);  // 1 s at top speed, in the physics
  EXPECT_NEAR(sim.pose().x - x0, 0.26, 0.26 * 0.03);
  sim.reset();
  for (int i = 0; i < 10; ++i) sim.step(0.0, 10.0);
  EXPECT_NEAR(sim.drive().omega(), 1.82, 1e-12);
}

TEST(PhysicsSim, DrivingIntoAWallReportsItAndStops) {
  // A wall 4 cells ahead: its face at x = 1.5 m.
  std::string rows = test::room_text(40, 12);
  for (int line = 1; line < 11; ++line) rows[static_cast<std::size_t>(line * 41 + 6)] = '#';
  PhysicsSim sim(room("", rows), burger());
  EXPECT_FALSE(sim.contacts().wall);
  bool touched = false;
  for (int i = 0; i < 80; ++i) {
    sim.step(0.2, 0.0);
    touched = touched || sim.contacts().wall;
    EXPECT_FALSE(sim.contacts().obstacle);
  }
  EXPECT_TRUE(touched);
  EXPECT_TRUE(sim.contacts().wall);  // still pushing against it
  EXPECT_EQ(sim.contacts().kind(), ContactKind::Wall);
  // The chassis front is 0.038 m ahead of base_footprint.
  EXPECT_LT(sim.pose().x, 1.5 - 0.038 + 0.005);
  EXPECT_GT(sim.pose().x, 1.5 - 0.038 - 0.02);
}

TEST(PhysicsSim, MovingObstacleIsKinematicAndReported) {
  // The obstacle sweeps across the robot's start along x = 1.125 m; the robot drives into its path.
  PhysicsSim sim(room("dynamic_obstacles:\n  - {radius: 0.1, speed_ratio: 0.5, waypoints: [[4, 2], [4, 9]], loop: true}\n"),
                 burger());
  ASSERT_EQ(sim.obstacle_poses().size(), 1u);
  EXPECT_NEAR(sim.obstacle_paths()[0].speed(), 0.11, 1e-12);
  const PlanarPose o0 = sim.obstacle_poses()[0];
  EXPECT_NEAR(o0.x, 1.125, 1e-12);
  EXPECT_NEAR(o0.y, 0.625, 1e-12);
  bool hit = false;
  for (int i = 0; i < 120 && !hit; ++i) {
    sim.step(i < 25 ? 0.2 : 0.0, 0.0);
    hit = sim.contacts().obstacle;
    EXPECT_FALSE(sim.contacts().wall);
  }
  EXPECT_TRUE(hit);
  EXPECT_EQ(sim.contacts().kind(), ContactKind::Obstacle);
  // Kinematic: the robot does not slow it.
  const PlanarPose o = sim.obstacle_poses()[0];
  EXPECT_NEAR(o.y, 0.625 + 0.11 * sim.time(), 1e-9);
}

TEST(PhysicsSim, IdenticalRunsAreBitIdentical) {
  auto world = room("dynamic_obstacles:\n  - {radius: 0.1, speed_ratio: 0.5, waypoints: [[8, 2], [8, 9]]}\n");
  auto trace = [&](PhysicsSim& sim) {
    std::vector<double> out;
    for (int i = 0; i < 60; ++i) {
      sim.step(0.05 + 0.003 * i, std::sin(0.3 * i));
      const PlanarPose p = sim.pose();
      out.insert(out.end(), {p.x, p.y, p.yaw, sim.wheel_angle_left(), sim.wheel_angle_right(),
                             static_cast<double>(sim.contacts().kind())});
    }
    return out;
  };
  PhysicsSim a(world, burger());
  const auto ta = trace(a);
  PhysicsSim b(world, burger());
  const auto tb = trace(b);
  a.reset();
  const auto ta2 = trace(a);
  ASSERT_EQ(ta.size(), tb.size());
  EXPECT_EQ(std::memcmp(ta.data(), tb.data(), ta.size() * sizeof(double)), 0);
  EXPECT_EQ(std::memcmp(ta.data(), ta2.data(), ta.size() * sizeof(double)), 0);
}

TEST(PhysicsSim, ResetPlacesTheRobotAtRest) {
  PhysicsSim sim(room(), burger());
  for (int i = 0; i < 10; ++i) sim.step(0.2, 0.5);
  sim.reset({2.0, 1.5, 1.0});
  EXPECT_DOUBLE_EQ(sim.time(), 0.0);
  EXPECT_EQ(sim.drive().v(), 0.0);
  EXPECT_NEAR(sim.pose().x, 2.0, 1e-12);
  EXPECT_NEAR(sim.pose().yaw, 1.0, 1e-12);
  EXPECT_EQ(sim.wheel_angle_left(), 0.0);
  // Sensor frames from the URDF: the lidar 0.172 m above the ground.
  EXPECT_NEAR(sim.link_pose("base_scan").translation().z(), 0.172, 1e-9);
  sim.step(0, 0);
  EXPECT_NEAR(sim.point_velocity("imu_link").norm(), 0.0, 1e-3);
}

TEST(PhysicsSim, RayCastsSeeWallsNotTheRobot) {
  PhysicsSim sim(room(), burger());
  // From inside the robot's lidar towards +x: the east wall's face at x = 39 * 0.25 = 9.75 m.
  const Eigen::Vector3d from = sim.link_pose("base_scan").translation();
  const auto f = sim.ray_cast(from, from + Eigen::Vector3d(20, 0, 0));
  ASSERT_TRUE(f);
  EXPECT_NEAR(*f * 20, 9.75 - from.x(), 1e-3);
  EXPECT_FALSE(sim.ray_cast(from, from + Eigen::Vector3d(1, 0, 0)));
}

TEST(PhysicsSim, PaperWorldHasItsRobotAndFewWallBodies) {
  auto w = load_world(test::source_dir() + "/worlds/paper30.yaml");
  ASSERT_FALSE(w->robot.empty());
  PhysicsSim sim(w, std::make_shared<const RobotModel>(load_robot(w->robot)));
  EXPECT_EQ(sim.num_wall_boxes(), static_cast<int>(merge_blocked_cells(w->map).size()));
  EXPECT_EQ(w->substeps, 5);
}

TEST(PhysicsSim, RosMapAndRobotisBurgerDrive) {
  const std::string root = test::testdata_dir() + "/turtlebot3";
  if (!std::filesystem::exists(root + "/map/map.yaml")) GTEST_SKIP() << "shared testdata absent";
  // A start with free space around it and 0.5 m ahead (+x).
  const GridMap m = load_map(root + "/map/map.yaml");
  auto clear = [&](int cx, int cy) {
    for (int y = cy - 6; y <= cy + 6; ++y)
      for (int x = cx - 6; x <= cx + 16; ++x)
        if (!m.free(x, y)) return false;
    return true;
  };
  CellXY start{-1, -1};
  for (int y = 0; y < m.height && start.x < 0; ++y)
    for (int x = 0; x < m.width && start.x < 0; ++x)
      if (clear(x, y)) start = {x, y};
  ASSERT_GE(start.x, 0);
  const auto d = test::temp_dir();
  auto w = load_world(test::write(d / "w.yaml", "map: " + root + "/map/map.yaml\nstart: {cell: [" +
                                                std::to_string(start.x) + ", " + std::to_string(start.y) +
                                                "]}\ngoal: {cell: [" + std::to_string(start.x + 10) + ", " +
                                                std::to_string(start.y) + "]}\n"));
  RobotLoadOptions o;
  o.package_path = {root};
  auto r = std::make_shared<const RobotModel>(load_robot(root + "/turtlebot3_description/urdf/turtlebot3_burger.urdf", o));
  PhysicsSim sim(w, r);
  EXPECT_EQ(sim.num_wall_boxes(), static_cast<int>(merge_blocked_cells(w->map).size()));
  const PlanarPose p0 = sim.pose();
  for (int i = 0; i < 10; ++i) sim.step(0.1, 0.0);
  EXPECT_GT(sim.pose().x - p0.x, 0.08);
}

TEST(PhysicsSim, RobotWithoutDriveWheelsIsAnInputError) {
  const auto d = test::temp_dir();
  const std::string urdf = test::write(d / "box.urdf", R"(<robot name="b"><link name="a"><inertial><mass value="1"/>
    <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
    <collision><geometry><box size="0.1 0.1 0.1"/></geometry></collision></link></robot>)");
  EXPECT_THROW(PhysicsSim(room(), std::make_shared<const RobotModel>(load_robot(urdf))), InputError);
}

}  // namespace rlnav
