#include "experiments/run/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "core/error.hpp"
#include "core/text.hpp"

namespace rlnav::exp {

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
  m.final_evaluations = evals;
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

std::vector<CurvePoint> learning_curve(const std::vector<EpisodeRow>& rows) {
  std::vector<CurvePoint> out;
  out.reserve(rows.size());
  std::vector<int> evals;
  double rsum = 0, ssum = 0;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const EpisodeRow& row = rows[i];
    if (row.evaluated) evals.push_back(row.eval_success);
    const std::size_t from = evals.size() > kCurveWindow ? evals.size() - kCurveWindow : 0;
    double es = 0;
    for (std::size_t q = from; q < evals.size(); ++q) es += evals[q];
    rsum += row.ret - (i >= kCurveWindow ? rows[i - kCurveWindow].ret : 0.0);
    ssum += row.steps - (i >= kCurveWindow ? rows[i - kCurveWindow].steps : 0);
    const double n = static_cast<double>(std::min<std::size_t>(i + 1, kCurveWindow));
    out.push_back({row.episode, evals.empty() ? 0.0 : es / static_cast<double>(evals.size() - from), rsum / n, ssum / n,
                   row.wall_time_s});
  }
  return out;
}

}  // namespace rlnav::exp
