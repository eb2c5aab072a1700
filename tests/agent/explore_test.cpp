#include "agent/explore.hpp"

#include <gtest/gtest.h>

#include <sstream>

#include <cmath>

namespace rlnav::agent {

TEST(Epsilon, FixedAndLinear) {
  EpsilonSchedule f({EpsilonConfig::Kind::Fixed, 0.2});
  f.end_episode(true);
  EXPECT_DOUBLE_EQ(f.value(), 0.2);
  EpsilonConfig lc;
  lc.kind = EpsilonConfig::Kind::Linear;
  lc.start = 1.0;
  lc.end = 0.1;
  lc.decay_episodes = 10;
  EpsilonSchedule l(lc);
  EXPECT_DOUBLE_EQ(l.value(), 1.0);
  for (int i = 0; i < 5; ++i) l.end_episode(false);
  EXPECT_NEAR(l.value(), 0.55, 1e-12);
  for (int i = 0; i < 50; ++i) l.end_episode(false);
  EXPECT_NEAR(l.value(), 0.1, 1e-12);
}

TEST(Epsilon, AdaptiveFallsWithSuccessAndRisesOnFailure) {
  EpsilonConfig c;
  c.kind = EpsilonConfig::Kind::Adaptive;
  c.min = 0.05;
  c.max = 0.5;
  c.adapt_rate = 0.2;
  EpsilonSchedule e(c);
  EXPECT_DOUBLE_EQ(e.value(), 0.5);
  for (int i = 0; i < 40; ++i) e.end_episode(true);
  EXPECT_NEAR(e.value(), 0.05, 1e-3);
  const double low = e.value();
  for (int i = 0; i < 5; ++i) e.end_episode(false);
  EXPECT_GT(e.value(), low + 0.2);
  EXPECT_LE(e.value(), 0.5);
}

TEST(OuNoise, StationaryMomentsMatchTheory) {
  // Stationary variance of the Euler-discretised OU process: sigma^2 dt / (1 - (1 - theta dt)^2).
  OuConfig c{0.15, 0.2, 0.0, 1.0};
  OuNoise n(1, c);
  Rng rng(7);
  for (int i = 0; i < 1000; ++i) n.sample(rng);
  double s = 0, sq = 0, lag = 0, prev = n.sample(rng)[0];
  const int N = 200000;
  for (int i = 0; i < N; ++i) {
    const double x = n.sample(rng)[0];
    s += x;
    sq += x * x;
    lag += x * prev;
    prev = x;
  }
  const double var = sq / N - (s / N) * (s / N);
  const double a = 1 - c.theta * c.dt;
  EXPECT_NEAR(s / N, 0.0, 0.03);
  EXPECT_NEAR(var, c.sigma * c.sigma * c.dt / (1 - a * a), 0.05 * c.sigma * c.sigma / (1 - a * a));
  EXPECT_NEAR(lag / N / var, a, 0.02);  // lag-1 autocorrelation
  n.reset();
  EXPECT_EQ(n.sample(rng).size(), 1);
}

TEST(GaussianNoise, Moments) {
  GaussianNoise g(2, 0.3);
  Rng rng(8);
  double s = 0, sq = 0;
  const int N = 100000;
  for (int i = 0; i < N; ++i) {
    const auto& x = g.sample(rng);
    s += x[0];
    sq += x[0] * x[0];
  }
  EXPECT_NEAR(s / N, 0.0, 0.005);
  EXPECT_NEAR(std::sqrt(sq / N), 0.3, 0.003);
}

TEST(Epsilon, SavedScheduleContinuesIdentically) {
  EpsilonConfig c;
  c.kind = EpsilonConfig::Kind::Adaptive;
  c.min = 0.05;
  c.max = 0.5;
  EpsilonSchedule a(c), b(c);
  for (int i = 0; i < 7; ++i) a.end_episode(i % 3 == 0);
  std::stringstream st;
  a.save(st);
  b.load(st);
  EXPECT_EQ(b.value(), a.value());
  EXPECT_EQ(b.success_average(), a.success_average());
  a.end_episode(true);
  b.end_episode(true);
  EXPECT_EQ(b.value(), a.value());
}

TEST(OuNoise, SavedStateContinuesIdentically) {
  OuNoise a(2, OuConfig{}), b(2, OuConfig{});
  Rng ra(5);
  for (int i = 0; i < 10; ++i) a.sample(ra);
  std::stringstream st;
  a.save(st);
  b.load(st);
  Rng rb = ra;
  for (int i = 0; i < 10; ++i) ASSERT_EQ(a.sample(ra), b.sample(rb));
  OuNoise c(3, OuConfig{});
  std::stringstream st2(st.str());
  EXPECT_THROW(c.load(st2), std::runtime_error);
}

}  // namespace rlnav::agent
