#include "experiments/config.hpp"

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "test_util.hpp"

namespace rlnav::exp {

static std::string paper(const std::string& f) { return test::source_dir() + "/experiments/paper/" + f; }

static std::string error_of(const std::string& file, const std::vector<std::string>& sets) {
  try {
    load_run_config(file, sets);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(RunConfig, PaperConfigsParseWithThePapersParameters) {
  const auto q = load_run_config(paper("grid_q_learning.yaml"));
  EXPECT_EQ(q.agent.type, "q_learning");
  EXPECT_DOUBLE_EQ(q.agent.tabular.alpha, 0.85);
  EXPECT_DOUBLE_EQ(q.agent.tabular.gamma, 0.8);
  EXPECT_DOUBLE_EQ(q.agent.tabular.epsilon.start, 0.2);
  const auto d = load_run_config(paper("grid_dyna_q.yaml"));
  EXPECT_EQ(d.agent.tabular.planning_steps, 25);
  for (const char* f : {"grid_sarsa.yaml", "grid_ddpg.yaml", "grid_td3.yaml", "grid_improved_ddpg.yaml"})
    EXPECT_NO_THROW(load_run_config(paper(f))) << f;
  const auto imp = load_run_config(paper("grid_improved_ddpg.yaml"));
  EXPECT_TRUE(imp.agent.ddpg.prioritized);
  EXPECT_TRUE(imp.agent.ddpg.ou_noise);
  EXPECT_EQ(imp.agent.ddpg.epsilon.kind, agent::EpsilonConfig::Kind::Adaptive);
  EXPECT_TRUE(imp.prior.filter_illegal);
  EXPECT_TRUE(imp.reward.shaping);
  EXPECT_DOUBLE_EQ(imp.reward.shaping_gamma, imp.agent.ddpg.gamma);
}

TEST(RunConfig, OverridesAreTypedAndValidated) {
  const auto c = load_run_config(paper("grid_q_learning.yaml"),
                                 {"agent.alpha=0.5", "train.episodes=7", "reward.shaping=true", "seed=3"});
  EXPECT_DOUBLE_EQ(c.agent.tabular.alpha, 0.5);
  EXPECT_EQ(c.train.episodes, 7);
  EXPECT_TRUE(c.reward.shaping);
  EXPECT_EQ(c.seed, 3u);
  EXPECT_NE(error_of(paper("grid_q_learning.yaml"), {"agent.alpha=abc"}).find("agent.alpha"), std::string::npos);
  EXPECT_NE(error_of(paper("grid_q_learning.yaml"), {"agent.alpha=1.5"}).find("[0, 1]"), std::string::npos);
  EXPECT_NE(error_of(paper("grid_q_learning.yaml"), {"agent.colour=red"}).find("unknown key 'agent.colour'"),
            std::string::npos);
  EXPECT_NE(error_of(paper("grid_q_learning.yaml"), {"noequals"}).find("key=value"), std::string::npos);
  EXPECT_NE(error_of(paper("grid_q_learning.yaml"), {"train.episodes=0"}).find("train.episodes"), std::string::npos);
  EXPECT_NE(error_of(paper("grid_q_learning.yaml"), {"agent.type=dqn"}).find("unknown agent"), std::string::npos);
  EXPECT_NE(error_of(paper("grid_q_learning.yaml"), {"agent=3"}).find("mapping"), std::string::npos);
  EXPECT_NE(error_of(paper("grid_improved_ddpg.yaml"), {"agent.noise.kind=pink"}).find("gaussian or ou"),
            std::string::npos);
}

TEST(RunConfig, MissingWorldAndBadFile) {
  const auto d = test::temp_dir();
  const std::string f = test::write(d / "c.yaml", "world: nowhere.yaml\nagent: {type: q_learning, epsilon: {value: 0.1}}\ntrain: {}\n");
  EXPECT_NE(error_of(f, {}).find("nowhere.yaml"), std::string::npos);
  const std::string g = test::write(d / "g.yaml", "world: [unclosed\n");
  EXPECT_NE(error_of(g, {}).find("g.yaml"), std::string::npos);
  EXPECT_NE(error_of((d / "absent.yaml").string(), {}).find("absent.yaml"), std::string::npos);
}

}  // namespace rlnav::exp
