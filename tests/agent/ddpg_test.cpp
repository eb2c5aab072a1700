#include "agent/ddpg_learner.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

namespace rlnav::agent {

// Contextual bandit: state x in [-1, 1], best action 0.5 x, reward -(a - 0.5 x)^2, one step.
static double bandit_error(DdpgLearner& l, int steps, std::uint64_t seed) {
  Rng rng(seed);
  float s[2] = {0, 0}, s2[2] = {0, 0};
  for (int t = 0; t < steps; ++t) {
    s[0] = static_cast<float>(rng.uniform(-1, 1));
    const Observation o{-1, s, 2}, o2{-1, s2, 2};
    l.begin_episode();
    const Action a = l.act(o, true);
    const double d = a.value[0] - 0.5 * s[0];
    l.observe(o, a, -d * d, o2, true, false);
    l.end_episode({false, -d * d, 1});
  }
  double err = 0;
  for (int k = -4; k <= 4; ++k) {
    s[0] = static_cast<float>(k) / 4.0f;
    const Observation o{-1, s, 2};
    err += std::abs(l.act(o, false).value[0] - 0.5 * s[0]);
  }
  return err / 9;
}

static DdpgConfig small() {
  DdpgConfig c;
  c.hidden = 32;
  c.batch = 32;
  c.warmup = 64;
  c.noise_sigma = 0.3;
  c.gamma = 0.9;
  c.tau = 0.01;
  c.buffer = 10000;
  return c;
}

TEST(Ddpg, LearnsAContextualBandit) {
  DdpgLearner l(2, 1, small(), 1);
  EXPECT_LT(bandit_error(l, 2500, 5), 0.06);
}

TEST(Ddpg, Td3AndPrioritizedOuEpsilonVariantsLearnToo) {
  DdpgConfig c = small();
  c.td3 = true;
  DdpgLearner td3(2, 1, c, 2);
  EXPECT_LT(bandit_error(td3, 2500, 5), 0.06);
  DdpgConfig p = small();
  p.prioritized = true;
  p.ou_noise = true;
  p.ou.sigma = 0.3;
  p.epsilon = {EpsilonConfig::Kind::Adaptive, 0, 0, 1, 0.0, 0.2, 0.1};
  DdpgLearner imp(2, 1, p, 3);
  EXPECT_LT(bandit_error(imp, 2500, 5), 0.08);
}

TEST(Ddpg, TargetsBootstrapThroughTruncationNotTermination) {
  DdpgConfig c = small();
  c.gamma = 0.5;
  DdpgLearner l(2, 1, c, 4);
  Batch b;
  b.s = Mat::Random(2, 3);
  b.s2 = Mat::Random(2, 3);
  b.a = Mat::Random(1, 3);
  b.r = (Vec(3) << 1, 2, 3).finished();
  b.not_terminated = (Vec(3) << 0, 1, 1).finished();  // terminated, truncated, ordinary
  b.weight = Vec::Ones(3);
  b.idx = {0, 1, 2};
  const Vec y = l.targets(b);
  Mlp actor_t = l.actor(), critic_t = l.critic_target();  // targets equal the nets at start
  const Mat a2 = actor_t.forward(b.s2);
  Mat sa(3, 3);
  sa << b.s2, a2;
  const Mat q2 = critic_t.forward(sa);
  EXPECT_FLOAT_EQ(y[0], 1.0f);
  EXPECT_NEAR(y[1], 2.0f + 0.5f * q2(0, 1), 1e-6);
  EXPECT_NEAR(y[2], 3.0f + 0.5f * q2(0, 2), 1e-6);
}

TEST(Ddpg, SaveLoadRestoresThePolicy) {
  DdpgLearner a(2, 1, small(), 6), b(2, 1, small(), 7);
  bandit_error(a, 300, 1);
  std::stringstream ss;
  a.save(ss);
  b.load(ss);
  float s[2] = {0.3f, 0};
  const Observation o{-1, s, 2};
  EXPECT_EQ(a.act(o, false).value[0], b.act(o, false).value[0]);
  DdpgConfig t = small();
  t.td3 = true;
  DdpgLearner c(2, 1, t, 8);
  std::stringstream s2;
  a.save(s2);
  EXPECT_THROW(c.load(s2), std::runtime_error);
}

TEST(Ddpg, SameSeedIsBitIdentical) {
  DdpgLearner a(2, 1, small(), 9), b(2, 1, small(), 9);
  bandit_error(a, 400, 2);
  bandit_error(b, 400, 2);
  EXPECT_EQ(a.actor().params(), b.actor().params());
  EXPECT_EQ(a.critic().params(), b.critic().params());
}

// Eigen chooses its GEMM blocking from the CPU's cache sizes unless the build fixes it
// (CMakeLists.txt); with blocking from the caches, the kc split of a 256-deep product differs
// between these two settings and so would the sums. Same seed, two machines: same learner.
TEST(Ddpg, ResultsDoNotDependOnTheCpuCacheSizes) {
  DdpgConfig c = small();
  c.hidden = 256;
  c.batch = 128;
  c.warmup = 128;
  std::vector<std::string> states;
  for (std::ptrdiff_t l1 : {16 * 1024, 48 * 1024}) {
    Eigen::setCpuCacheSizes(l1, 64 * l1, 1024 * l1);
    DdpgLearner l(2, 1, c, 5);
    bandit_error(l, 300, 3);
    std::ostringstream st;
    l.save_state(st);
    states.push_back(st.str());
  }
  Eigen::setCpuCacheSizes(32 * 1024, 1024 * 1024, 32 * 1024 * 1024);
  EXPECT_TRUE(states[0] == states[1]);
}

TEST(Ddpg, UpdatesDoNotAllocate) {
#ifdef NDEBUG
  GTEST_SKIP() << "Eigen's allocation check needs eigen_assert (a build without NDEBUG)";
#else
  for (bool td3 : {false, true})
    for (bool per : {false, true}) {
      DdpgConfig c = small();
      c.hidden = 64;
      c.batch = 64;
      c.td3 = td3;
      c.prioritized = per;
      c.action_l2 = 0.1;
      DdpgLearner l(30, 2, c, 11);
      Rng rng(3);
      Vec s = Vec::Random(30), a = Vec::Random(2);
      for (int i = 0; i < 200; ++i) l.replay().add(s, a, 1.0f, s, i % 7 == 0, i % 11 == 0);
      Batch b;
      l.replay().sample(64, rng, b);
      for (int k = 0; k < c.policy_delay; ++k) l.update_on(b);  // size every buffer (TD3: the actor's too)
      Eigen::internal::set_is_malloc_allowed(false);
      for (int k = 0; k < 4; ++k) l.update_on(b);  // eigen_assert aborts on any heap allocation
      Eigen::internal::set_is_malloc_allowed(true);
      SUCCEED();
    }
#endif
}

TEST(Ddpg, GreedyActionsStayInBounds) {
  DdpgLearner l(2, 2, small(), 10);
  Rng rng(1);
  float s[2];
  for (int i = 0; i < 100; ++i) {
    s[0] = static_cast<float>(rng.uniform(-5, 5));
    s[1] = static_cast<float>(rng.uniform(-5, 5));
    const Observation o{-1, s, 2};
    for (bool explore : {false, true}) {
      const Action a = l.act(o, explore);
      ASSERT_EQ(a.value.size(), 2);
      EXPECT_LE(a.value.cwiseAbs().maxCoeff(), 1.0f);
    }
  }
}

// A learner restored from save_state continues exactly like the one that never stopped:
// actions (exploration RNG, OU state, epsilon), updates (replay, priorities, Adam) and stats.
TEST(Ddpg, TrainingStateRestoresEverything) {
  for (bool td3 : {false, true}) {
    DdpgConfig c = small();
    c.td3 = td3;
    c.prioritized = true;
    c.ou_noise = true;
    c.epsilon = {EpsilonConfig::Kind::Adaptive, 0.0, 0.0, 0, 0.05, 0.3, 0.1};
    DdpgLearner a(2, 1, c, 7), b(2, 1, c, 99);
    a.set_stats_every(10);
    b.set_stats_every(10);
    bandit_error(a, 150, 1);
    std::stringstream st;
    a.save_state(st);
    b.load_state(st);
    EXPECT_EQ(st.peek(), std::char_traits<char>::eof());
    std::vector<LearnerStats> sa, sb;
    EXPECT_EQ(bandit_error(a, 100, 2), bandit_error(b, 100, 2)) << td3;
    EXPECT_EQ(a.actor().params(), b.actor().params());
    EXPECT_EQ(a.critic_target().params(), b.critic_target().params());
    a.drain_stats(sa);
    b.drain_stats(sb);
    ASSERT_EQ(sa.size(), sb.size());
    for (std::size_t i = 0; i < sa.size(); ++i) EXPECT_EQ(sa[i].critic_loss, sb[i].critic_loss);
    std::ostringstream ea, eb;
    a.save_state(ea);
    b.save_state(eb);
    EXPECT_EQ(ea.str(), eb.str());
  }
}

TEST(Ddpg, NonFiniteLossAndWeightsAreNamed) {
  DdpgConfig c = small();
  c.critic_lr = 1e30;
  c.actor_lr = 1e30;
  DdpgLearner l(2, 1, c, 3);
  try {
    bandit_error(l, 2000, 1);
    l.check_finite();
    FAIL() << "expected a non-finite failure";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_TRUE(m.find("not finite") != std::string::npos) << m;
  }
}

// Parallel actors: observe() is store() then learn(), so a serial run is unchanged; an update
// owed is run by the next learn(), and each actor's noise is its own.
TEST(Ddpg, StoreThenLearnIsObserveAndActorsHaveTheirOwnNoise) {
  DdpgConfig c = small();
  c.prioritized = true;
  c.ou_noise = true;
  c.warmup = 8;
  DdpgLearner a(2, 1, c, 7), b(2, 1, c, 7);
  b.set_actors(1);
  float s[2] = {0.1f, -0.2f}, s2[2] = {0.3f, 0.4f};
  const Observation o{-1, s, 2}, o2{-1, s2, 2};
  for (int t = 0; t < 40; ++t) {
    const Action x = a.act(o, true), y = b.act_as(0, o);
    ASSERT_EQ(x.value, y.value) << t;
    a.observe(o, x, 0.5, o2, false, false);
    b.store(o, y, 0.5, o2, false, false);
    EXPECT_EQ(b.owed_updates(), t + 1 >= c.warmup ? 1 : 0);
    b.learn();
    EXPECT_EQ(b.owed_updates(), 0);
  }
  EXPECT_EQ(a.actor().params(), b.actor().params());
  EXPECT_EQ(a.updates(), b.updates());

  // Two actors: actor 1's OU state starts afresh whatever actor 0's holds.
  c.warmup = 0;
  c.epsilon = {EpsilonConfig::Kind::Fixed, 0.0, 0.0, 0, 0.0, 0.0, 0.0};
  DdpgLearner p(2, 1, c, 3), q(2, 1, c, 3);
  p.set_actors(2);
  q.set_actors(2);
  for (int t = 0; t < 20; ++t) {  // actor 0's noise wanders in both
    p.act_as(0, o);
    q.act_as(0, o);
  }
  // p's actor 1 is fresh; q's actor 0 is made fresh again: the same draw on the same policy.
  p.begin_actor_episode(1);
  q.begin_actor_episode(0);
  EXPECT_EQ(p.act_as(1, o).value, q.act_as(0, o).value);
  EXPECT_NE(p.act_as(0, o).value, q.act_as(1, o).value);  // actor 0 of p still holds its wander
  std::stringstream st;
  for (int t = 0; t < 5; ++t) p.store(o, p.act_as(1, o), 0.1, o2, false, false);
  EXPECT_EQ(p.owed_updates(), 5);
  p.save_state(st);
  q.load_state(st);
  EXPECT_EQ(st.peek(), std::char_traits<char>::eof());
  EXPECT_EQ(q.owed_updates(), 5);
  EXPECT_EQ(p.act_as(1, o).value, q.act_as(1, o).value);  // actor 1's noise state came along
  EXPECT_EQ(p.act_as(0, o).value, q.act_as(0, o).value);
  p.learn();
  q.learn();
  EXPECT_EQ(p.actor().params(), q.actor().params());
  // A one-actor learner cannot read a state with more actors (nor the other way round).
  DdpgLearner one(2, 1, c, 3);
  std::stringstream st2;
  p.save_state(st2);
  one.load_state(st2);
  EXPECT_NE(st2.peek(), std::char_traits<char>::eof());  // the extra actors' bytes are left over
}

}  // namespace rlnav::agent
