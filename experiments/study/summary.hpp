#pragma once
// A sweep's summaries (docs/sweeps.md#summaries): per trial and per configuration, with IQM and
// stratified-bootstrap intervals, probability of improvement, curves and profiles.
#include <cstddef>
#include <string>

namespace rlnav::exp {

// The fewest finished seeds a configuration needs for summary.md and summary.csv to give an
// interval: a percentile bootstrap over 2 or 3 seeds has a handful of distinct resamples and
// says nothing (2 equal seeds gave "1 [1, 1]").
inline constexpr std::size_t kMinSeedsForInterval = 5;

// Rebuilds trials.csv, summary.csv, curves.csv, profiles.csv and summary.md (and curves.png,
// with a python3 that has matplotlib) from the trial folders (partial sweeps too).
void summarize_sweep(const std::string& dir);
// Per-trial state from the manifest and the folders, as a table on stdout.
int sweep_status(const std::string& dir);

}  // namespace rlnav::exp
