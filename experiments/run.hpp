#pragma once
// The run loop: one env, one learner, one run folder (README, "Run folders").
#include <csignal>
#include <memory>
#include <string>
#include <vector>

#include "agent/learner.hpp"
#include "experiments/config.hpp"
#include "experiments/metrics.hpp"
#include "experiments/recording.hpp"
#include "sim/env/env.hpp"

namespace rlnav::exp {

struct RunOptions {
  std::string out_dir;      // empty: runs/<config>__seed<N>__<time>
  bool quiet = false;       // no progress on stderr
  std::string label;        // progress label; default the config's stem
  // Polled after every env step: non-zero (the signal's number) makes the run finish the step,
  // write a checkpoint and return with `interrupted` set.
  const volatile std::sig_atomic_t* stop = nullptr;
};

// `rlnav run --resume`: the run folder's own config, plus overrides only when allowed (and then
// recorded in the folder's resume_changes.log).
struct ResumeOptions {
  std::vector<std::string> overrides;
  bool allow_config_change = false;
};

struct RunResult {
  std::string dir;
  long long total_steps = 0;
  RunMetrics metrics;
  double reference_m = 0.0;  // the static map's shortest route from the start (m)
  std::vector<EpisodeRow> rows;
  int interrupted = 0;            // the signal that stopped the run, 0 when it finished
  bool already_finished = false;  // resume of a finished run: nothing done
  int episodes_done = 0;
  std::string stopped_at;         // where an interrupted run stopped ("episode 12, step 340")
  double checkpoint_seconds = 0;  // the last checkpoint's write time and size
  std::uint64_t checkpoint_bytes = 0;
  int checkpoints_written = 0;    // by this call (a resume counts its own)
};

// The env a run config describes (grid or physics tier), built once and reset per episode.
std::unique_ptr<Env> make_env(const RunConfig& cfg);
// Limits checked before a learner allocates (README, "Limits").
inline constexpr long long kMaxTabularEntries = 200'000'000;  // states x actions: 1.6 GB of Q-values
inline constexpr double kMaxReplayBytes = 8.0 * (1ull << 30);  // the replay buffer
// The learner for an env: tabular from its state and action counts, DDPG/TD3 from its boxes.
std::unique_ptr<agent::Learner> make_learner(const RunConfig& cfg, const EnvSpec& spec);
// The recorder of a run's episodes on `env`.
Recorder make_recorder(const RunConfig& cfg, const Env& env);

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
// One episode; with a recorder, it is recorded (as `kind` number `episode`).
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
EpisodeStats run_episode(Env& env, agent::Learner& learner, EpisodeMode mode, std::uint64_t seed,
                         Recorder* recorder = nullptr, int episode = 0, const char* kind = "train",
                         EpisodeControl* ctl = nullptr);

// Greedy episodes on a fixed, seeded test set: episode i has seed derive_seed(seed, "test") + i.
struct EvalSummary {
  int episodes = 0, successes = 0, wall = 0, obstacle = 0, time_limit = 0, diverged = 0;
  long long steps = 0;
  double success_rate = 0, success_lo = 0, success_hi = 0;  // 95% Wilson interval
  double spl = 0;                 // mean over all episodes
  double mean_path_m = 0;         // successful episodes; NaN when none
  double mean_time_to_goal_s = 0; // successful episodes; NaN when none
  double rate(int k) const { return episodes ? static_cast<double>(k) / episodes : 0.0; }
  bool interrupted = false;
};
// With record_dir, the first `record` episodes are saved as test_NNNNNN.json there.
// With `stop`, returns early (interrupted = true) when it is set.
EvalSummary evaluate(Env& env, agent::Learner& learner, int episodes, std::uint64_t seed, const RunConfig& cfg,
                     const std::string& record_dir = {}, int record = 0, EpisodeControl* ctl = nullptr);

// A run's checkpoint with its folder's config: the env (on `worlds` instead of the run's when
// given; the worlds' start and goal, or random start pairs when asked, whatever the run trained
// on) and the learner with the checkpoint's state. InputError
// when they do not fit (the sizes named).
struct LoadedRun {
  RunConfig cfg;
  std::unique_ptr<Env> env;
  std::unique_ptr<agent::Learner> learner;
};
LoadedRun load_checkpoint(const std::string& checkpoint, const std::vector<std::string>& worlds = {},
                          bool random_pairs = false);

RunResult run_training(const RunConfig& cfg, const RunOptions& opt);
// Continues a run from its last checkpoint as if it had never stopped: the CSVs are cut back to
// the checkpoint and the rest is recomputed. InputError (exit 2) when the folder, checkpoint or
// config does not fit, naming what differs.
RunResult resume_training(const std::string& dir, const ResumeOptions& r, const RunOptions& opt);

// One greedy episode of a run's checkpoint (its folder's config.resolved.yaml rebuilds the
// learner), recorded; on `world_file` instead of the run's world when not empty.
EpisodeRecord greedy_episode(const std::string& checkpoint, const std::string& world_file = {}, bool lidar = false);

std::string git_revision();
// Success weighted by path length (Anderson et al. 2018, "On Evaluation of Embodied Navigation Agents").
double spl(bool success, double reference_m, double path_m);

}  // namespace rlnav::exp
