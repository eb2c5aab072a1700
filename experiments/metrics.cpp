#include "experiments/metrics.hpp"

#include <cmath>
#include <cstdio>
#include <limits>

#include "core/error.hpp"
#include "core/text.hpp"

namespace rlnav::exp {

const std::vector<std::string>& episode_columns() {
  static const std::vector<std::string> c = {
      "episode",          "steps",        "return",           "success",     "collision",
      "illegal_actions",  "filtered_actions", "path_length",  "epsilon",     "eval_success",
      "eval_path_length", "eval_return",  "eval_steps",  "eval_collision", "outcome", "path_m", "time_s", "spl",
      "eval_outcome", "eval_path_m", "eval_time_s", "eval_spl", "eval_reference_m", "wall_time_s", "cpu_time_s", "schema_version"};
  return c;
}

bool is_timing_column(const std::string& name) { return name == "wall_time_s" || name == "cpu_time_s"; }

std::string csv_header() {
  std::string h;
  for (const auto& c : episode_columns()) h += (h.empty() ? "" : ",") + c;
  return h + "\n";
}

static std::string num(double v) { return csv_number(v); }

std::string csv_row(const EpisodeRow& r) {
  std::string s;
  auto add = [&](const std::string& v) { s += (s.empty() ? "" : ",") + v; };
  add(std::to_string(r.episode));
  add(std::to_string(r.steps));
  add(num(r.ret));
  add(r.success ? "1" : "0");
  add(r.collision);
  add(std::to_string(r.illegal_actions));
  add(std::to_string(r.filtered_actions));
  add(num(r.path_length));
  add(num(r.epsilon));
  add(r.evaluated ? (r.eval_success ? "1" : "0") : "");
  add(r.evaluated ? num(r.eval_path_length) : "");
  add(r.evaluated ? num(r.eval_return) : "");
  add(r.evaluated ? std::to_string(r.eval_steps) : "");
  add(r.evaluated ? r.eval_collision : "");
  add(r.outcome);
  add(num(r.path_m));
  add(num(r.time_s));
  add(num(r.spl));
  add(r.evaluated ? r.eval_outcome : "");
  add(r.evaluated ? num(r.eval_path_m) : "");
  add(r.evaluated ? num(r.eval_time_s) : "");
  add(r.evaluated ? num(r.eval_spl) : "");
  add(r.evaluated ? num(r.eval_reference_m) : "");
  add(num(r.wall_time_s));
  add(num(r.cpu_time_s));
  add(std::to_string(kResultsSchema));
  return s + "\n";
}

RunMetrics compute_metrics(const std::vector<EpisodeRow>& rows, double reference_m) {
  RLNAV_CHECK(!rows.empty());
  RunMetrics m;
  const int n = static_cast<int>(rows.size());
  m.episodes = n;
  // Convergence: the first evaluated E whose evaluations from E on, 20 in a row, all succeed.
  // Unevaluated rows (train.eval_every > 1) are skipped, not counted as failures.
  m.episodes_to_converge = n;
  m.cpu_s_to_converge = rows.back().cpu_time_s;
  int streak = 0, first = -1;
  std::vector<long long> steps_upto(rows.size());
  for (int i = 0; i < n; ++i) steps_upto[i] = (i ? steps_upto[i - 1] : 0) + rows[i].steps;
  m.steps_to_converge = steps_upto.back();
  for (int i = 0; i < n; ++i) {
    if (!rows[i].evaluated) continue;
    if (!rows[i].eval_success) {
      streak = 0;
      continue;
    }
    if (streak++ == 0) first = i;
    if (streak == kConvergeRun) {
      m.converged = true;
      m.episodes_to_converge = rows[first].episode;
      m.cpu_s_to_converge = rows[first].cpu_time_s;
      m.steps_to_converge = steps_upto[first];
      break;
    }
  }
  const int from = std::max(0, n - kFinalWindow);
  int evals = 0, succ = 0;
  double path = 0.0, ret = 0.0;
  for (int i = from; i < n; ++i) {
    ret += rows[i].ret;
    if (!rows[i].evaluated) continue;
    ++evals;
    if (rows[i].eval_success) {
      ++succ;
      // Against the episode's own route where known (random pairs), else the run's.
      const double ref = rows[i].eval_reference_m;
      path += ref > 0 && ref != reference_m ? rows[i].eval_path_m / ref * reference_m : rows[i].eval_path_m;
    }
  }
  m.final_success = evals ? static_cast<double>(succ) / evals : 0.0;
  m.path_ratio = succ ? (path / succ) / reference_m : std::numeric_limits<double>::quiet_NaN();
  m.mean_return_last = ret / (n - from);
  long long steps = 0, illegal = 0;
  for (const auto& r : rows) {
    steps += r.steps;
    illegal += r.illegal_actions;
  }
  m.illegal_action_rate = steps ? static_cast<double>(illegal) / static_cast<double>(steps) : 0.0;
  return m;
}

}  // namespace rlnav::exp
