#pragma once
// What a run config makes: its env, its learner, its recorder, and a run's checkpoint loaded
// back with its folder's config (docs/run-folders.md#checkpoints).
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "agent/learner.hpp"
#include "experiments/run/config.hpp"
#include "experiments/run/recording.hpp"
#include "experiments/run/results.hpp"
#include "sim/env/checked_env.hpp"

namespace rlnav::exp {

// The env a run config describes (grid or physics tier), built once and reset per episode,
// behind the interface checks.
std::unique_ptr<CheckedEnv> make_env(const RunConfig& cfg);
// Limits checked before a learner allocates (docs/formats.md#limits).
inline constexpr long long kMaxTabularEntries = 200'000'000;  // states x actions: 1.6 GB of Q-values
inline constexpr double kMaxReplayBytes = 8.0 * (1ull << 30);  // the replay buffer
// The learner for an env: tabular from its state and action counts, DDPG/TD3 from its boxes.
std::unique_ptr<agent::Learner> make_learner(const RunConfig& cfg, const EnvSpec& spec);
// The recorder of a run's episodes.
Recorder make_recorder(const RunConfig& cfg);

// A run's checkpoint with its folder's config: the env (on `worlds` instead of the run's when
// given; the worlds' start and goal, or random start pairs when asked, whatever the run trained
// on) and the learner with the checkpoint's state. InputError when they do not fit (the sizes
// named). Its episodes run under `perturb` alone: a run's own env.randomize is for training, so
// a checkpoint is evaluated on the nominal robot unless asked (rlnav eval --perturb).
struct LoadedRun {
  RunConfig cfg;
  std::unique_ptr<CheckedEnv> env;
  std::shared_ptr<agent::Learner> learner;  // shared by the worlds of one evaluation (evaluate_checkpoint)
  // Which policy the checkpoint holds: the kept one of a finished train.keep_best run, else that
  // after the last episode done (0 and "a policy-only checkpoint's policy" when not known).
  int policy_episode = 0;
  bool kept = false;
  std::string policy = "a policy-only checkpoint's policy";
};
// With `same_policy` (an earlier load of the same checkpoint and its env's spec), its learner is
// shared instead of reading the file again when the env built for `worlds` has the same
// observation, actions and states; else the file is read as without it.
LoadedRun load_checkpoint(const std::string& checkpoint, const std::vector<std::string>& worlds = {},
                          bool random_pairs = false, const Randomization& perturb = {},
                          const std::pair<const LoadedRun*, EnvSpec>* same_policy = nullptr);
// InputError unless `perturb` is empty or the config is the physics tier's.
void check_perturbation(const RunConfig& cfg, const Randomization& perturb);

// `rlnav eval` and Python's rlnav.eval: a checkpoint on its run's world, or on each of `worlds`
// alone (sorted, so the order they are given in changes nothing), each with the same fixed test
// set, and their pool. With record_dir, the first `record` episodes of each world are saved there
// (several worlds: in one subfolder per world).
struct CheckpointEval {
  RunConfig cfg;                                            // the run's config (first world's)
  EvalSummary pooled;                                       // every episode of every world
  std::vector<std::pair<std::string, EvalSummary>> worlds;  // per world (absolute path), when given
  double wall_time_s = 0;
  int policy_episode = 0;  // LoadedRun's: which policy was evaluated
  std::string policy;
};
CheckpointEval evaluate_checkpoint(const std::string& checkpoint, const std::vector<std::string>& worlds, int episodes,
                                   std::uint64_t seed, bool random_pairs, const std::string& record_dir = {}, int record = 0,
                                   const Randomization& perturb = {});
// The same for any policy: `load` builds the env and learner for a list of worlds (empty: the
// config's own).
CheckpointEval evaluate_runs(const std::function<LoadedRun(const std::vector<std::string>&)>& load,
                             const std::vector<std::string>& worlds, int episodes, std::uint64_t seed,
                             const std::string& record_dir = {}, int record = 0);

// One greedy episode of a run's checkpoint (its folder's config.resolved.yaml rebuilds the
// learner), recorded; on `world_file` instead of the run's world when not empty.
EpisodeRecord greedy_episode(const std::string& checkpoint, const std::string& world_file = {}, bool lidar = false);

}  // namespace rlnav::exp
