#pragma once
// Statistics across seeds: means and percentile-bootstrap confidence intervals, seeded so the
// same runs give the same report.
#include <cstdint>
#include <functional>
#include <utility>
#include <vector>

namespace rlnav::exp {

double mean(const std::vector<double>& v);
// 95% percentile bootstrap CI of the mean (Efron & Tibshirani 1993), `resamples` draws.
std::pair<double, double> bootstrap_ci(const std::vector<double>& v, std::uint64_t seed, int resamples = 10000);
// 95% Wilson score interval of a success rate k / n (Wilson 1927): sound at 0 and n, unlike the normal approximation.
std::pair<double, double> wilson_ci(int k, int n);

// Interquartile mean: the mean of the middle half, floor(n / 4) values cut from each end (as
// scipy.stats.trim_mean(v, 0.25), which rliable uses); NaN when empty.
double iqm(std::vector<double> v);

// A point estimate with its 95% percentile interval.
struct Interval {
  double point = 0, lo = 0, hi = 0;
};
// The statistic of all runs and its interval under the stratified bootstrap (Agarwal et al.
// 2021, "Deep RL at the edge of the statistical precipice"): each resample draws, within every
// task, as many runs as the task has, with replacement; the statistic is taken over the pooled
// resampled runs. Seeded: the same runs give the same interval.
Interval stratified_bootstrap(const std::vector<std::vector<double>>& runs_by_task,
                              const std::function<double(const std::vector<double>&)>& statistic, std::uint64_t seed,
                              int resamples = 2000);
// P(X > Y): the chance that a run of X beats a run of Y, ties counting half (the Mann-Whitney U
// statistic over n*m), averaged over tasks, with its stratified-bootstrap interval (X and Y
// resampled independently within each task).
Interval probability_of_improvement(const std::vector<std::vector<double>>& x, const std::vector<std::vector<double>>& y,
                                    std::uint64_t seed, int resamples = 2000);

}  // namespace rlnav::exp
