#include "experiments/run/stats.hpp"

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

TEST(Stats, InterquartileMeanAsScipysTrimMean) {
  EXPECT_TRUE(std::isnan(iqm({})));
  EXPECT_DOUBLE_EQ(iqm({3, 1, 2}), 2.0);                 // n = 3: nothing cut
  EXPECT_DOUBLE_EQ(iqm({1, 2, 3, 100}), 2.5);            // one cut from each end
  EXPECT_DOUBLE_EQ(iqm({-50, 1, 2, 3, 4, 5, 6, 1000}), 3.5);
  // An outlier moves the mean, not the IQM.
  EXPECT_DOUBLE_EQ(iqm({1, 2, 3, 4, 5, 6, 7, 1e9}), iqm({1, 2, 3, 4, 5, 6, 7, 8}));
}

// Coverage against a known distribution: over many samples of 40 draws of N(0, 1), the 95%
// intervals of the mean and the IQM (both 0 for a symmetric distribution) hold it about 95% of
// the time (a percentile bootstrap of 40 runs under-covers slightly: 90-97% is accepted).
TEST(Stats, StratifiedBootstrapCoversTheTrueValue) {
  Rng rng(17);
  int cover_mean = 0, cover_iqm = 0;
  const int trials = 300;
  for (int k = 0; k < trials; ++k) {
    std::vector<double> a, b;
    for (int i = 0; i < 20; ++i) a.push_back(rng.normal());
    for (int i = 0; i < 20; ++i) b.push_back(rng.normal());
    const Interval m = stratified_bootstrap({a, b}, mean, static_cast<std::uint64_t>(k), 500);
    const Interval q = stratified_bootstrap({a, b}, iqm, static_cast<std::uint64_t>(k), 500);
    cover_mean += m.lo <= 0 && 0 <= m.hi;
    cover_iqm += q.lo <= 0 && 0 <= q.hi;
    ASSERT_LE(m.lo, m.point);
    ASSERT_GE(m.hi, m.point);
  }
  EXPECT_GE(cover_mean, 0.90 * trials);
  EXPECT_LE(cover_mean, 0.97 * trials);
  EXPECT_GE(cover_iqm, 0.90 * trials);
  EXPECT_LE(cover_iqm, 0.98 * trials);
  // Strata are kept: a task with one run contributes that run to every resample.
  const Interval one = stratified_bootstrap({{7.0}, {1.0, 3.0}}, mean, 1, 200);
  EXPECT_DOUBLE_EQ(one.point, 11.0 / 3.0);
  EXPECT_GE(one.lo, 3.0);
  EXPECT_LE(one.hi, 13.0 / 3.0);
}

TEST(Stats, ProbabilityOfImprovement) {
  const Interval same = probability_of_improvement({{1, 2, 3}}, {{1, 2, 3}}, 1);
  EXPECT_DOUBLE_EQ(same.point, 0.5);
  EXPECT_DOUBLE_EQ(probability_of_improvement({{5, 6}}, {{1, 2}}, 1).point, 1.0);
  EXPECT_DOUBLE_EQ(probability_of_improvement({{1, 2}}, {{5, 6}}, 1).point, 0.0);
  // Shifted normals: P(X > Y) for X ~ N(1, 1), Y ~ N(0, 1) is Phi(1 / sqrt 2) = 0.7602.
  Rng rng(5);
  std::vector<double> x, y;
  for (int i = 0; i < 400; ++i) x.push_back(rng.normal(1.0, 1.0)), y.push_back(rng.normal());
  const Interval p = probability_of_improvement({x}, {y}, 3, 500);
  EXPECT_NEAR(p.point, 0.7602, 0.03);
  EXPECT_LT(p.lo, 0.7602);
  EXPECT_GT(p.hi, 0.7602);
  EXPECT_TRUE(std::isnan(probability_of_improvement({}, {}, 1).point));
}

}  // namespace rlnav::exp
