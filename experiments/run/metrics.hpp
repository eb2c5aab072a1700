#pragma once
// Per-run metrics from the episode log; definitions in docs/metrics.md and each report.
#include <string>
#include <vector>

#include "experiments/run/results.hpp"

namespace rlnav::exp {

struct RunMetrics {
  int episodes = 0;
  double final_success = 0.0;          // greedy success over the last `window` episodes
  int final_evaluations = 0;           // the one-episode evaluations it averages (train.eval_every apart)
  bool converged = false;
  int episodes_to_converge = 0;        // first evaluated E starting 20 successful evaluations in a row; the budget when never
  double path_ratio = 0.0;             // mean successful greedy path (m) over the last window / reference (m); NaN if none
  double cpu_s_to_converge = 0.0;      // process CPU seconds until E (the whole run when never)
  long long steps_to_converge = 0;     // training environment steps of episodes 1..E (all when never)
  double illegal_action_rate = 0.0;    // illegal proposals / training steps
  double mean_return_last = 0.0;
};

inline constexpr int kConvergeRun = 20;
inline constexpr int kFinalWindow = 50;

// reference_m: the static map's shortest route, metres.
RunMetrics compute_metrics(const std::vector<EpisodeRow>& rows, double reference_m);

// A run's learning curve, one point per episode: greedy success over the last 10 evaluations
// (0 before the first), training return and steps over the last 10 episodes, wall time.
inline constexpr int kCurveWindow = 10;
struct CurvePoint {
  int episode = 0;
  double success = 0, ret = 0, steps = 0, wall_time_s = 0;
};
std::vector<CurvePoint> learning_curve(const std::vector<EpisodeRow>& rows);

}  // namespace rlnav::exp
