#pragma once
// Soaks (docs/testing.md#soaks): an environment driven by random actions through many episodes, with
// resets, sensing and fusion, recordings off, and the process's resident memory read at the start,
// after a warm-up and at the end, so a leak or an unbounded cache shows as growth.
#include <cstdint>

#include "experiments/run/config.hpp"

namespace rlnav::exp {

struct SoakResult {
  long long steps = 0, episodes = 0;
  double rss_start_mb = 0;  // after the env is built and first reset
  double rss_warm_mb = 0;   // after a tenth of the work
  double rss_end_mb = 0;
  double seconds = 0;
};

// The process's resident set size now (Linux /proc/self/statm), MiB.
double resident_mb();

// Random actions (uniform over the action box, or over the moves of a discrete env) until
// `max_steps` steps or `max_episodes` episodes, whichever comes first; each episode's seed from
// `seed`.
SoakResult soak(const RunConfig& cfg, long long max_steps, long long max_episodes, std::uint64_t seed);

}  // namespace rlnav::exp
