#pragma once
// The run loop: one env, one learner, one run folder (README, "Run folders").
#include <memory>
#include <string>
#include <vector>

#include "agent/learner.hpp"
#include "experiments/config.hpp"
#include "experiments/metrics.hpp"
#include "experiments/recording.hpp"

namespace rlnav::exp {

struct RunOptions {
  std::string out_dir;      // empty: runs/<config>__seed<N>__<time>
  bool quiet = false;       // no progress on stderr
  std::string label;        // progress label; default the config's stem
};

struct RunResult {
  std::string dir;
  RunMetrics metrics;
  double optimal_length = 0.0;
  std::vector<EpisodeRow> rows;
};

std::unique_ptr<agent::Learner> make_learner(const RunConfig& cfg, const GridEnv& env);

// One episode; with explore the learner learns from it. Returns the filled row fields. With a
// recorder, the episode is recorded (as `kind` number `episode`).
struct EpisodeStats {
  int steps = 0;
  double ret = 0.0;
  bool success = false;
  Collision collision = Collision::None;
  int illegal = 0;
  int filtered = 0;
  double path_length = 0.0;
};
EpisodeStats run_episode(GridEnv& env, agent::Learner& learner, bool explore, bool filter_illegal,
                         std::uint64_t seed, GridRecorder* recorder = nullptr, int episode = 0,
                         const char* kind = "train");

RunResult run_training(const RunConfig& cfg, const RunOptions& opt);

// One greedy episode of a run's checkpoint (its folder's config.resolved.yaml rebuilds the
// learner), recorded; on `world_file` instead of the run's world when not empty.
EpisodeRecord greedy_episode(const std::string& checkpoint, const std::string& world_file = {}, bool lidar = false);

std::string git_revision();

}  // namespace rlnav::exp
