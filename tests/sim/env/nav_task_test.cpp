#include "sim/env/nav_task.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "sim/sim_test_util.hpp"

#include "core/error.hpp"
#include "core/rng.hpp"
#include "sim/plan/geodesic.hpp"
#include "sim/world/grid_map.hpp"

namespace rlnav {
using test::corridor;

TEST(NavTask, RewardTermsAgainstHandComputedValues) {
  const GridMap m = corridor();
  const GeodesicField f(m, {9, 4});
  NavTaskConfig c;
  c.goal = 7;
  c.collision = -3;
  c.progress = 2;
  c.time = -0.5;
  c.proximity = -1;
  c.proximity_m = 0.4;
  c.heading = 0.25;
  c.shaping = true;
  c.shaping_scale = 1.5;
  c.shaping_gamma = 0.9;
  const NavTask task(c);
  const PlanarPose a{m.center_x(6), m.center_y(4), 0}, b{m.center_x(7), m.center_y(4), 0};
  const double da = f.at(a.x, a.y), db = f.at(b.x, b.y);
  EXPECT_NEAR(da - db, 0.5, 1e-12);
  const RewardTerms t = task.reward(f, a, b, Outcome::None, 0.1, 0.2, M_PI / 3, 4.0);
  EXPECT_NEAR(t.progress, 2 * 0.5, 1e-12);
  EXPECT_EQ(t.goal, 0);
  EXPECT_EQ(t.collision, 0);
  EXPECT_NEAR(t.time, -0.05, 1e-12);
  EXPECT_NEAR(t.proximity, -1 * (1 - 0.2 / 0.4) * 0.1, 1e-12);
  EXPECT_NEAR(t.heading, 0.25 * std::cos(M_PI / 3) * 0.1, 1e-12);
  EXPECT_NEAR(t.shaping, 0.9 * 1.5 * (4.0 - db) - 1.5 * (4.0 - da), 1e-12);
  EXPECT_NEAR(t.total(), t.progress + t.time + t.proximity + t.heading + t.shaping, 1e-12);
  EXPECT_EQ(task.reward(f, a, b, Outcome::Goal, 0.1, 1, 0, 4).goal, 7);
  EXPECT_EQ(task.reward(f, a, b, Outcome::Wall, 0.1, 1, 0, 4).collision, -3);
  EXPECT_EQ(task.reward(f, a, b, Outcome::Obstacle, 0.1, 1, 0, 4).collision, -3);
  EXPECT_EQ(task.reward(f, a, b, Outcome::TimeLimit, 0.1, 1, 0, 4).collision, 0);
}

TEST(NavTask, StandingStillIsNeverPaidByTheShaping) {
  const GridMap m = corridor();
  const GeodesicField f(m, {9, 4});
  NavTaskConfig c;
  c.progress = 0;
  c.time = 0;
  c.shaping = true;
  c.shaping_gamma = 0.95;
  const NavTask task(c);
  const PlanarPose a{m.center_x(1), m.center_y(1), 0};
  const double ref = f.at(a.x, a.y);
  EXPECT_LE(task.reward(f, a, a, Outcome::None, 0.1, 9, 0, ref).total(), 1e-12);
}

// Random pairs: both ends on candidate cells, the goal far enough along the route, the start off
// the obstacles, every draw from the seed (the same seed, the same pair).
TEST(StartSampler, PairsAreApartAlongTheRouteAndClearOfObstacles) {
  World w;
  w.file = "corridor";
  w.map = corridor();
  const std::vector<double> clear = clearance_field(w.map, 2.0);
  StartConfig c;
  c.random = true;
  c.min_geodesic_m = 3.0;
  c.clearance_m = 0.0;
  const StartSampler s(w, w.map, clear, c);
  EXPECT_EQ(s.candidates(), 46u);  // the free cells
  const std::vector<StartSampler::Disc> obstacle = {{w.map.center_x(0), w.map.center_y(0), 0.3}};
  for (std::uint64_t seed = 0; seed < 50; ++seed) {
    Rng a(seed, "t"), b(seed, "t");
    PlanarPose p, q;
    CellXY g, h;
    s.sample(a, obstacle, 0.2, p, g);
    s.sample(b, obstacle, 0.2, q, h);
    EXPECT_EQ(p.x, q.x);
    EXPECT_EQ(g, h);
    EXPECT_GT(std::hypot(p.x - obstacle[0].x, p.y - obstacle[0].y), 0.5);
    const GeodesicField f(w.map, g);
    EXPECT_GE(f.at(p.x, p.y), 3.0 - 0.5);  // cell distance >= 3 m; the field adds the centre offset
    EXPECT_TRUE(w.map.free(g));
  }
  // Too far apart for this map: an error after the draws, naming the world.
  c.min_geodesic_m = 100.0;
  const StartSampler far(w, w.map, clear, c);
  Rng r(1, "t");
  PlanarPose p;
  CellXY g;
  try {
    far.sample(r, {}, 0.2, p, g);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("corridor"), std::string::npos);
  }
  c.clearance_m = 10.0;
  EXPECT_THROW(StartSampler(w, w.map, clear, c), InputError);
}

}  // namespace rlnav
