#include "experiments/run/soak.hpp"

#include <gtest/gtest.h>

#include "test_util.hpp"

namespace rlnav::exp {

static std::string paper(const std::string& f) { return test::source_dir() + "/experiments/paper/" + f; }

// Short soaks of both tiers (the long ones are measured: docs/testing.md#soaks): memory stays flat
// after the warm-up; under the sanitizers, which keep freed memory quarantined, only that nothing
// is reported.
TEST(Soak, GridEpisodesKeepMemoryFlat) {
  const SoakResult r = soak(load_run_config(paper("grid_q_learning.yaml")), 100000000, test::under_sanitizer() ? 300 : 3000, 1);
  EXPECT_EQ(r.episodes, test::under_sanitizer() ? 300 : 3000);
  EXPECT_GT(r.rss_start_mb, 0);
  if (!test::under_sanitizer()) {
    EXPECT_LT(r.rss_end_mb - r.rss_warm_mb, 4.0);
  }
}

TEST(Soak, PhysicsStepsKeepMemoryFlat) {
  const SoakResult r = soak(load_run_config(paper("physics_improved_ddpg.yaml")), test::under_sanitizer() ? 1500 : 15000, 1000000, 2);
  EXPECT_EQ(r.steps, test::under_sanitizer() ? 1500 : 15000);
  EXPECT_GT(r.episodes, 0);  // random actions end episodes at walls long before the time limit
  if (!test::under_sanitizer()) {
    EXPECT_LT(r.rss_end_mb - r.rss_warm_mb, 4.0);
  }
}

}  // namespace rlnav::exp
