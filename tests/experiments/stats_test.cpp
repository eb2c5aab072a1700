#include "experiments/stats.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <tuple>

#include "core/rng.hpp"

namespace rlnav::exp {

TEST(Stats, WilsonIntervalAgainstPublishedValues) {
  // Newcombe (1998), Table I: 81/263 -> 0.2553 to 0.3662; 0/10 -> 0 to 0.2775; 10/10 -> 0.7225 to 1.
  auto [lo, hi] = wilson_ci(81, 263);
  EXPECT_NEAR(lo, 0.2553, 5e-4);
  EXPECT_NEAR(hi, 0.3662, 5e-4);
  std::tie(lo, hi) = wilson_ci(0, 10);
  EXPECT_EQ(lo, 0.0);
  EXPECT_NEAR(hi, 0.2775, 5e-4);
  std::tie(lo, hi) = wilson_ci(10, 10);
  EXPECT_NEAR(lo, 0.7225, 5e-4);
  EXPECT_EQ(hi, 1.0);
  std::tie(lo, hi) = wilson_ci(100, 100);
  EXPECT_NEAR(lo, 0.963, 5e-4);
}

TEST(Stats, BootstrapCoversTheMeanOfANormalSample) {
  // 200 draws of N(5, 1): the mean's 95% interval is about 5 +- 1.96 / sqrt(200) = +-0.139 wide.
  Rng rng(3);
  std::vector<double> v;
  for (int i = 0; i < 200; ++i) v.push_back(rng.normal(5.0, 1.0));
  const auto [lo, hi] = bootstrap_ci(v, 9);
  EXPECT_LT(lo, mean(v));
  EXPECT_GT(hi, mean(v));
  EXPECT_NEAR(hi - lo, 2 * 1.96 / std::sqrt(200.0), 0.05);
  EXPECT_EQ(bootstrap_ci(v, 9), bootstrap_ci(v, 9));  // seeded
}

}  // namespace rlnav::exp
