#pragma once
// What every learner sees: plain observations and actions, never a sim type (docs/architecture.md).
#include <Eigen/Core>
#include <iosfwd>
#include <memory>
#include <string>
#include <vector>

#include "core/error.hpp"

namespace rlnav::agent {

// A view of one observation: a tabular index and/or a feature vector.
struct Observation {
  int state = -1;
  const float* features = nullptr;
  int dim = 0;
  Eigen::Map<const Eigen::VectorXf> vec() const { return {features, dim}; }
};

struct Action {
  int index = -1;          // discrete learners
  Eigen::VectorXf value;   // continuous learners, in [-1, 1]^n
};

struct EpisodeOutcome {
  bool success = false;
  double ret = 0.0;
  int steps = 0;
};

// Learning statistics over a window of updates (train.csv), NaN where a learner has none.
struct LearnerStats {
  long long updates = 0;       // at the window's end
  double critic_loss = 0;      // mean importance-weighted squared TD error
  double actor_loss = 0;       // mean -Q(s, mu(s)) (+ the action penalty)
  double mean_q = 0;           // mean Q(s, a) of the sampled batches
  double epsilon = 0;
  double noise_scale = 0;      // sigma of the action noise
};

class Learner {
 public:
  virtual ~Learner() = default;
  virtual void begin_episode() {}
  // explore = false is the greedy policy used for evaluation; it never changes learning state.
  virtual Action act(const Observation& o, bool explore) = 0;
  // One transition. Bootstraps through truncation, never through termination.
  virtual void observe(const Observation& s, const Action& a, double r, const Observation& s2, bool terminated,
                       bool truncated) = 0;
  virtual void end_episode(const EpisodeOutcome&) {}
  virtual double epsilon() const { return 0.0; }
  // Statistics every `every` updates: windows completed since the last call are appended.
  virtual void set_stats_every(int every) { (void)every; }
  virtual void drain_stats(std::vector<LearnerStats>& out) { (void)out; }
  // The policy: a versioned binary blob; load throws std::runtime_error on a mismatch.
  virtual void save(std::ostream& out) const = 0;
  virtual void load(std::istream& in) = 0;
  // Everything a resumed run needs to continue as if never stopped: the policy plus replay,
  // RNG streams, schedules, noise, counters and pending updates (a prefix that load() reads).
  virtual void save_state(std::ostream& out) const = 0;
  virtual void load_state(std::istream& in) = 0;
  // Throws std::runtime_error naming the quantity when a weight or table entry is not finite.
  virtual void check_finite() const = 0;

  // Parallel actors (train.actors: K > 1), for learners that say they can: K exploring actors,
  // each with its own action noise, and observe() split into storing the transition and running
  // the updates it owes, so that the updates can run while the envs step. set_actors comes
  // before load_state; actor 0 is what begin_episode and act use.
  virtual bool can_run_actors() const { return false; }
  virtual void set_actors(int k) { RLNAV_CHECK(k == 1); }
  virtual void begin_actor_episode(int actor) {
    RLNAV_CHECK(actor == 0);
    begin_episode();
  }
  virtual Action act_as(int actor, const Observation& o) {
    RLNAV_CHECK(actor == 0);
    return act(o, true);
  }
  // observe() is store() then learn().
  virtual void store(const Observation&, const Action&, double, const Observation&, bool, bool) { RLNAV_CHECK(can_run_actors()); }
  virtual void learn() { RLNAV_CHECK(can_run_actors()); }
  virtual int owed_updates() const { return 0; }
  // A frozen copy of the greedy policy as it stands, for evaluations on other threads: its
  // act(o, false) is this learner's, bit for bit; it neither explores nor learns. nullptr when
  // the learner has none.
  virtual std::unique_ptr<Learner> greedy_copy() const { return nullptr; }
};

}  // namespace rlnav::agent
