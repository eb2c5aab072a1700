#include "agent/replay.hpp"

#include <gtest/gtest.h>

#include <sstream>

#include <cmath>

namespace rlnav::agent {

static Vec v1(float x) {
  Vec v(1);
  v[0] = x;
  return v;
}

TEST(Replay, RingBufferKeepsFlagsAndWraps) {
  ReplayBuffer r(3, 1, 1);
  for (int i = 0; i < 5; ++i) r.add(v1(static_cast<float>(i)), v1(0), static_cast<float>(i), v1(0), i == 3, i == 4);
  EXPECT_EQ(r.size(), 3);
  // Slots: 0 <- 3, 1 <- 4, 2 <- 2.
  EXPECT_TRUE(r.terminated(0));
  EXPECT_TRUE(r.truncated(1));
  EXPECT_FLOAT_EQ(r.reward(2), 2.0f);
  Rng rng(1);
  Batch b;
  r.sample(64, rng, b);
  for (int k = 0; k < 64; ++k) {
    EXPECT_EQ(b.s(0, k), b.r[k]);
    EXPECT_EQ(b.not_terminated[k], b.r[k] == 3.0f ? 0.0f : 1.0f);  // truncated still bootstraps
    EXPECT_EQ(b.weight[k], 1.0f);
  }
}

TEST(SumTree, PrefixSearchAndMin) {
  SumTree t(5);
  const double p[] = {1, 0, 3, 2, 4};
  for (int i = 0; i < 5; ++i) t.set(i, p[i]);
  EXPECT_DOUBLE_EQ(t.total(), 10);
  EXPECT_EQ(t.find(0.5), 0);
  EXPECT_EQ(t.find(1.0), 2);  // leaf 1 has zero priority
  EXPECT_EQ(t.find(3.99), 2);
  EXPECT_EQ(t.find(4.0), 3);
  EXPECT_EQ(t.find(9.99), 4);
  EXPECT_DOUBLE_EQ(t.min(), 0);
  t.set(1, 5);
  EXPECT_DOUBLE_EQ(t.min(), 1);
  EXPECT_DOUBLE_EQ(t.total(), 15);
}

TEST(Prioritized, SamplingFrequenciesMatchPrioritiesChiSquare) {
  const int n = 8;
  PrioritizedConfig c;
  c.alpha = 1.0;
  c.eps = 0.0;
  PrioritizedReplay r(n, 1, 1, c);
  for (int i = 0; i < n; ++i) r.add(v1(static_cast<float>(i)), v1(0), 0, v1(0), false, false);
  std::vector<int> idx(n);
  Vec td(n);
  for (int i = 0; i < n; ++i) idx[i] = i, td[i] = static_cast<float>(i + 1);  // priorities 1..8
  r.update_priorities(idx, td);
  Rng rng(3);
  Batch b;
  std::vector<double> count(n);
  const int draws = 2000, batch = 32;
  for (int k = 0; k < draws; ++k) {
    r.sample(batch, rng, b);
    for (int i : b.idx) count[i] += 1;
  }
  double chi = 0;
  const double total = draws * batch;
  for (int i = 0; i < n; ++i) {
    const double expect = total * (i + 1) / 36.0;
    chi += (count[i] - expect) * (count[i] - expect) / expect;
  }
  // Stratified sampling is less variable than multinomial, so this bound is conservative.
  EXPECT_LT(chi, 24.32);  // chi-square 7 dof, p = 0.001
}

TEST(Prioritized, ImportanceWeightsAndAnnealing) {
  PrioritizedConfig c;
  c.alpha = 1.0;
  c.eps = 0.0;
  c.beta0 = 0.5;
  c.beta_steps = 4;
  PrioritizedReplay r(4, 1, 1, c);
  for (int i = 0; i < 4; ++i) r.add(v1(0), v1(0), 0, v1(0), false, false);
  r.update_priorities({0, 1, 2, 3}, (Vec(4) << 1, 1, 2, 4).finished());
  Rng rng(4);
  Batch b;
  EXPECT_DOUBLE_EQ(r.beta(), 0.5);
  r.sample(16, rng, b);
  // w_i = (N P_i)^-beta / max_j (N P_j)^-beta = (p_min / p_i)^beta.
  for (int k = 0; k < 16; ++k) {
    const double p = r.tree().get(b.idx[k]);
    EXPECT_NEAR(b.weight[k], std::pow(1.0 / p, 0.5), 1e-6);
  }
  for (int k = 0; k < 10; ++k) r.sample(1, rng, b);
  EXPECT_DOUBLE_EQ(r.beta(), 1.0);
}

TEST(Prioritized, NewTransitionsGetMaxPriorityAndWrapUpdatesTheTree) {
  PrioritizedConfig c;
  c.alpha = 0.5;
  c.eps = 0.01;
  PrioritizedReplay r(3, 1, 1, c);
  for (int i = 0; i < 3; ++i) r.add(v1(0), v1(0), 0, v1(0), false, false);
  r.update_priorities({0, 1, 2}, (Vec(3) << 3.99f, 0.0f, 0.0f).finished());
  const double pmax = std::pow(4.0, 0.5);
  EXPECT_NEAR(r.tree().get(0), pmax, 1e-5);
  r.add(v1(1), v1(0), 5, v1(0), false, false);  // wraps onto slot 0
  EXPECT_NEAR(r.tree().get(0), pmax, 1e-5);     // max priority seen
  r.add(v1(1), v1(0), 6, v1(0), false, false);  // slot 1
  EXPECT_NEAR(r.tree().get(1), pmax, 1e-5);
  EXPECT_NEAR(r.tree().total(), 2 * pmax + std::pow(0.01, 0.5), 1e-5);
  EXPECT_FLOAT_EQ(r.reward(1), 6.0f);
}

// A priority that overflows is learning that diverged: an error the trainer reports with its
// checkpoint, not a failed internal check.
TEST(Prioritized, ANonFinitePriorityIsAnErrorNotAnAbort) {
  PrioritizedConfig c;
  c.alpha = 1.0;
  PrioritizedReplay r(2, 1, 1, c);
  for (int i = 0; i < 2; ++i) r.add(v1(0), v1(0), 0, v1(0), false, false);
  const float inf = std::numeric_limits<float>::infinity();
  EXPECT_THROW(r.update_priorities({0, 1}, (Vec(2) << 1.0f, inf).finished()), std::runtime_error);
}

TEST(Prioritized, SavedBufferSamplesAndUpdatesIdentically) {
  PrioritizedConfig pc;
  PrioritizedReplay a(50, 3, 2, pc), b(50, 3, 2, pc);
  Rng fill(1);
  Vec s(3), act(2), s2(3);
  for (int i = 0; i < 73; ++i) {  // wraps the ring
    for (int k = 0; k < 3; ++k) s[k] = static_cast<float>(fill.uniform()), s2[k] = static_cast<float>(fill.uniform());
    act.setConstant(static_cast<float>(i));
    a.add(s, act, static_cast<float>(i), s2, i % 5 == 0, i % 7 == 0);
  }
  Rng ra(2);
  Batch ba, bb;
  for (int i = 0; i < 5; ++i) {
    a.sample(8, ra, ba);
    a.update_priorities(ba.idx, ba.r.cwiseAbs());
  }
  std::stringstream st;
  a.save(st);
  b.load(st);
  EXPECT_EQ(b.size(), a.size());
  EXPECT_EQ(b.next(), a.next());
  EXPECT_EQ(b.tree().total(), a.tree().total());
  EXPECT_EQ(b.tree().min(), a.tree().min());
  EXPECT_EQ(b.max_priority(), a.max_priority());
  EXPECT_EQ(b.beta(), a.beta());
  Rng rb = ra;
  for (int i = 0; i < 20; ++i) {
    a.sample(8, ra, ba);
    b.sample(8, rb, bb);
    ASSERT_EQ(ba.idx, bb.idx);
    ASSERT_EQ(ba.weight, bb.weight);
    ASSERT_EQ(ba.s, bb.s);
    ASSERT_EQ(ba.not_terminated, bb.not_terminated);
    a.update_priorities(ba.idx, ba.r.cwiseAbs());
    b.update_priorities(bb.idx, bb.r.cwiseAbs());
  }
  PrioritizedReplay other(40, 3, 2, pc);
  std::stringstream st2(st.str());
  EXPECT_THROW(other.load(st2), std::runtime_error);
  std::stringstream cut(st.str().substr(0, st.str().size() / 2));
  EXPECT_THROW(b.load(cut), std::runtime_error);
}

}  // namespace rlnav::agent
