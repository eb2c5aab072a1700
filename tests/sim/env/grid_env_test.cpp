#include "sim/env/grid_env.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.hpp"
#include "sim/plan/astar.hpp"
#include "sim/world/moves.hpp"
#include "test_util.hpp"

namespace rlnav {

class GridEnvTest : public ::testing::Test {
 protected:
  std::filesystem::path d;
  void SetUp() override { d = test::temp_dir(); }
  std::shared_ptr<const World> world(const std::string& map, const std::string& extra = "") {
    test::write(d / "m.txt", map);
    return load_world(test::write(d / "w.yaml", "map: m.txt\ncell_size: 0.5\n" + extra));
  }
};

TEST_F(GridEnvTest, MovesRewardAndGoal) {
  GridEnv env(world("S...G\n"));
  env.reset(1);
  for (int i = 0; i < 3; ++i) {
    const auto r = env.step(0);  // east
    EXPECT_FALSE(r.terminated);
    EXPECT_DOUBLE_EQ(r.reward, -0.1);
  }
  const auto r = env.step(0);
  EXPECT_TRUE(r.terminated);
  EXPECT_FALSE(r.truncated);
  EXPECT_EQ(r.info.outcome, Outcome::Goal);
  EXPECT_DOUBLE_EQ(r.reward, 10.0 - 0.1);
  EXPECT_DOUBLE_EQ(r.info.path_m, 4.0 * env.world().map.resolution);
  EXPECT_EQ(r.info.steps, 4);
}

TEST_F(GridEnvTest, WallEdgeAndCornerCutAreIllegalCollisions) {
  GridEnv env(world(".#.\nS.G\n"));
  env.reset(0);
  auto r = env.step(4);  // west: off the map
  EXPECT_TRUE(r.terminated);
  EXPECT_TRUE(r.info.illegal);
  EXPECT_FALSE(r.info.filtered);
  EXPECT_EQ(r.info.outcome, Outcome::Wall);
  EXPECT_EQ(env.robot(), (CellXY{0, 0}));  // stays put
  EXPECT_DOUBLE_EQ(r.reward, -10.0);
  env.reset(0);
  env.step(0);                              // to (1, 0)
  EXPECT_FALSE(env.legal(2));               // north into '#'
  env.reset(0);
  EXPECT_FALSE(env.legal(1));               // NE would cut the corner (1, 1)
  r = env.step(1);
  EXPECT_EQ(r.info.outcome, Outcome::Wall);
}

TEST_F(GridEnvTest, TruncationIsNotTermination) {
  GridEnv env(world("S.....G\n", "max_steps: 3\n"));
  env.reset(0);
  env.step(0);
  env.step(4);
  const auto r = env.step(0);
  EXPECT_TRUE(r.truncated);
  EXPECT_FALSE(r.terminated);
  EXPECT_TRUE(env.done());
}

TEST_F(GridEnvTest, EnteringOrSwappingWithObstacleCollides) {
  // Obstacle shuttles on row 1 between (2, 1) and (0, 1) at full speed.
  const auto w = world("...\nS.G\n", "goal: {cell: [2, 0]}\ndynamic_obstacles:\n"
                                       "  - {speed_ratio: 1.0, waypoints: [[2, 1], [0, 1]], loop: true}\n");
  GridEnv env(w);
  env.reset(0);
  EXPECT_EQ(env.obstacle(0), (CellXY{2, 1}));
  // Step 1: obstacle moves to (1, 1); the robot moving NE to (1, 1) enters its cell.
  auto r = env.step(1);
  EXPECT_TRUE(r.terminated);
  EXPECT_EQ(r.info.outcome, Outcome::Obstacle);
  EXPECT_DOUBLE_EQ(r.reward, -10.0 - 0.1 * kSqrt2);
  // Swap: robot at (0, 0) -> wait... place the robot under the obstacle's path instead.
  env.reset(0);
  env.step(0);  // robot (1, 0); obstacle (1, 1)
  EXPECT_EQ(env.obstacle(0), (CellXY{1, 1}));
  r = env.step(2);  // robot north to (1, 1) while the obstacle moves on to (0, 1): no collision
  EXPECT_FALSE(r.terminated);
  env.reset(0);
  env.step(0);      // robot (1, 0), obstacle (1, 1)
  env.place({0, 1});
  r = env.step(0);  // robot (0,1) -> (1,1) while obstacle (1,1) -> (0,1): a swap
  EXPECT_EQ(r.info.outcome, Outcome::Obstacle);
}

TEST_F(GridEnvTest, TabularStateIsMarkovInObstaclePhase) {
  const auto w = world("S...\n...G\n", "dynamic_obstacles:\n  - {speed_ratio: 0.5, waypoints: [[0, 0], [1, 0]], loop: true}\n");
  GridEnv env(w);
  EXPECT_EQ(env.schedule().num_phases(), 4);
  EXPECT_EQ(env.num_states(), 8 * 4);
  const auto o0 = env.reset(0);
  const auto r1 = env.step(0);
  const auto r2 = env.step(4);  // back to the start cell, two steps later
  EXPECT_NE(o0.state, r2.state);
  EXPECT_EQ(o0.state / 4, r2.state / 4);  // same cell
  (void)r1;
  GridEnv cell_only(w, {}, TabularState::Cell);
  EXPECT_EQ(cell_only.num_states(), 8);
}

TEST_F(GridEnvTest, ContinuousActionsMapToNearestMove) {
  EXPECT_EQ(move_from_direction(1, 0), 0);
  EXPECT_EQ(move_from_direction(0.9f, 1.1f), 1);
  EXPECT_EQ(move_from_direction(0, 1), 2);
  EXPECT_EQ(move_from_direction(-1, 0), 4);
  EXPECT_EQ(move_from_direction(0.2f, -1), 6);
  EXPECT_EQ(move_from_direction(1, -1), 7);
  EXPECT_EQ(move_from_direction(0, 0), 0);
  // Exact tie at 22.5 degrees goes to the higher angle (floor(x + 0.5)).
  EXPECT_EQ(move_from_direction(std::cos(M_PI / 8), std::sin(M_PI / 8)), 1);
  GridEnv env(world("S...G\n"));
  env.reset(0);
  EXPECT_EQ(env.step_continuous(0.7f, 0.1f).info.path_m, env.world().map.resolution);
}

TEST_F(GridEnvTest, ShapingIsPotentialBasedAndTelescopes) {
  GridRewardConfig rc;
  rc.shaping = true;
  rc.shaping_scale = 0.5;
  rc.shaping_gamma = 1.0;  // with gamma 1 the shaping terms sum to Phi(goal) - Phi(start)
  GridEnv env(world("S....\n.....\n....G\n"), rc);
  GridEnv plain(world("S....\n.....\n....G\n"));
  env.reset(0);
  plain.reset(0);
  const double d0 = env.distance_to_goal()[env.world().map.index(env.world().start)];
  double shaped = 0, base = 0;
  for (int m : {7, 0, 7, 0}) {
    shaped += env.step(m).reward;
    base += plain.step(m).reward;
  }
  EXPECT_NEAR(shaped - base, 0.5 * d0, 1e-9);
}

TEST_F(GridEnvTest, FeaturesAreNamedAndBounded) {
  GridEnv env(world("S...\n.#..\n...G\n"));
  const auto o = env.reset(0);
  ASSERT_EQ(o.obs->size(), GridEnv::feature_names().size());
  EXPECT_EQ(GridEnv::feature_names()[0], "x");
  EXPECT_EQ(env.spec().observation.names, GridEnv::feature_names());
  EXPECT_TRUE(env.spec().observation.contains(*o.obs));
  for (float f : *o.obs) {
    EXPECT_GE(f, -1.0f);
    EXPECT_LE(f, 1.0f);
  }
}

TEST_F(GridEnvTest, TheFilterReplacesIllegalMovesByTheNearestLegal) {
  GridEnv env(world(".#.\nS.G\n"));
  env.set_filter(true);
  env.reset(0);
  env.step(0);           // to (1, 0), under the '#'
  auto r = env.step(2);  // N into the wall; NW and NE would cut its corners: W is nearest
  EXPECT_TRUE(r.info.illegal);
  EXPECT_TRUE(r.info.filtered);
  EXPECT_EQ(r.info.executed, std::vector<float>{4.0f});
  EXPECT_FALSE(r.terminated);
  EXPECT_EQ(env.robot(), (CellXY{0, 0}));
  r = env.step(0);  // legal: left alone
  EXPECT_FALSE(r.info.illegal);
  EXPECT_FALSE(r.info.filtered);
  EXPECT_EQ(r.info.executed, std::vector<float>{0.0f});
}

TEST_F(GridEnvTest, ExpertFollowsTheOptimalPath) {
  const auto w = load_world(test::source_dir() + "/worlds/paper30.yaml");
  GridEnv env(w);
  env.reset(0);
  EXPECT_NEAR(env.reference_length_m(), env.optimal_path().length * 0.25, 1e-12);
  EnvAction a;
  TimeStep ts;
  int n = 0;
  while (!env.done() && env.expert_action(a)) {
    ts = env.step(a);
    ++n;
  }
  // The obstacle may block the gap; where it does not, the expert arrives on the optimum.
  if (ts.info.outcome == Outcome::Goal) {
    EXPECT_NEAR(ts.info.path_m, env.reference_length_m(), 1e-9);
    // ... one move per step: the time ratio's reference is the expert's time.
    EXPECT_NEAR(ts.info.time_s, env.reference_time_s(), 1e-9);
  }
  EXPECT_NEAR(env.reference_time_s(), static_cast<double>(env.optimal_path().cells.size() - 1) * w->control_dt, 1e-12);
  EXPECT_EQ(n, ts.info.steps);
}

TEST_F(GridEnvTest, UnreachableGoalIsNoAnswer) {
  EXPECT_THROW(GridEnv(world("S#G\n")), NoAnswer);
}

TEST_F(GridEnvTest, SameSeedSameTrajectory) {
  const auto w = load_world(test::source_dir() + "/worlds/paper30.yaml");
  GridEnv a(w), b(w);
  a.reset(9);
  b.reset(9);
  Rng rng(4);
  for (int i = 0; i < 150 && !a.done(); ++i) {
    const int m = static_cast<int>(rng.below(8));
    const auto ra = a.step(m), rb = b.step(m);
    EXPECT_EQ(ra.state, rb.state);
    EXPECT_EQ(*ra.obs, *rb.obs);
    EXPECT_EQ(ra.reward, rb.reward);
    EXPECT_EQ(ra.terminated, rb.terminated);
  }
}

}  // namespace rlnav
