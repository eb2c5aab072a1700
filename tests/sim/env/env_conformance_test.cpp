// Conformance of every Env (the interface in sim/env/env.hpp), as dm_env's test mixin and
// Gymnasium's env checker do it: reset and step semantics, terminated vs truncated, finite
// observations inside their declared box, seeded determinism, stepping a finished episode.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <memory>

#include "core/rng.hpp"
#include "sim/env/grid_env.hpp"
#include "sim/env/robot_env.hpp"
#include "sim/sim_test_util.hpp"

namespace rlnav {
namespace {

using Factory = std::function<std::unique_ptr<Env>()>;

struct Case {
  const char* name;
  Factory make;
};

std::unique_ptr<Env> grid() {
  return std::make_unique<GridEnv>(load_world(test::source_dir() + "/worlds/paper30.yaml"));
}

std::unique_ptr<Env> physics() {
  RobotEnvConfig c;
  c.filter = true;
  return std::make_unique<RobotEnv>(std::vector<Scenario>{load_scenario(test::source_dir() + "/worlds/paper30.yaml")}, c);
}

std::unique_ptr<Env> physics_random_pairs() {
  RobotEnvConfig c;
  c.starts.random = true;
  return std::make_unique<RobotEnv>(std::vector<Scenario>{load_scenario(test::source_dir() + "/worlds/paper30.yaml")}, c);
}

std::unique_ptr<Env> physics_lidar_motion() {
  RobotEnvConfig c;
  c.lidar_motion = true;
  c.filter = true;
  return std::make_unique<RobotEnv>(std::vector<Scenario>{load_scenario(test::source_dir() + "/worlds/paper30.yaml")}, c);
}

EnvAction random_action(const EnvSpec& s, Rng& rng) {
  EnvAction a;
  if (s.num_actions > 0 && rng.bernoulli(0.5)) {
    a.index = static_cast<int>(rng.below(static_cast<std::uint64_t>(s.num_actions)));
    return a;
  }
  for (int i = 0; i < s.action.size(); ++i)
    a.value.push_back(static_cast<float>(rng.uniform(s.action.low[static_cast<std::size_t>(i)], s.action.high[static_cast<std::size_t>(i)])));
  return a;
}

struct Trace {
  std::vector<std::vector<float>> obs;
  std::vector<double> rewards;
  std::vector<Outcome> outcomes;
};

Trace rollout(Env& env, std::uint64_t seed, int max_steps, std::uint64_t action_seed) {
  Trace t;
  Rng rng(action_seed);
  TimeStep ts = env.reset(seed);
  t.obs.push_back(*ts.obs);
  for (int i = 0; i < max_steps && !env.done(); ++i) {
    ts = env.step(random_action(env.spec(), rng));
    t.obs.push_back(*ts.obs);
    t.rewards.push_back(ts.reward);
    t.outcomes.push_back(ts.info.outcome);
  }
  return t;
}

class EnvConformance : public ::testing::TestWithParam<Case> {};

}  // namespace

TEST_P(EnvConformance, SpecIsConsistent) {
  auto env = GetParam().make();
  const EnvSpec& s = env->spec();
  EXPECT_TRUE(s.tier == Tier::Grid || s.tier == Tier::Physics);
  EXPECT_STREQ(to_string(s.tier), s.tier == Tier::Grid ? "grid" : "physics");
  EXPECT_GT(s.observation.size(), 0);
  EXPECT_EQ(s.observation.low.size(), s.observation.names.size());
  EXPECT_EQ(s.observation.high.size(), s.observation.names.size());
  EXPECT_EQ(s.action.size(), 2);
  for (int i = 0; i < s.observation.size(); ++i) EXPECT_LE(s.observation.low[static_cast<std::size_t>(i)], s.observation.high[static_cast<std::size_t>(i)]);
  EXPECT_GT(s.control_dt, 0);
  EXPECT_TRUE(env->done());  // before the first reset
}

TEST_P(EnvConformance, ResetAndStepSemantics) {
  auto env = GetParam().make();
  Rng rng(7);
  for (std::uint64_t ep = 0; ep < 3; ++ep) {
    TimeStep ts = env->reset(ep);
    EXPECT_FALSE(ts.terminated);
    EXPECT_FALSE(ts.truncated);
    EXPECT_EQ(ts.info.steps, 0);
    EXPECT_FALSE(env->done());
    EXPECT_GT(env->reference_length_m(), 0);
    ASSERT_NE(ts.obs, nullptr);
    EXPECT_TRUE(env->spec().observation.contains(*ts.obs));
    int steps = 0;
    while (!env->done() && steps < 2000) {
      ts = env->step(random_action(env->spec(), rng));
      ++steps;
      EXPECT_EQ(ts.info.steps, steps);
      EXPECT_TRUE(std::isfinite(ts.reward));
      EXPECT_TRUE(env->spec().observation.contains(*ts.obs)) << "step " << steps;
      for (float v : *ts.obs) ASSERT_TRUE(std::isfinite(v));
      EXPECT_FALSE(ts.terminated && ts.truncated);
      // Termination is a goal or a collision; truncation a time limit or a divergence.
      if (ts.terminated) {
        EXPECT_TRUE(ts.info.outcome == Outcome::Goal || is_collision(ts.info.outcome)) << to_string(ts.info.outcome);
      }
      if (ts.truncated) {
        EXPECT_TRUE(ts.info.outcome == Outcome::TimeLimit || ts.info.outcome == Outcome::Diverged);
      }
      if (!ts.terminated && !ts.truncated) {
        EXPECT_EQ(ts.info.outcome, Outcome::None);
      }
      EXPECT_EQ(env->done(), ts.terminated || ts.truncated);
      EXPECT_GE(ts.info.path_m, 0);
      EXPECT_NEAR(ts.info.time_s, steps * env->spec().control_dt, 1e-9);
    }
  }
}

TEST_P(EnvConformance, TheSameSeedGivesTheSameTrajectory) {
  auto a = GetParam().make(), b = GetParam().make();
  const Trace ta = rollout(*a, 11, 300, 3), tb = rollout(*b, 11, 300, 3);
  EXPECT_EQ(ta.obs, tb.obs);
  EXPECT_EQ(ta.rewards, tb.rewards);
  EXPECT_EQ(ta.outcomes, tb.outcomes);
  // And a reset env replays it after another episode.
  rollout(*a, 12, 50, 4);
  const Trace tc = rollout(*a, 11, 300, 3);
  EXPECT_EQ(ta.obs, tc.obs);
  EXPECT_EQ(ta.rewards, tc.rewards);
}

TEST_P(EnvConformance, SteppingAFinishedEpisodeIsAnError) {
  auto env = GetParam().make();
  EXPECT_DEATH(env->step(random_action(env->spec(), *std::make_unique<Rng>(1))), "");
  env->reset(0);
  Rng rng(2);
  while (!env->done()) env->step(random_action(env->spec(), rng));
  EXPECT_DEATH(env->step(random_action(env->spec(), rng)), "");
}

TEST_P(EnvConformance, TheExpertActsInTheActionBox) {
  auto env = GetParam().make();
  env->reset(0);
  EnvAction a;
  ASSERT_TRUE(env->expert_action(a));
  ASSERT_EQ(a.value.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_GE(a.value[i], env->spec().action.low[i]);
    EXPECT_LE(a.value[i], env->spec().action.high[i]);
  }
  SceneState s;
  env->scene(s);
  EXPECT_EQ(s.obstacles.size(), env->scene_info().world->dynamic_obstacles.size());
}

// What a recorder is told of the episode's world: the world itself, and on the physics tier the
// robot and the lidar where it is mounted.
TEST_P(EnvConformance, SceneInfoNamesTheEpisodesWorld) {
  auto env = GetParam().make();
  env->reset(1);
  const SceneInfo& info = env->scene_info();
  ASSERT_NE(info.world, nullptr);
  EXPECT_FALSE(info.world->file.empty());
  if (env->spec().tier == Tier::Physics) {
    ASSERT_NE(info.robot, nullptr);
    ASSERT_NE(info.lidar, nullptr);
    EXPECT_GT(info.lidar->beams, 0);
    EXPECT_GT(info.lidar_mount.translation().z(), 0.0);  // the Burger's lidar sits on top
  } else {
    EXPECT_EQ(info.robot, nullptr);
    EXPECT_EQ(info.lidar, nullptr);
  }
}

INSTANTIATE_TEST_SUITE_P(BothTiers, EnvConformance,
                         ::testing::Values(Case{"grid", grid}, Case{"physics", physics},
                                           Case{"physics_random_pairs", physics_random_pairs},
                                           Case{"physics_lidar_motion", physics_lidar_motion}),
                         [](const ::testing::TestParamInfo<Case>& i) { return std::string(i.param.name); });

}  // namespace rlnav
