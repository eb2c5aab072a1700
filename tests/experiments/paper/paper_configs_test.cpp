// The shipped paper configs (experiments/paper/*.yaml) learn what the report says they learn.
// The acceptance numbers come from `rlnav reproduce paper` over 10 seeds; these check one seed.
#include <gtest/gtest.h>

#include "experiments/run/run.hpp"
#include "test_util.hpp"

namespace rlnav::exp {

static RunResult run(const std::string& config) {
  RunOptions o;
  o.quiet = true;
  o.out_dir = (test::temp_dir() / "run").string();
  return run_training(load_run_config(test::source_dir() + "/experiments/paper/" + config), o);
}

TEST(PaperConfigs, ImprovedDdpgConvergesOnPaper30) {
  const auto r = run("grid_improved_ddpg.yaml");
  EXPECT_TRUE(r.metrics.converged);
  EXPECT_GE(r.metrics.final_success, 0.9);
  EXPECT_LE(r.metrics.path_ratio, 1.15);
}

TEST(PaperConfigs, TabularRunsAreFast) {
  // Not a timing assertion: 200 episodes must finish and be logged in full.
  const auto r = run("grid_q_learning.yaml");
  EXPECT_EQ(r.rows.size(), 200u);
}

}  // namespace rlnav::exp
