#include "experiments/run/soak.hpp"

#include <unistd.h>

#include <chrono>
#include <cstdio>

#include "core/error.hpp"
#include "core/rng.hpp"
#include "experiments/run/run.hpp"

namespace rlnav::exp {

double resident_mb() {
  long pages = 0, resident = 0;
  if (FILE* f = std::fopen("/proc/self/statm", "r")) {
    if (std::fscanf(f, "%ld %ld", &pages, &resident) != 2) resident = 0;
    std::fclose(f);
  }
  return static_cast<double>(resident) * static_cast<double>(::sysconf(_SC_PAGESIZE)) / (1024.0 * 1024.0);
}

SoakResult soak(const RunConfig& cfg, long long max_steps, long long max_episodes, std::uint64_t seed) {
  RLNAV_CHECK(max_steps > 0 && max_episodes > 0);
  const auto t0 = std::chrono::steady_clock::now();
  std::unique_ptr<Env> env = make_env(cfg);
  const EnvSpec& spec = env->spec();
  Rng rng(seed, "soak.actions");
  const std::uint64_t episode_seeds = derive_seed(seed, "soak.episodes");
  SoakResult r;
  env->reset(episode_seeds);
  r.rss_start_mb = resident_mb();
  const long long warm_steps = max_steps / 10, warm_episodes = max_episodes / 10;
  bool warm = false;
  EnvAction a;
  while (r.steps < max_steps && r.episodes < max_episodes) {
    if (spec.num_actions > 0) {
      a.index = static_cast<int>(rng.below(static_cast<std::uint64_t>(spec.num_actions)));
    } else {
      a.value.resize(spec.action.low.size());
      for (std::size_t i = 0; i < a.value.size(); ++i)
        a.value[i] = static_cast<float>(rng.uniform(spec.action.low[i], spec.action.high[i]));
    }
    env->step(a);
    ++r.steps;
    if (env->done()) {
      ++r.episodes;
      env->reset(episode_seeds + static_cast<std::uint64_t>(r.episodes));
    }
    if (!warm && (r.steps >= warm_steps || r.episodes >= warm_episodes)) {
      warm = true;
      r.rss_warm_mb = resident_mb();
    }
  }
  if (!warm) r.rss_warm_mb = resident_mb();
  r.rss_end_mb = resident_mb();
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace rlnav::exp
