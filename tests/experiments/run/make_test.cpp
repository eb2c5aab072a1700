#include "experiments/run/make.hpp"

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "experiments/run/trainer.hpp"
#include "sim/env/grid_env.hpp"
#include "test_util.hpp"

namespace rlnav::exp {

namespace fs = std::filesystem;

namespace {
fs::path maze_dir() {
  const auto d = test::temp_dir();
  test::write(d / "maze.txt", "S.#....\n..#.##.\n..#..#.\n.....#G\n");
  test::write(d / "maze.yaml", "map: maze.txt\ncell_size: 0.25\nmax_steps: 60\n");
  test::write(d / "other.txt", "S......\n.......\n.......\n......G\n");  // the maze's size: the Q-table fits
  test::write(d / "other.yaml", "map: other.txt\ncell_size: 0.25\nmax_steps: 60\n");
  return d;
}
}  // namespace

TEST(Make, EnvsAreCheckedAndCarryTheConfigsFilter) {
  const auto d = maze_dir();
  const RunConfig cfg = load_run_config(test::write(d / "c.yaml", "world: maze.yaml\nagent: {type: q_learning, epsilon: {schedule: fixed, value: 0.1}}\n"
                                                                   "prior: {filter_illegal: true}\ntrain: {episodes: 1}\n"));
  auto env = make_env(cfg);
  ASSERT_NE(dynamic_cast<GridEnv*>(&env->inner()), nullptr);
  env->reset(1);
  EXPECT_THROW(env->step(EnvAction{99, {}}), InputError);  // the CheckedEnv's check
  const TimeStep ts = env->step(EnvAction{4, {}});           // west off the map: filtered
  EXPECT_TRUE(ts.info.illegal && ts.info.filtered);
}

TEST(Make, ACheckpointLoadsWithItsFolderAndOtherWorlds) {
  const auto d = maze_dir();
  RunOptions o;
  o.out_dir = (d / "run").string();
  o.quiet = true;
  run_training(load_run_config(test::write(d / "c.yaml", "world: maze.yaml\nseed: 2\nagent: {type: q_learning, epsilon: {schedule: fixed, value: 0.1}}\n"
                                                           "train: {episodes: 5}\n")),
               o);
  const LoadedRun r = load_checkpoint((d / "run" / "checkpoint.bin").string());
  EXPECT_EQ(r.cfg.seed, 2u);
  const LoadedRun w = load_checkpoint((d / "run" / "checkpoint.bin").string(), {(d / "other.yaml").string()});
  EXPECT_EQ(w.env->scene_info().world->file, fs::absolute(d / "other.yaml").lexically_normal().string());
  EXPECT_THROW(load_checkpoint((d / "run" / "nope.bin").string()), InputError);
  EXPECT_THROW(load_checkpoint((d / "run" / "checkpoint.bin").string(), {}, true), InputError);  // random pairs: physics only
  const EpisodeRecord g = greedy_episode((d / "run" / "checkpoint.bin").string());
  EXPECT_EQ(g.kind, "greedy");
  EXPECT_EQ(g.episode, 5);
}

}  // namespace rlnav::exp
