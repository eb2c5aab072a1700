#include "experiments/run/episode.hpp"

#include <signal.h>

#include <cmath>
#include <filesystem>
#include <optional>
#include <tuple>

#include "core/error.hpp"
#include "core/rng.hpp"
#include "core/thread_pool.hpp"
#include "experiments/run/make.hpp"
#include "experiments/run/run_dir.hpp"
#include "experiments/run/stats.hpp"

namespace rlnav::exp {

namespace fs = std::filesystem;

namespace {
// The rates, interval and means of a summary from its counts and sums (SPL over every episode,
// path and time over every success).
void close_summary(EvalSummary& s, double spl_sum, double path_sum, double time_sum, double ratio_sum) {
  s.success_rate = s.rate(s.successes);
  s.wall_rate = s.rate(s.wall);
  s.obstacle_rate = s.rate(s.obstacle);
  s.time_limit_rate = s.rate(s.time_limit);
  s.diverged_rate = s.rate(s.diverged);
  if (s.episodes > 0) std::tie(s.success_lo, s.success_hi) = wilson_ci(s.successes, s.episodes);
  s.spl = s.episodes ? spl_sum / s.episodes : 0.0;
  s.mean_path_m = s.successes ? path_sum / s.successes : std::nan("");
  s.mean_time_to_goal_s = s.successes ? time_sum / s.successes : std::nan("");
  s.mean_time_ratio = s.successes ? ratio_sum / s.successes : std::nan("");
}
}  // namespace

EvalSummary pool(const std::vector<EvalSummary>& parts) {
  EvalSummary s;
  double spl_sum = 0, path = 0, time = 0, ratio = 0;
  for (const EvalSummary& p : parts) {
    s.episodes += p.episodes;
    s.successes += p.successes;
    s.wall += p.wall;
    s.obstacle += p.obstacle;
    s.time_limit += p.time_limit;
    s.diverged += p.diverged;
    s.steps += p.steps;
    spl_sum += p.spl * p.episodes;
    if (p.successes > 0) {
      path += p.mean_path_m * p.successes;
      time += p.mean_time_to_goal_s * p.successes;
      ratio += p.mean_time_ratio * p.successes;
    }
  }
  close_summary(s, spl_sum, path, time, ratio);
  return s;
}

double spl(bool success, double reference_m, double path_m) {
  if (!success) return 0.0;
  return path_m <= reference_m ? 1.0 : reference_m / path_m;
}

agent::Observation observation_view(const std::vector<float>& features, int state) {
  return {state, features.data(), static_cast<int>(features.size())};
}

void to_env_action(const agent::Action& a, EnvAction& out) {
  out.index = a.index;
  out.value.assign(a.value.data(), a.value.data() + a.value.size());
}

namespace {

agent::Action to_agent(const EnvAction& a) {
  agent::Action out;
  if (!a.value.empty()) {
    out.value = Eigen::Map<const Eigen::VectorXf>(a.value.data(), static_cast<Eigen::Index>(a.value.size()));
  } else {
    out.index = a.index;
  }
  return out;
}

}  // namespace

void add_step(EpisodeStats& s, const TimeStep& ts) {
  s.illegal += ts.info.illegal;
  s.filtered += ts.info.filtered;
  s.ret += ts.reward;
}

void close_episode(EpisodeStats& s, const TimeStep& last) {
  s.steps = last.info.steps;
  s.path_m = last.info.path_m;
  s.time_s = last.info.time_s;
}

void check_replayed_step(const TimeStep& ts, std::size_t logged, const std::string& episode) {
  // The checkpoint was taken between steps, so no replayed step may end the episode.
  if (ts.terminated || ts.truncated)
    throw std::runtime_error("resume: " + episode + " ended at step " + std::to_string(ts.info.steps) + " before the checkpoint's " +
                             std::to_string(logged) + " steps (the env is not deterministic, or the world files changed)");
}

EpisodeStats run_episode(Env& env, agent::Learner& learner, EpisodeMode mode, std::uint64_t seed, Recorder* recorder,
                         int episode, const char* kind, EpisodeControl* ctl) {
  EpisodeStats s;
  TimeStep ts = env.reset(seed);
  std::vector<float> obs = *ts.obs;
  int state = ts.state;
  if (recorder) recorder->begin(env, episode, kind);
  const bool learn = mode != EpisodeMode::Eval;
  const bool resumed = ctl && ctl->replay && !ctl->replay->empty();
  if (learn && !resumed) learner.begin_episode();
  auto account = [&](const EnvAction& a) {
    add_step(s, ts);
    if (recorder) recorder->step(env, ts, &a);
    if (ctl && ctl->log) ctl->log->push_back(a);
    obs = *ts.obs;
    state = ts.state;
    if (ctl && ctl->step_counter && ++*ctl->step_counter == ctl->kill_after_steps) ::raise(SIGKILL);
  };
  bool done = false;
  if (resumed)
    for (const EnvAction& a : *ctl->replay) {
      ts = env.step(a);
      check_replayed_step(ts, ctl->replay->size(), "the replayed episode");
      account(a);
    }
  EnvAction ea;
  while (!done) {
    if (ctl && ctl->stop && *ctl->stop) {
      ctl->interrupted = true;
      break;
    }
    const agent::Observation o = observation_view(obs, state);
    agent::Action a;
    if (mode == EpisodeMode::Demo) {
      if (!env.expert_action(ea)) break;
      a = to_agent(ea);
    } else {
      // The learner is told the action it proposed: the filter is part of the dynamics it
      // learns, so a critic is never asked to extrapolate to proposals it saw replaced.
      a = learner.act(o, mode == EpisodeMode::Train);
      to_env_action(a, ea);
    }
    ts = env.step(ea);
    if (learn) learner.observe(o, a, ts.reward, observation_view(*ts.obs, ts.state), ts.terminated, ts.truncated);
    done = ts.terminated || ts.truncated;
    if (done) s.outcome = ts.info.outcome;
    account(ea);
  }
  close_episode(s, ts);
  if (mode == EpisodeMode::Train && !(ctl && ctl->interrupted)) learner.end_episode({s.success(), s.ret, s.steps});
  return s;
}

namespace {
// What a summary needs of one test episode: its stats and its world's references (a multi-world
// env changes them at each reset).
struct TestEpisode {
  EpisodeStats e;
  double ref_time_s = 0, ref_length_m = 0;
};

TestEpisode test_episode(Env& env, agent::Learner& learner, std::uint64_t seed, Recorder* rec, int i, EpisodeControl* ctl) {
  TestEpisode t;
  t.e = run_episode(env, learner, EpisodeMode::Eval, seed, rec, i, "eval", ctl);
  t.ref_time_s = env.reference_time_s();
  t.ref_length_m = env.reference_length_m();
  return t;
}

// Summed in episode order, however the episodes were run.
EvalSummary summarize(const std::vector<TestEpisode>& eps) {
  EvalSummary s;
  s.episodes = static_cast<int>(eps.size());
  double path = 0, time = 0, spl_sum = 0, ratio = 0;
  for (const TestEpisode& t : eps) {
    const EpisodeStats& e = t.e;
    s.steps += e.steps;
    switch (e.outcome) {
      case Outcome::Goal:
        ++s.successes;
        path += e.path_m;
        time += e.time_s;
        // A start inside the goal disk has no reference time; its episode counts as at top speed.
        ratio += t.ref_time_s > 0 ? e.time_s / t.ref_time_s : 1.0;
        break;
      case Outcome::Wall: ++s.wall; break;
      case Outcome::Obstacle: ++s.obstacle; break;
      case Outcome::TimeLimit: ++s.time_limit; break;
      case Outcome::Diverged: ++s.diverged; break;
      case Outcome::None: break;
    }
    spl_sum += spl(e.success(), t.ref_length_m, e.path_m);
  }
  close_summary(s, spl_sum, path, time, ratio);
  return s;
}
}  // namespace

EvalSummary evaluate(Env& env, agent::Learner& learner, int episodes, std::uint64_t seed, const RunConfig& cfg,
                     const std::string& record_dir, int record, EpisodeControl* ctl) {
  RLNAV_CHECK(episodes > 0);
  const std::uint64_t base = derive_seed(seed, "test");
  std::optional<Recorder> rec;
  if (!record_dir.empty() && record > 0) {
    rec.emplace(make_recorder(cfg));
    fs::create_directories(record_dir);
  }
  std::vector<TestEpisode> eps;
  for (int i = 0; i < episodes; ++i) {
    const bool keep = rec && i < record;
    eps.push_back(test_episode(env, learner, base + static_cast<std::uint64_t>(i), keep ? &*rec : nullptr, i, ctl));
    if (ctl && ctl->interrupted) {
      EvalSummary s;
      s.episodes = episodes;
      s.interrupted = true;
      return s;
    }
    if (keep) save_record((fs::path(record_dir) / RunDir::test_recording_name(i)).string(), rec->record());
  }
  return summarize(eps);
}

EvalSummary evaluate_parallel(const std::vector<Env*>& envs, const agent::Learner& learner, int episodes, std::uint64_t seed,
                              ThreadPool& pool) {
  RLNAV_CHECK(episodes > 0 && !envs.empty());
  const std::uint64_t base = derive_seed(seed, "test");
  const int T = std::min(static_cast<int>(envs.size()), episodes);
  std::vector<std::unique_ptr<agent::Learner>> policies;
  for (int t = 0; t < T; ++t) {
    policies.push_back(learner.greedy_copy());
    RLNAV_CHECK(policies.back() != nullptr);
  }
  std::vector<TestEpisode> eps(static_cast<std::size_t>(episodes));
  // Task t owns env t and policy t: episodes t, t + T, ...
  pool.run(T, [&](int t) {
    for (int i = t; i < episodes; i += T)
      eps[static_cast<std::size_t>(i)] =
          test_episode(*envs[static_cast<std::size_t>(t)], *policies[static_cast<std::size_t>(t)], base + static_cast<std::uint64_t>(i),
                       nullptr, i, nullptr);
  });
  return summarize(eps);
}

}  // namespace rlnav::exp
