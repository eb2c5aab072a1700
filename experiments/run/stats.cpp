#include "experiments/run/stats.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/rng.hpp"

namespace rlnav::exp {

double mean(const std::vector<double>& v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  double s = 0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}

std::pair<double, double> bootstrap_ci(const std::vector<double>& v, std::uint64_t seed, int resamples) {
  if (v.empty()) return {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN()};
  if (v.size() == 1) return {v[0], v[0]};
  Rng rng(seed, "bootstrap");
  std::vector<double> means(static_cast<std::size_t>(resamples));
  for (auto& m : means) {
    double s = 0;
    for (std::size_t i = 0; i < v.size(); ++i) s += v[rng.below(v.size())];
    m = s / static_cast<double>(v.size());
  }
  std::sort(means.begin(), means.end());
  auto q = [&](double p) {
    const double pos = p * (resamples - 1);
    const auto lo = static_cast<std::size_t>(std::floor(pos));
    const auto hi = std::min(lo + 1, means.size() - 1);
    return means[lo] + (means[hi] - means[lo]) * (pos - static_cast<double>(lo));
  };
  return {q(0.025), q(0.975)};
}

std::pair<double, double> wilson_ci(int k, int n) {
  if (n <= 0) return {0.0, 1.0};
  const double z = 1.959963984540054, p = static_cast<double>(k) / n, z2 = z * z / n;
  const double c = (p + z2 / 2) / (1 + z2), h = z * std::sqrt(p * (1 - p) / n + z2 / (4 * n)) / (1 + z2);
  // Exact at the ends, where c - h and c + h are 0 and 1 up to rounding.
  return {k == 0 ? 0.0 : std::max(0.0, c - h), k == n ? 1.0 : std::min(1.0, c + h)};
}

double iqm(std::vector<double> v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  const std::size_t cut = v.size() / 4;
  double s = 0;
  for (std::size_t i = cut; i < v.size() - cut; ++i) s += v[i];
  return s / static_cast<double>(v.size() - 2 * cut);
}

namespace {

double percentile(std::vector<double>& v, double p) {
  std::sort(v.begin(), v.end());
  const double pos = p * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const auto hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (v[hi] - v[lo]) * (pos - static_cast<double>(lo));
}

// One stratified resample: each task's runs drawn with replacement.
void resample(const std::vector<std::vector<double>>& by_task, Rng& rng, std::vector<std::vector<double>>& out) {
  out.resize(by_task.size());
  for (std::size_t t = 0; t < by_task.size(); ++t) {
    out[t].resize(by_task[t].size());
    for (auto& x : out[t]) x = by_task[t][rng.below(by_task[t].size())];
  }
}

std::vector<double> pooled(const std::vector<std::vector<double>>& by_task) {
  std::vector<double> all;
  for (const auto& t : by_task) all.insert(all.end(), t.begin(), t.end());
  return all;
}

double poi(const std::vector<std::vector<double>>& x, const std::vector<std::vector<double>>& y) {
  double sum = 0;
  for (std::size_t t = 0; t < x.size(); ++t) {
    double wins = 0;
    for (double a : x[t])
      for (double b : y[t]) wins += a > b ? 1.0 : a == b ? 0.5 : 0.0;
    sum += wins / static_cast<double>(x[t].size() * y[t].size());
  }
  return sum / static_cast<double>(x.size());
}

bool usable(const std::vector<std::vector<double>>& by_task) {
  if (by_task.empty()) return false;
  for (const auto& t : by_task)
    if (t.empty()) return false;
  return true;
}

}  // namespace

Interval stratified_bootstrap(const std::vector<std::vector<double>>& runs_by_task,
                              const std::function<double(const std::vector<double>&)>& statistic, std::uint64_t seed,
                              int resamples) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (!usable(runs_by_task)) return {nan, nan, nan};
  Interval r;
  r.point = statistic(pooled(runs_by_task));
  Rng rng(seed, "stratified_bootstrap");
  std::vector<std::vector<double>> draw;
  std::vector<double> stats(static_cast<std::size_t>(resamples));
  for (auto& s : stats) {
    resample(runs_by_task, rng, draw);
    s = statistic(pooled(draw));
  }
  r.lo = percentile(stats, 0.025);
  r.hi = percentile(stats, 0.975);
  return r;
}

Interval probability_of_improvement(const std::vector<std::vector<double>>& x, const std::vector<std::vector<double>>& y,
                                    std::uint64_t seed, int resamples) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (!usable(x) || !usable(y) || x.size() != y.size()) return {nan, nan, nan};
  Interval r;
  r.point = poi(x, y);
  Rng rng(seed, "probability_of_improvement");
  std::vector<std::vector<double>> dx, dy;
  std::vector<double> stats(static_cast<std::size_t>(resamples));
  for (auto& s : stats) {
    resample(x, rng, dx);
    resample(y, rng, dy);
    s = poi(dx, dy);
  }
  r.lo = percentile(stats, 0.025);
  r.hi = percentile(stats, 0.975);
  return r;
}

}  // namespace rlnav::exp
