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

}  // namespace rlnav::exp
