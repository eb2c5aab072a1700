#pragma once
// Per-run metrics from the episode log; definitions in README ("Metrics") and each report.
#include <string>
#include <vector>

namespace rlnav::exp {

// One training episode and the greedy evaluation after it.
struct EpisodeRow {
  int episode = 0;
  int steps = 0;
  double ret = 0.0;
  bool success = false;
  std::string collision = "none";
  int illegal_actions = 0;   // steps whose proposed action the static map says is illegal
  int filtered_actions = 0;  // of those, replaced by the a priori filter
  double path_length = 0.0;  // map cells driven (path_m / cell size)
  std::string outcome = "none";  // goal | wall | obstacle | time_limit | diverged
  double path_m = 0.0;       // metres driven
  double time_s = 0.0;       // simulated seconds
  double spl = 0.0;          // success * reference / max(reference, path_m) (Anderson et al. 2018)
  double epsilon = 0.0;
  bool evaluated = false;
  bool eval_success = false;
  double eval_path_length = 0.0;
  double eval_return = 0.0;
  int eval_steps = 0;
  std::string eval_collision;
  std::string eval_outcome;
  double eval_path_m = 0.0;
  double eval_time_s = 0.0;
  double eval_spl = 0.0;
  double eval_reference_m = 0.0;  // the evaluated episode's reference route (random pairs differ)
  double wall_time_s = 0.0;  // timing columns: excluded from determinism checks
  double cpu_time_s = 0.0;
};

// The version of a run folder's result files (episodes.csv, train.csv and eval.csv, whose last
// column holds it on every row, and summary.json's schema_version). 2: that column added;
// config.resolved.yaml and recordings name worlds relative to their folder.
inline constexpr int kResultsSchema = 2;

// Column names, in file order, and which ones are timings.
const std::vector<std::string>& episode_columns();
bool is_timing_column(const std::string& name);
std::string csv_header();
std::string csv_row(const EpisodeRow& r);

struct RunMetrics {
  int episodes = 0;
  double final_success = 0.0;          // greedy success over the last `window` episodes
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

}  // namespace rlnav::exp
