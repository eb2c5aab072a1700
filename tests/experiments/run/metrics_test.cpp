#include "experiments/run/metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace rlnav::exp {

static std::vector<EpisodeRow> rows(const std::string& evals) {
  std::vector<EpisodeRow> r;
  for (std::size_t i = 0; i < evals.size(); ++i) {
    EpisodeRow e;
    e.episode = static_cast<int>(i) + 1;
    e.steps = 10;
    e.illegal_actions = 1;
    e.evaluated = true;
    e.eval_success = evals[i] == '1';
    e.eval_path_length = 48.0;  // cells of 0.25 m
    e.eval_path_m = 12.0;
    e.cpu_time_s = 0.1 * static_cast<double>(i + 1);
    r.push_back(e);
  }
  return r;
}

TEST(Metrics, ConvergenceIsFirstOfTwentyGreedySuccesses) {
  const auto r = rows(std::string(5, '0') + std::string(19, '1') + "0" + std::string(20, '1') + std::string(5, '1'));
  const auto m = compute_metrics(r, 10.0);
  EXPECT_TRUE(m.converged);
  EXPECT_EQ(m.episodes_to_converge, 26);  // the first run of 19 is one short
  EXPECT_NEAR(m.cpu_s_to_converge, 2.6, 1e-12);
  EXPECT_EQ(m.steps_to_converge, 260);  // 10 steps in each of episodes 1..26
  EXPECT_NEAR(m.final_success, 44.0 / 50.0, 1e-12);  // the window is all 50 episodes
  EXPECT_NEAR(m.path_ratio, 1.2, 1e-12);
  EXPECT_NEAR(m.illegal_action_rate, 0.1, 1e-12);
}

TEST(Metrics, NeverConvergedCountsTheBudget) {
  const auto m = compute_metrics(rows(std::string(30, '0')), 10.0);
  EXPECT_FALSE(m.converged);
  EXPECT_EQ(m.episodes_to_converge, 30);
  EXPECT_EQ(m.steps_to_converge, 300);
  EXPECT_DOUBLE_EQ(m.final_success, 0.0);
  EXPECT_TRUE(std::isnan(m.path_ratio));
}

}  // namespace rlnav::exp
