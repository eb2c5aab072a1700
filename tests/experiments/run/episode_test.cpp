#include "experiments/run/episode.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "core/thread_pool.hpp"
#include "experiments/run/make.hpp"
#include "test_util.hpp"

namespace rlnav::exp {

namespace {
RunConfig maze_config(const std::string& agent) {
  const auto d = test::temp_dir();
  test::write(d / "maze.txt", "S.#....\n..#.##.\n..#..#.\n.....#G\n");
  test::write(d / "maze.yaml", "map: maze.txt\ncell_size: 0.25\nmax_steps: 60\n");
  return load_run_config(test::write(d / "c.yaml", "world: maze.yaml\nseed: 1\nagent:\n" + agent + "train: {episodes: 5}\n"));
}
}  // namespace

TEST(Episode, SplIsSuccessWeightedByPathLength) {
  EXPECT_DOUBLE_EQ(spl(true, 2.0, 4.0), 0.5);
  EXPECT_DOUBLE_EQ(spl(true, 2.0, 1.5), 1.0);  // shorter than the reference still scores 1
  EXPECT_DOUBLE_EQ(spl(false, 2.0, 2.0), 0.0);
}

TEST(Episode, StatsAddUpAndDemonstrationsFollowTheExpert) {
  const RunConfig cfg = maze_config("  type: ddpg\n  hidden: 8\n  batch: 4\n  warmup: 4\n  buffer: 256\n");
  auto env = make_env(cfg);
  auto learner = make_learner(cfg, env->spec());
  std::vector<EnvAction> log;
  EpisodeControl ctl;
  ctl.log = &log;
  const EpisodeStats demo = run_episode(*env, *learner, EpisodeMode::Demo, 3, nullptr, 0, "demo", &ctl);
  EXPECT_EQ(demo.outcome, Outcome::Goal);  // the A* expert reaches the goal
  EXPECT_EQ(static_cast<int>(log.size()), demo.steps);
  EXPECT_NEAR(demo.path_m, env->reference_length_m(), 1e-9);
  // A replayed prefix reproduces the episode: the same seed and actions, the same end.
  std::vector<EnvAction> prefix(log.begin(), log.begin() + 3);
  EpisodeControl replay;
  replay.replay = &prefix;
  const EpisodeStats again = run_episode(*env, *learner, EpisodeMode::Demo, 3, nullptr, 0, "demo", &replay);
  EXPECT_EQ(again.steps, demo.steps);
  EXPECT_EQ(again.ret, demo.ret);
}

TEST(Episode, EvaluationCountsEveryOutcomeAndIsSeeded) {
  const RunConfig cfg = maze_config("  type: q_learning\n  epsilon: {schedule: fixed, value: 0.1}\n");
  auto env = make_env(cfg);
  auto learner = make_learner(cfg, env->spec());
  const EvalSummary a = evaluate(*env, *learner, 6, 9, cfg), b = evaluate(*env, *learner, 6, 9, cfg);
  EXPECT_EQ(a.episodes, 6);
  EXPECT_EQ(a.successes + a.wall + a.obstacle + a.time_limit + a.diverged, 6);
  EXPECT_DOUBLE_EQ(a.success_rate + a.wall_rate + a.obstacle_rate + a.time_limit_rate + a.diverged_rate, 1.0);
  EXPECT_LE(a.success_lo, a.success_rate);
  EXPECT_GE(a.success_hi, a.success_rate);
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_EQ(std::isnan(a.mean_path_m), a.successes == 0);
  // Recorded test episodes are named for rlnav render.
  const auto d = test::temp_dir();
  evaluate(*env, *learner, 3, 9, cfg, (d / "rec").string(), 2);
  EXPECT_TRUE(std::filesystem::exists(d / "rec" / "test_000001.json"));
  EXPECT_FALSE(std::filesystem::exists(d / "rec" / "test_000002.json"));
}

// The test set's episodes shared among threads: the serial summary bit for bit, on one world
// and on a generated world per episode (whose references change at each reset).
TEST(Episode, ParallelEvaluationIsTheSerialOneBitForBit) {
  const auto d = test::temp_dir();
  test::write(d / "maze.txt", "S.#....\n..#.##.\n..#..#.\n.....#G\n");
  test::write(d / "maze.yaml", "map: maze.txt\ncell_size: 0.25\nmax_steps: 60\n");
  const RunConfig grid = load_run_config(test::write(
      d / "c.yaml", "world: maze.yaml\nseed: 1\nagent: {type: ddpg, hidden: 8, batch: 4, warmup: 4, buffer: 256}\ntrain: {episodes: 5}\n"));
  std::string rows;
  for (int y = 0; y < 8; ++y) rows += (y == 0 || y == 7) ? std::string(12, '#') + "\n" : "#" + std::string(10, '.') + "#\n";
  test::write(d / "room.txt", rows);
  test::write(d / "room.yaml", "map: room.txt\ncell_size: 0.25\nstart: {cell: [2, 3], yaw: 0}\ngoal: {cell: [9, 4]}\n"
                               "time_limit_s: 8\nrobot: " + test::source_dir() + "/robots/turtlebot3_burger/turtlebot3_burger.urdf\n");
  const std::string agent = "agent: {type: ddpg, hidden: 16, warmup: 10, batch: 4}\ntrain: {episodes: 5}\n";
  const RunConfig cfgs[] = {
      grid, load_run_config(test::write(d / "g.yaml", "world: room.yaml\nseed: 4\nenv: {tier: physics, worlds: {generate: {kinds: [pillars, rooms], "
                                                "seed: 3, size: [16, 12]}}}\n" + agent))};
  for (const RunConfig& cfg : cfgs) {
    auto serial = make_env(cfg), a = make_env(cfg), b = make_env(cfg);
    auto learner = make_learner(cfg, serial->spec());
    for (int e = 0; e < 10; ++e) run_episode(*serial, *learner, EpisodeMode::Train, 100 + static_cast<std::uint64_t>(e));
    const EvalSummary s = evaluate(*serial, *learner, 7, 5, cfg);
    ThreadPool pool(2);
    const EvalSummary p = evaluate_parallel({a.get(), b.get()}, *learner, 7, 5, pool);
    EXPECT_EQ(p.episodes, s.episodes);
    EXPECT_EQ(p.successes, s.successes);
    EXPECT_EQ(p.wall, s.wall);
    EXPECT_EQ(p.obstacle, s.obstacle);
    EXPECT_EQ(p.time_limit, s.time_limit);
    EXPECT_EQ(p.steps, s.steps);
    EXPECT_EQ(p.spl, s.spl);
    EXPECT_EQ(std::isnan(p.mean_path_m), std::isnan(s.mean_path_m));
    if (!std::isnan(s.mean_path_m)) {
      EXPECT_EQ(p.mean_path_m, s.mean_path_m);
    }
    EXPECT_EQ(p.success_lo, s.success_lo);
    EXPECT_GT(s.steps, 7);
  }
}

TEST(Episode, PoolingAddsCountsAndWeighsMeans) {
  EvalSummary a, b;
  a.episodes = 10, a.successes = 5, a.wall = 5, a.steps = 100, a.spl = 0.4, a.mean_path_m = 2.0, a.mean_time_to_goal_s = 10;
  a.mean_time_ratio = 2.0;
  b.episodes = 30, b.successes = 30, b.steps = 300, b.spl = 0.8, b.mean_path_m = 4.0, b.mean_time_to_goal_s = 20;
  b.mean_time_ratio = 1.5;
  const EvalSummary p = pool({a, b});
  EXPECT_EQ(p.episodes, 40);
  EXPECT_EQ(p.successes, 35);
  EXPECT_EQ(p.steps, 400);
  EXPECT_DOUBLE_EQ(p.success_rate, 35.0 / 40);
  EXPECT_DOUBLE_EQ(p.wall_rate, 5.0 / 40);
  EXPECT_DOUBLE_EQ(p.spl, (0.4 * 10 + 0.8 * 30) / 40);
  EXPECT_DOUBLE_EQ(p.mean_path_m, (2.0 * 5 + 4.0 * 30) / 35);
  EXPECT_DOUBLE_EQ(p.mean_time_ratio, (2.0 * 5 + 1.5 * 30) / 35);
  EXPECT_LT(p.success_lo, p.success_rate);
  EvalSummary none;
  none.episodes = 4;
  none.mean_path_m = NAN;
  EXPECT_TRUE(std::isnan(pool({none}).mean_path_m));
}

}  // namespace rlnav::exp
