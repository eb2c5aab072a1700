#pragma once
// One episode of a learner in an env, and greedy evaluation on a fixed test set
// (docs/run-folders.md#episodes).
#include <csignal>
#include <cstdint>
#include <string>
#include <vector>

#include "agent/learner.hpp"
#include "experiments/run/config.hpp"
#include "experiments/run/recording.hpp"
#include "experiments/run/results.hpp"
#include "sim/env/env.hpp"

namespace rlnav {
class ThreadPool;
}

namespace rlnav::exp {

// How an episode is driven: training (the learner explores and learns), evaluation (greedy,
// learning state untouched) or demonstration (the env's expert acts, the learner learns from it;
// demonstrations are not the learner's own episodes, so they do not move adaptive epsilon).
enum class EpisodeMode { Train, Eval, Demo };

struct EpisodeStats {
  int steps = 0;
  double ret = 0.0;
  Outcome outcome = Outcome::None;
  int illegal = 0;
  int filtered = 0;
  double path_m = 0.0;
  double time_s = 0.0;
  bool success() const { return outcome == Outcome::Goal; }
};
// Resumable episodes: `replay` holds the steps an episode took before a checkpoint (replayed on
// the env alone, which is deterministic given its seed and actions; the learner's state is the
// checkpoint's), `log` collects the steps taken, and `stop` ends the episode early between steps
// with `interrupted` set.
struct EpisodeControl {
  const std::vector<EnvAction>* replay = nullptr;
  std::vector<EnvAction>* log = nullptr;
  const volatile std::sig_atomic_t* stop = nullptr;
  long long kill_after_steps = 0;  // fault injection for tests: SIGKILL after this many steps
  long long* step_counter = nullptr;
  bool interrupted = false;
};
// One episode; with a recorder, it is recorded (as `kind` number `episode`). The env's checks
// are the CheckedEnv's that make_env wraps every env in.
EpisodeStats run_episode(Env& env, agent::Learner& learner, EpisodeMode mode, std::uint64_t seed,
                         Recorder* recorder = nullptr, int episode = 0, const char* kind = "train",
                         EpisodeControl* ctl = nullptr);

// What run_episode and the trainer's parallel actors both keep of an episode: each step's
// illegal and filtered actions and reward, the totals of its last step, and the check that a
// step replayed on resume (a checkpoint is taken between steps) does not end `episode`.
void add_step(EpisodeStats& s, const TimeStep& ts);
void close_episode(EpisodeStats& s, const TimeStep& last);
void check_replayed_step(const TimeStep& ts, std::size_t logged, const std::string& episode);

// The learner's view of an observation (valid while `features` is), and its action for the env.
agent::Observation observation_view(const std::vector<float>& features, int state);
void to_env_action(const agent::Action& a, EnvAction& out);

// Greedy episodes on a fixed, seeded test set: episode i has seed derive_seed(seed, "test") + i.
// With record_dir, the first `record` episodes are saved as test_NNNNNN.json there.
// With `stop`, returns early (interrupted = true) when it is set.
EvalSummary evaluate(Env& env, agent::Learner& learner, int episodes, std::uint64_t seed, const RunConfig& cfg,
                     const std::string& record_dir = {}, int record = 0, EpisodeControl* ctl = nullptr);

// evaluate() without recordings or stops, its episodes shared among the envs (one thread each,
// copies of the learner's greedy policy): the same summary, bit for bit, as evaluate() on one of
// them, because every reset starts the episode afresh from its seed.
EvalSummary evaluate_parallel(const std::vector<Env*>& envs, const agent::Learner& learner, int episodes, std::uint64_t seed,
                              ThreadPool& pool);

// Several evaluations as one: counts and steps added, rates and the Wilson interval of the
// pooled counts, SPL averaged over every episode, path and time over every success.
EvalSummary pool(const std::vector<EvalSummary>& parts);

// Success weighted by path length (Anderson et al. 2018, "On Evaluation of Embodied Navigation Agents").
double spl(bool success, double reference_m, double path_m);

}  // namespace rlnav::exp
