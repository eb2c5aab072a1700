#pragma once
// The DDPG/TD3 learner class, exposed for tests and benchmarks (others use make_ddpg).
#include <memory>

#include "agent/ddpg.hpp"
#include "agent/nn.hpp"
#include "agent/replay.hpp"

namespace rlnav::agent {

class DdpgLearner final : public Learner {
 public:
  DdpgLearner(int obs_dim, int act_dim, const DdpgConfig& c, std::uint64_t seed);
  void begin_episode() override;
  Action act(const Observation& o, bool explore) override;
  void observe(const Observation& s, const Action& a, double r, const Observation& s2, bool terminated,
               bool truncated) override;
  void end_episode(const EpisodeOutcome& e) override;
  double epsilon() const override { return eps_.value(); }
  void set_stats_every(int every) override { stats_every_ = every; }
  void drain_stats(std::vector<LearnerStats>& out) override;
  void save(std::ostream& out) const override;
  void load(std::istream& in) override;
  void save_state(std::ostream& out) const override;
  void load_state(std::istream& in) override;
  void check_finite() const override;
  bool can_run_actors() const override { return true; }
  void set_actors(int k) override;
  void begin_actor_episode(int actor) override;
  Action act_as(int actor, const Observation& o) override;
  void store(const Observation& s, const Action& a, double r, const Observation& s2, bool terminated,
             bool truncated) override;
  void learn() override;
  std::unique_ptr<Learner> greedy_copy() const override;
  int owed_updates() const override { return owed_; }

  void update();                     // sample a batch, then update_on it
  void update_on(const Batch& b);    // one critic step (two for TD3), maybe an actor step, soft updates
  // TD targets r + gamma * (1 - terminated) * Q'(s', mu'(s')) (TD3: min of both target critics,
  // smoothed target action). Leaves the state-action buffer holding (s', a').
  const Vec& targets(const Batch& b);
  const Mlp& actor() const { return actor_; }
  const Mlp& critic() const { return critic_; }
  Mlp& actor() { return actor_; }
  Mlp& critic() { return critic_; }
  const Mlp& critic_target() const { return critic_t_; }
  ReplayBuffer& replay() { return *replay_; }
  long long updates() const { return updates_; }

 private:
  void critic_step(Mlp& critic, Adam& opt, const Batch& b);
  Action act_with(const Observation& o, bool explore, OuNoise& ou);

  DdpgConfig c_;
  int obs_, act_;
  Rng rng_;
  EpsilonSchedule eps_;
  Mlp actor_, actor_t_, critic_, critic_t_, critic2_, critic2_t_;
  Adam actor_opt_, critic_opt_, critic2_opt_;
  OuNoise ou_;                   // actor 0's
  std::vector<OuNoise> extra_ou_;  // actors 1..K-1 (train.actors)
  int owed_ = 0;                   // updates owed to stored transitions
  GaussianNoise gauss_;
  std::unique_ptr<ReplayBuffer> replay_;
  PrioritizedReplay* per_ = nullptr;  // replay_ when prioritized
  Batch batch_;
  Mat sa_, dq_, dmu_;
  Vec y_, td_, td_abs_;
  long long updates_ = 0;
  int stats_every_ = 0;
  double sum_closs_ = 0, sum_aloss_ = 0, sum_q_ = 0;
  long long n_closs_ = 0, n_aloss_ = 0;
  std::vector<LearnerStats> stats_;
};

}  // namespace rlnav::agent
