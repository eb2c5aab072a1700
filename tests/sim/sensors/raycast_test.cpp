#include "sim/sensors/raycast.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "sim/physics/physics_sim.hpp"
#include "sim/sim_test_util.hpp"

namespace rlnav {

// A 20 x 20 room of 0.25 m cells: free inside [0.25, 4.75]^2.
static GridMap room() {
  GridMap m = parse_ascii_map(test::room_text(20, 20), "room");
  m.resolution = 0.25;
  return m;
}

TEST(Raycast, SquareRoomMatchesGeometry) {
  const GridMap m = room();
  const Raycaster2D rc(m);
  for (auto [x, y] : {std::pair{2.5, 2.5}, std::pair{0.4, 3.7}, std::pair{4.6, 0.3}})
    for (int i = 0; i < 720; ++i) {
      const double a = i * std::numbers::pi / 360 + 0.0001;
      EXPECT_NEAR(rc.cast(x, y, a, 100, {}), test::box_distance(x, y, a, 0.25, 4.75), 1e-9) << x << "," << y << " " << a;
    }
}

TEST(Raycast, RangeLimitOpeningsAndCircles) {
  GridMap m = room();
  m.cells[static_cast<std::size_t>(m.index({19, 10}))] = Cell::Free;  // a hole in the east wall at y in [2.5, 2.75)
  const Raycaster2D rc(m);
  EXPECT_TRUE(std::isinf(rc.cast(2.5, 2.6, 0.0, 100, {})));  // out through the hole, off the map
  EXPECT_NEAR(rc.cast(2.5, 2.4, 0.0, 100, {}), 2.25, 1e-12);
  EXPECT_TRUE(std::isinf(rc.cast(2.5, 2.4, 0.0, 2.0, {})));  // beyond max range
  const std::vector<Circle> c{{3.5, 2.5, 0.2}};
  EXPECT_NEAR(rc.cast(2.5, 2.5, 0.0, 100, c), 0.8, 1e-12);
  EXPECT_NEAR(rc.cast(2.5, 2.6, 0.0, 100, c), 1.0 - std::sqrt(0.04 - 0.01), 1e-12);
  EXPECT_EQ(rc.cast(3.5, 2.5, 1.0, 100, c), 0.0);  // inside the obstacle
  EXPECT_EQ(rc.cast(0.1, 0.1, 1.0, 100, {}), 0.0);  // inside a wall
  // From outside the map, the ray enters it and meets the west wall's outer face.
  EXPECT_NEAR(rc.cast(-1.0, 2.5, 0.0, 100, {}), 1.0, 1e-12);
}

// The fast path against Bullet's ray casts in the paper's world, its moving obstacle included.
TEST(Raycast, EqualsBulletRayCastsInThePaperWorld) {
  const auto w = load_world(test::source_dir() + "/worlds/paper30.yaml");
  PhysicsSim sim(w, std::make_shared<const RobotModel>(load_robot(w->robot)));
  const Raycaster2D rc(w->map);
  int compared = 0, hits = 0;
  for (int k = 0; k < 6; ++k) {
    for (int s = 0; s < 10 * k; ++s) sim.step(0.2, 0.4);
    const Eigen::Vector3d o = sim.link_pose("base_scan").translation();
    std::vector<Circle> circles;
    for (const auto& p : sim.obstacle_poses()) circles.push_back({p.x, p.y, w->dynamic_obstacles[0].radius});
    for (int i = 0; i < 360; ++i) {
      const double a = i * std::numbers::pi / 180;
      const double fast = rc.cast(o.x(), o.y(), a, 3.5, circles);
      const Eigen::Vector3d d(std::cos(a), std::sin(a), 0);
      const auto f = sim.ray_cast(o, o + 3.5 * d);
      ++compared;
      if (!f) {
        EXPECT_TRUE(std::isinf(fast)) << "beam " << i << " pose " << k;
        continue;
      }
      ++hits;
      EXPECT_NEAR(fast, *f * 3.5, 1e-3) << "beam " << i << " pose " << k;
    }
  }
  EXPECT_EQ(compared, 6 * 360);
  EXPECT_GT(hits, 500);
}

TEST(Raycast, ObstacleInPaperWorldIsSeenByBoth) {
  const auto w = load_world(test::source_dir() + "/worlds/paper30.yaml");
  PhysicsSim sim(w, std::make_shared<const RobotModel>(load_robot(w->robot)));
  const PlanarPose ob = sim.obstacle_poses()[0];
  const Eigen::Vector3d o(ob.x - 1.0, ob.y, 0.172);
  const Raycaster2D rc(w->map);
  const double fast = rc.cast(o.x(), o.y(), 0.0, 3.5, {{ob.x, ob.y, 0.1}});
  const auto f = sim.ray_cast(o, o + Eigen::Vector3d(3.5, 0, 0));
  ASSERT_TRUE(f);
  EXPECT_NEAR(fast, 0.9, 1e-9);
  EXPECT_NEAR(*f * 3.5, 0.9, 1e-3);
}

}  // namespace rlnav
