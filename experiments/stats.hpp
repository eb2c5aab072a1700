#pragma once
// Statistics across seeds: means and percentile-bootstrap confidence intervals, seeded so the
// same runs give the same report.
#include <cstdint>
#include <utility>
#include <vector>

namespace rlnav::exp {

double mean(const std::vector<double>& v);
// 95% percentile bootstrap CI of the mean (Efron & Tibshirani 1993), `resamples` draws.
std::pair<double, double> bootstrap_ci(const std::vector<double>& v, std::uint64_t seed, int resamples = 10000);
// 95% Wilson score interval of a success rate k / n (Wilson 1927): sound at 0 and n, unlike the normal approximation.
std::pair<double, double> wilson_ci(int k, int n);

}  // namespace rlnav::exp
