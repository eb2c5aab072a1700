#pragma once
// A run folder's result rows (docs/formats.md#run-results): one field table per row type drives
// the CSV header, CSV writing and reading, the checkpoint's binary form and JSON, so a column is
// named and typed in one place (as Drake's yaml serialization visits a struct's fields).
#include <cstdint>
#include <istream>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "agent/learner.hpp"

namespace rlnav::exp {

// The version of a run folder's result files (episodes.csv, train.csv and eval.csv, whose last
// column holds it on every row, and summary.json's schema_version). 2: that column added;
// config.resolved.yaml and recordings name worlds relative to their folder.
inline constexpr int kResultsSchema = 2;

// How a field takes part in each form.
enum FieldFlags : unsigned {
  kField = 0,
  kEvalOnly = 1,    // empty in CSV and null in JSON when the row has no evaluation
  kTiming = 2,      // differs between identical runs: outside checkpoints' deterministic state
  kBinaryOnly = 4,  // in checkpoints only (CSV readers derive it)
};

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

// episodes.csv's columns, in file order (schema_version is appended by the writers).
template <class V, class Row>
void visit_fields(V& v, Row& r) {
  v("evaluated", r.evaluated, kBinaryOnly);
  v("episode", r.episode, kField);
  v("steps", r.steps, kField);
  v("return", r.ret, kField);
  v("success", r.success, kField);
  v("collision", r.collision, kField);
  v("illegal_actions", r.illegal_actions, kField);
  v("filtered_actions", r.filtered_actions, kField);
  v("path_length", r.path_length, kField);
  v("epsilon", r.epsilon, kField);
  v("eval_success", r.eval_success, kEvalOnly);
  v("eval_path_length", r.eval_path_length, kEvalOnly);
  v("eval_return", r.eval_return, kEvalOnly);
  v("eval_steps", r.eval_steps, kEvalOnly);
  v("eval_collision", r.eval_collision, kEvalOnly);
  v("outcome", r.outcome, kField);
  v("path_m", r.path_m, kField);
  v("time_s", r.time_s, kField);
  v("spl", r.spl, kField);
  v("eval_outcome", r.eval_outcome, kEvalOnly);
  v("eval_path_m", r.eval_path_m, kEvalOnly);
  v("eval_time_s", r.eval_time_s, kEvalOnly);
  v("eval_spl", r.eval_spl, kEvalOnly);
  v("eval_reference_m", r.eval_reference_m, kEvalOnly);
  v("wall_time_s", r.wall_time_s, kTiming);
  v("cpu_time_s", r.cpu_time_s, kTiming);
}

// train.csv: the learner's statistics every train.stats_every updates.
struct TrainRow {
  int episode = 0;
  agent::LearnerStats stats;
};
template <class V, class Row>
void visit_fields_train(V& v, Row& r) {
  v("episode", r.episode, kField);
  v("updates", r.stats.updates, kField);
  v("critic_loss", r.stats.critic_loss, kField);
  v("actor_loss", r.stats.actor_loss, kField);
  v("mean_q", r.stats.mean_q, kField);
  v("epsilon", r.stats.epsilon, kField);
  v("noise_scale", r.stats.noise_scale, kField);
}

// Greedy episodes on a fixed test set (rlnav eval, eval.csv, the reports).
struct EvalSummary {
  int episodes = 0, successes = 0, wall = 0, obstacle = 0, time_limit = 0, diverged = 0;
  long long steps = 0;
  double success_rate = 0, success_lo = 0, success_hi = 0;  // 95% Wilson interval
  double wall_rate = 0, obstacle_rate = 0, time_limit_rate = 0, diverged_rate = 0;
  double spl = 0;                 // mean over all episodes
  double mean_path_m = 0;         // successful episodes; NaN when none
  double mean_time_to_goal_s = 0; // successful episodes; NaN when none
  double mean_time_ratio = 0;     // successful episodes' time over the reference at top speed; NaN when none
  double rate(int k) const { return episodes ? static_cast<double>(k) / episodes : 0.0; }
  bool interrupted = false;
};
// The summary as rlnav eval --json and Python's rlnav.eval give it (v(name, lo, hi) is an interval).
template <class V, class S>
void visit_fields_summary(V& v, S& s) {
  v("episodes", s.episodes, kField);
  v("successes", s.successes, kField);
  v("success_rate", s.success_rate, kField);
  v("success_ci95", s.success_lo, s.success_hi);
  v("wall_rate", s.wall_rate, kField);
  v("obstacle_rate", s.obstacle_rate, kField);
  v("time_limit_rate", s.time_limit_rate, kField);
  v("diverged_rate", s.diverged_rate, kField);
  v("spl", s.spl, kField);
  v("mean_path_m", s.mean_path_m, kField);
  v("mean_time_to_goal_s", s.mean_time_to_goal_s, kField);
  v("mean_time_ratio", s.mean_time_ratio, kField);
  v("steps", s.steps, kField);
}

// eval.csv: the training-time test set after an episode.
struct EvalRow {
  int episode = 0;
  EvalSummary s;
};
template <class V, class Row>
void visit_fields_eval(V& v, Row& r) {
  v("episode", r.episode, kField);
  v("test_episodes", r.s.episodes, kField);
  v("success_rate", r.s.success_rate, kField);
  v("success_ci_low", r.s.success_lo, kField);
  v("success_ci_high", r.s.success_hi, kField);
  v("wall_rate", r.s.wall_rate, kField);
  v("obstacle_rate", r.s.obstacle_rate, kField);
  v("time_limit_rate", r.s.time_limit_rate, kField);
  v("diverged_rate", r.s.diverged_rate, kField);
  v("spl", r.s.spl, kField);
  v("mean_path_m", r.s.mean_path_m, kField);
  v("mean_time_to_goal_s", r.s.mean_time_to_goal_s, kField);
}

// Column names, in file order (with schema_version last), and which ones are timings.
const std::vector<std::string>& episode_columns();
bool is_timing_column(const std::string& name);
std::string csv_header();  // episodes.csv
std::string csv_row(const EpisodeRow& r);
std::string train_csv_header();
std::string csv_row(const TrainRow& r);
std::string eval_csv_header();
std::string csv_row(const EvalRow& r);

// episodes.csv back (schema 1, without the schema_version column, or this one); InputError
// naming the file, line and column for anything malformed.
std::vector<EpisodeRow> read_episodes(const std::string& file);

// The checkpoint's form of a row (every field but the timings).
void put_row(std::ostream& o, const EpisodeRow& r);
EpisodeRow get_row(std::istream& i);

// A number in JSON, null when not finite (JSON has no NaN or infinity).
nlohmann::json finite_or_null(double v);
// Every JSON file rlnav reads (recordings, manifests, summaries, status files) is parsed here:
// nesting deeper than kMaxJsonDepth is refused, since nlohmann's dump and comparisons recurse
// and a file of 100,000 brackets would overflow the stack. Errors name `file`.
inline constexpr int kMaxJsonDepth = 64;
nlohmann::json parse_json_input(const std::string& text, const std::string& file, const char* what);

nlohmann::json to_json(const EpisodeRow& r);
nlohmann::json to_json(const EvalSummary& s);

}  // namespace rlnav::exp
