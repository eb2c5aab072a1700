#pragma once
// The run loop's state between two steps, as checkpoints hold it (docs/run-folders.md#checkpoints):
// everything in LoopState is identical between identical runs; Times holds what is not.
#include <cstdint>
#include <string>
#include <vector>

#include "experiments/run/config.hpp"
#include "experiments/run/metrics.hpp"
#include "sim/env/env.hpp"

namespace rlnav::exp {

// "LOP4": rows in the field table's order (results.hpp); LOP3 had its own order. "LOP5": LOP4
// and the parallel actors' episodes (train.actors > 1; a serial run keeps writing LOP4).
inline constexpr std::uint32_t kLoopMagic = 0x4c4f5034;
inline constexpr std::uint32_t kLoopMagicActors = 0x4c4f5035;

// train.actors > 1: an actor's episode in flight (episode 0: the actor is idle).
struct ActorSlot {
  int episode = 0;
  int level = 0;                   // the curriculum level it was started at
  EpisodeRow row;                  // what was known at its start (episode, epsilon)
  std::vector<EnvAction> actions;  // the steps taken so far
};

struct LoopState {
  enum Phase : std::uint8_t { Start = 0, InEpisode = 1, TrainDone = 2, EvalDone = 3 };
  int episode = 1;      // the training episode to run, or in progress
  int demos_done = 0;   // while < prior.demonstrations, the episode in progress is a demonstration
  Phase phase = Start;
  std::vector<EnvAction> actions;  // InEpisode: the steps taken so far
  EpisodeRow row;                  // TrainDone / EvalDone: the row so far
  int recent[kConvergeRun] = {};
  int recent_sum = 0;
  long long total_steps = 0, env_steps_all = 0;
  long long demo_steps = 0, test_steps = 0;  // parts of env_steps_all
  std::vector<EpisodeRow> rows;
  // train.keep_best: the policy (Learner::save) of the best test so far, and its scores.
  std::string best_policy;
  int best_episode = 0;
  double best_success = -1, best_spl = -1;
  // train.actors > 1: one slot per actor, the episodes finished while an earlier one was still
  // running (rows are written in episode order), and the next episode to start.
  std::vector<ActorSlot> slots;
  std::vector<EpisodeRow> finished;
  int next_episode = 1;
};

std::string encode_loop(const LoopState& L);
// std::runtime_error when the bytes are not a loop state that fits `cfg`.
LoopState decode_loop(const std::string& s, const RunConfig& cfg);

// Elapsed times and file sizes: they differ between identical runs, so outside the state hash.
struct Times {
  double wall_s = 0, cpu_s = 0;
  std::uint64_t bytes[3] = {0, 0, 0};   // episodes.csv, train.csv, eval.csv
  std::vector<double> row_wall, row_cpu;
};
std::string encode_times(const Times& t);
Times decode_times(const std::string& s);

}  // namespace rlnav::exp
