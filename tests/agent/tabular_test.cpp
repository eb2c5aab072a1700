#include "agent/tabular.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include <sstream>

namespace rlnav::agent {

// A corridor of n states; action 1 moves right, 0 left (stays at 0). Reaching n-1 pays +1 and
// terminates. The optimal policy is always "right", with Q*(s, right) = gamma^(n-2-s).
struct Corridor {
  int n = 6;
  int s = 0;
  int reset() { return s = 0; }
  std::tuple<int, double, bool> step(int a) {
    s = a == 1 ? s + 1 : std::max(0, s - 1);
    const bool done = s == n - 1;
    return {s, done ? 1.0 : 0.0, done};
  }
};

static void train(TabularLearner& l, Corridor& env, int episodes) {
  for (int e = 0; e < episodes; ++e) {
    Observation o{env.reset()};
    l.begin_episode();
    for (int t = 0; t < 100; ++t) {
      const Action a = l.act(o, true);
      const auto [s2, r, done] = env.step(a.index);
      Observation o2{s2};
      l.observe(o, a, r, o2, done, !done && t == 99);
      o = o2;
      if (done) break;
    }
    l.end_episode({env.s == env.n - 1, 0, 0});
  }
}

class TabularSolves : public ::testing::TestWithParam<TabularConfig::Kind> {};

TEST_P(TabularSolves, CorridorOptimalPolicyAndValues) {
  TabularConfig c;
  c.kind = GetParam();
  c.alpha = 0.5;
  c.gamma = 0.9;
  c.planning_steps = 10;
  c.epsilon = {EpsilonConfig::Kind::Fixed, 0.2};
  Corridor env;
  TabularLearner l(env.n, 2, c, 1);
  train(l, env, 300);
  for (int s = 0; s < env.n - 1; ++s) {
    Observation o{s};
    EXPECT_EQ(l.act(o, false).index, 1) << "state " << s;
  }
  if (c.kind != TabularConfig::Kind::Sarsa) {  // off-policy: converges to Q*
    for (int s = 0; s < env.n - 1; ++s) EXPECT_NEAR(l.q(s, 1), std::pow(0.9, env.n - 2 - s), 1e-3) << s;
  }
}

INSTANTIATE_TEST_SUITE_P(All, TabularSolves,
                         ::testing::Values(TabularConfig::Kind::QLearning, TabularConfig::Kind::Sarsa,
                                           TabularConfig::Kind::DynaQ));

TEST(Tabular, DynaQLearnsInFewerEpisodes) {
  TabularConfig q, d;
  q.alpha = d.alpha = 0.5;
  q.gamma = d.gamma = 0.9;
  q.epsilon = d.epsilon = {EpsilonConfig::Kind::Fixed, 0.3};
  d.kind = TabularConfig::Kind::DynaQ;
  d.planning_steps = 20;
  Corridor e1, e2;
  e1.n = e2.n = 12;
  TabularLearner lq(e1.n, 2, q, 3), ld(e2.n, 2, d, 3);
  train(lq, e1, 3);
  train(ld, e2, 3);
  // After three episodes Dyna-Q's value has reached the start; Q-learning's has not.
  EXPECT_GT(ld.q(0, 1), 0.05f);
  EXPECT_LT(lq.q(0, 1), ld.q(0, 1));
}

TEST(Tabular, TerminalDoesNotBootstrapButTruncationDoes) {
  TabularConfig c;
  c.alpha = 1.0;
  c.gamma = 0.5;
  c.epsilon = {EpsilonConfig::Kind::Fixed, 0.0};
  TabularLearner l(3, 1, c, 0);
  Action a;
  a.index = 0;
  Observation s0{0}, s1{1}, s2{2};
  l.observe(s1, a, 4.0, s2, true, false);  // Q(1) = 4
  l.observe(s0, a, 0.0, s1, false, true);  // truncated: Q(0) = 0 + 0.5 * Q(1) = 2
  EXPECT_FLOAT_EQ(l.q(0, 0), 2.0f);
  l.observe(s0, a, 1.0, s1, true, false);  // terminated: Q(0) = 1
  EXPECT_FLOAT_EQ(l.q(0, 0), 1.0f);
}

TEST(Tabular, SaveLoadRoundTrip) {
  TabularConfig c;
  Corridor env;
  TabularLearner a(env.n, 2, c, 5), b(env.n, 2, c, 6);
  train(a, env, 20);
  std::stringstream ss;
  a.save(ss);
  b.load(ss);
  for (int s = 0; s < env.n; ++s)
    for (int k = 0; k < 2; ++k) EXPECT_EQ(a.q(s, k), b.q(s, k));
  TabularLearner wrong(env.n + 1, 2, c, 7);
  std::stringstream s2;
  a.save(s2);
  EXPECT_THROW(wrong.load(s2), std::runtime_error);
}

TEST(Tabular, SameSeedSameLearning) {
  TabularConfig c;
  c.epsilon = {EpsilonConfig::Kind::Fixed, 0.5};
  Corridor e1, e2;
  TabularLearner a(e1.n, 2, c, 9), b(e2.n, 2, c, 9);
  train(a, e1, 30);
  train(b, e2, 30);
  for (int s = 0; s < e1.n; ++s) EXPECT_EQ(a.q(s, 0), b.q(s, 0));
}

TEST(Tabular, TrainingStateRestoresModelRngAndPendingSarsaUpdate) {
  for (auto kind : {TabularConfig::Kind::DynaQ, TabularConfig::Kind::Sarsa}) {
    TabularConfig c;
    c.kind = kind;
    c.planning_steps = 5;
    c.epsilon.start = 0.3;
    TabularLearner a(10, 2, c, 1), b(10, 2, c, 2);
    auto drive = [](TabularLearner& l, int steps, int s0) {
      int s = s0;
      for (int t = 0; t < steps; ++t) {
        const Observation o{s, nullptr, 0};
        const Action act = l.act(o, true);
        const int s2 = std::clamp(s + (act.index == 0 ? -1 : 1), 0, 9);
        l.observe(o, act, s2 == 9 ? 1.0 : -0.1, Observation{s2, nullptr, 0}, false, false);
        s = s2;
      }
      return s;
    };
    const int s = drive(a, 37, 0);  // mid-episode: SARSA has an update waiting for a'
    std::stringstream st;
    a.save_state(st);
    b.load_state(st);
    drive(a, 50, s);
    drive(b, 50, s);
    for (int i = 0; i < 10; ++i)
      for (int k = 0; k < 2; ++k) ASSERT_EQ(a.q(i, k), b.q(i, k));
    std::ostringstream ea, eb;
    a.save_state(ea);
    b.save_state(eb);
    EXPECT_EQ(ea.str(), eb.str());
  }
}

}  // namespace rlnav::agent
