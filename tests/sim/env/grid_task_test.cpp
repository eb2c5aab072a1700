#include "sim/env/grid_task.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "sim/plan/astar.hpp"
#include "test_util.hpp"

namespace rlnav {

// Rewards and endings against hand-computed values on a 3 x 3 room, goal in the corner.
TEST(GridTask, RewardsAndEndingsByHand) {
  const auto d = test::temp_dir();
  test::write(d / "m.txt", "S..\n...\n..G\n");
  const auto w = load_world(test::write(d / "w.yaml", "map: m.txt\ncell_size: 0.25\nmax_steps: 5\n"));
  const std::vector<double> dist = distance_field(w->map, w->goal);
  GridRewardConfig c;
  const GridTask task(c, *w, dist);
  const CellXY a = w->start, b{1, 2};
  GridStepResult r = task.step(a, b, true, 1.0, Outcome::None, 1);
  EXPECT_DOUBLE_EQ(r.reward, -0.1);
  EXPECT_FALSE(r.terminated || r.truncated);
  r = task.step(a, a, false, 0.0, Outcome::Wall, 1);  // no step cost for a move not made
  EXPECT_DOUBLE_EQ(r.reward, -10.0);
  EXPECT_EQ(r.outcome, Outcome::Wall);
  EXPECT_TRUE(r.terminated);
  r = task.step(b, b, true, std::sqrt(2.0), Outcome::Obstacle, 2);
  EXPECT_DOUBLE_EQ(r.reward, -0.1 * std::sqrt(2.0) - 10.0);
  r = task.step({1, 1}, w->goal, true, std::sqrt(2.0), Outcome::None, 3);
  EXPECT_EQ(r.outcome, Outcome::Goal);
  EXPECT_DOUBLE_EQ(r.reward, -0.1 * std::sqrt(2.0) + 10.0);
  r = task.step(a, b, true, 1.0, Outcome::None, 5);
  EXPECT_EQ(r.outcome, Outcome::TimeLimit);
  EXPECT_TRUE(r.truncated && !r.terminated);
  // Shaping: gamma Phi(s') - Phi(s), Phi = -scale * cells to go.
  c.shaping = true;
  const GridTask shaped(c, *w, dist);
  const double phi_a = -0.1 * dist[w->map.index(a)], phi_b = -0.1 * dist[w->map.index(b)];
  EXPECT_DOUBLE_EQ(shaped.potential(a), phi_a);
  EXPECT_DOUBLE_EQ(shaped.step(a, b, true, 1.0, Outcome::None, 1).reward, -0.1 + 0.99 * phi_b - phi_a);
}

}  // namespace rlnav
