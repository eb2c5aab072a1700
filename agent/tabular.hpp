#pragma once
// Tabular learners: Q-learning (Watkins 1992), SARSA (Rummery & Niranjan 1994) and Dyna-Q
// (Sutton 1990) with epsilon-greedy exploration. Paper settings: epsilon 0.2, alpha 0.85,
// gamma 0.8, n = 25 planning steps.
#include <vector>

#include "agent/explore.hpp"
#include "agent/learner.hpp"

namespace rlnav::agent {

struct TabularConfig {
  enum class Kind { QLearning, Sarsa, DynaQ };
  Kind kind = Kind::QLearning;
  double alpha = 0.85;
  double gamma = 0.8;
  int planning_steps = 25;  // Dyna-Q only
  double q_init = 0.0;
  EpsilonConfig epsilon;
};

class TabularLearner final : public Learner {
 public:
  TabularLearner(int num_states, int num_actions, TabularConfig c, std::uint64_t seed);

  Action act(const Observation& o, bool explore) override;
  void observe(const Observation& s, const Action& a, double r, const Observation& s2, bool terminated,
               bool truncated) override;
  void end_episode(const EpisodeOutcome& e) override;
  double epsilon() const override { return eps_.value(); }
  void save(std::ostream& out) const override;
  void load(std::istream& in) override;
  void save_state(std::ostream& out) const override;
  void load_state(std::istream& in) override;
  void check_finite() const override;

  float q(int s, int a) const { return q_[static_cast<std::size_t>(s) * na_ + a]; }
  int greedy(int s) const;  // lowest index among ties

 private:
  struct Model {
    float r = 0;
    int s2 = -1;
    bool terminated = false;
  };
  int explore_action(int s);
  void td_update(int s, int a, double r, int s2, bool terminated, int a2);
  void plan();

  int ns_, na_;
  TabularConfig c_;
  Rng rng_;
  EpsilonSchedule eps_;
  std::vector<float> q_;
  std::vector<Model> model_;
  std::vector<int> seen_;  // (s, a) pairs in the model, in first-visit order
  // SARSA: the update for (s, a, r, s2) waits for the next action a2 chosen in s2.
  bool pending_ = false;
  int ps_ = 0, pa_ = 0, ps2_ = 0;
  double pr_ = 0;
};

}  // namespace rlnav::agent
