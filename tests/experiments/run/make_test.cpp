#include "experiments/run/make.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/error.hpp"
#include "core/fs.hpp"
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
  EXPECT_EQ(g.kind, "policy");
  EXPECT_EQ(g.episode, 5);
  EXPECT_EQ(r.policy, "the policy after episode 5");
}

// An evaluation on several worlds reads the checkpoint once and shares its policy: each world's
// episodes are what evaluating it alone gives; a world of another size is loaded on its own, and
// refused as the Q-table does not fit it.
TEST(Make, WorldsOfOneEvaluationShareThePolicyAndGiveWhatEachAloneGives) {
  const auto d = maze_dir();
  RunOptions o;
  o.out_dir = (d / "run").string();
  o.quiet = true;
  run_training(load_run_config(test::write(d / "c.yaml", "world: maze.yaml\nseed: 3\nagent: {type: q_learning, epsilon: {schedule: fixed, value: 0.2}}\n"
                                                           "train: {episodes: 30}\n")),
               o);
  const std::string ck = (d / "run" / "checkpoint.bin").string();
  const std::string maze = fs::absolute(d / "maze.yaml").lexically_normal().string();
  const std::string other = fs::absolute(d / "other.yaml").lexically_normal().string();
  const CheckpointEval both = evaluate_checkpoint(ck, {other, maze}, 7, 4, false);
  ASSERT_EQ(both.worlds.size(), 2u);
  for (const auto& [w, s] : both.worlds) {
    const CheckpointEval alone = evaluate_checkpoint(ck, {w}, 7, 4, false);
    EXPECT_EQ(to_json(s), to_json(alone.pooled)) << w;
  }
  EXPECT_EQ(both.policy, "the policy after episode 30");
  test::write(d / "small.txt", "S.\n.G\n");
  test::write(d / "small.yaml", "map: small.txt\ncell_size: 0.25\nmax_steps: 60\n");
  EXPECT_THROW(load_checkpoint(ck, {(d / "small.yaml").string()}), InputError);
  EXPECT_THROW(evaluate_checkpoint(ck, {maze, (d / "small.yaml").string()}, 1, 0, false), InputError);
}

// train.keep_best: the checkpoint holds the kept policy, and what evaluates or films it says so
// (the film was numbered as the last episode, and eval said nothing of which policy it was).
TEST(Make, AKeptPolicyIsNamedByTheEpisodeItComesFrom) {
  const auto d = maze_dir();
  RunOptions o;
  o.out_dir = (d / "run").string();
  o.quiet = true;
  const RunResult res =
      run_training(load_run_config(test::write(d / "c.yaml", "world: maze.yaml\nseed: 2\nagent: {type: q_learning, epsilon: {schedule: fixed, value: 0.1}}\n"
                                                             "train: {episodes: 40, test_every: 10, test_episodes: 3, keep_best: true}\n")),
                   o);
  ASSERT_GT(res.kept_episode, 0);
  EXPECT_EQ(res.test_episodes, 3);
  const LoadedRun r = load_checkpoint((d / "run" / "checkpoint.bin").string());
  EXPECT_TRUE(r.kept);
  EXPECT_EQ(r.policy_episode, res.kept_episode);
  EXPECT_NE(r.policy.find("the kept policy (train.keep_best) of episode " + std::to_string(res.kept_episode)), std::string::npos)
      << r.policy;
  const EpisodeRecord g = greedy_episode((d / "run" / "checkpoint.bin").string());
  EXPECT_EQ(g.kind, "kept policy");
  EXPECT_EQ(g.episode, res.kept_episode);
  const CheckpointEval e = evaluate_checkpoint((d / "run" / "checkpoint.bin").string(), {}, 2, 1, false);
  EXPECT_EQ(e.policy_episode, res.kept_episode);
  const auto summary = nlohmann::json::parse(read_text_file(d / "run" / "summary.json"));
  EXPECT_EQ(summary.at("checkpoint_policy"), "kept");
  EXPECT_EQ(summary.at("kept_policy_episode"), res.kept_episode);
  EXPECT_EQ(summary.at("final_success_window"), 40);
  EXPECT_EQ(summary.at("final_success_evaluations"), 40);
}

// Found by a probe: an old policy-only checkpoint with NaN weights, or with bytes after the
// policy, was evaluated and filmed with exit 0.
TEST(Make, PolicyOnlyCheckpointsAreCheckedLikeFullOnes) {
  const auto d = maze_dir();
  const std::string cfg_text = "world: ../maze.yaml\nseed: 2\nagent: {type: ddpg, hidden: 8, batch: 4, warmup: 4, buffer: 64}\n"
                               "train: {episodes: 1}\n";
  const RunConfig cfg = load_run_config(test::write(d / "old" / "config.resolved.yaml", cfg_text));
  auto env = make_env(cfg);
  auto learner = make_learner(cfg, env->spec());
  std::ostringstream policy;
  learner->save(policy);
  const std::string good = policy.str();
  test::write(d / "old" / "checkpoint.bin", good);
  EXPECT_NO_THROW(load_checkpoint((d / "old" / "checkpoint.bin").string()));
  test::write(d / "old" / "checkpoint.bin", good + "xx");
  EXPECT_THROW(load_checkpoint((d / "old" / "checkpoint.bin").string()), InputError);
  // NaN in every float of the second half (the actor's weights lie there).
  std::string nan = good;
  const float q = std::numeric_limits<float>::quiet_NaN();
  for (std::size_t at = (nan.size() / 2) & ~std::size_t{3}; at + 4 <= nan.size() - 8; at += 4) std::memcpy(&nan[at], &q, 4);
  test::write(d / "old" / "checkpoint.bin", nan);
  try {
    load_checkpoint((d / "old" / "checkpoint.bin").string());
    ADD_FAILURE() << "a NaN policy was loaded";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("checkpoint.bin"), std::string::npos) << e.what();
  }
}

}  // namespace rlnav::exp
