#include "experiments/run/make.hpp"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <optional>
#include <sstream>

#include "core/error.hpp"
#include "core/fs.hpp"
#include "core/rng.hpp"
#include "core/text.hpp"
#include "experiments/run/checkpoint.hpp"
#include "experiments/run/episode.hpp"
#include "experiments/run/loop_state.hpp"
#include "sim/env/checked_env.hpp"
#include "sim/env/feasibility.hpp"
#include "sim/env/grid_env.hpp"
#include "sim/env/robot_env.hpp"
#include "sim/gen/mix.hpp"
#include "sim/robot/footprint.hpp"
#include "sim/sensors/sensors.hpp"
#include "sim/world/world.hpp"
#include "sim/world/yaml_reader.hpp"

namespace rlnav::exp {

namespace fs = std::filesystem;

std::unique_ptr<CheckedEnv> make_env(const RunConfig& cfg) {
  if (cfg.tier == Tier::Physics && cfg.generate) {
    // Generated worlds take `world`'s robot, sensors and physics rates; each is navigable for the
    // robot's footprint by construction (generate_world), so no feasibility check per episode.
    const Scenario like = load_scenario(cfg.world);
    const WorldMix mix = *cfg.generate;
    const double inflate = footprint_radius(*like.robot) + kPlanClearanceM;
    const double top = options_for_robot(*like.robot, cfg.robot.physics).limits.v_max;
    ScenarioDraw draw = [like, mix, inflate, top](std::uint64_t episode_seed, int level) {
      return Scenario{mix_world(mix, episode_seed, inflate, top, *like.world, level), like.robot, like.sensors};
    };
    return std::make_unique<CheckedEnv>(std::make_unique<RobotEnv>(std::move(draw), derive_seed(mix.seed, "worlds.probe"), cfg.robot));
  }
  if (cfg.tier == Tier::Physics) {
    std::vector<Scenario> sc;
    RobotCache robots;
    for (const auto& w : cfg.worlds) {
      sc.push_back(load_scenario(w, {}, {}, &robots));
      // A world no run can solve is refused before training spends hours on it, as an unreachable goal is.
      const Feasibility f = physics_feasibility(*sc.back().world, *sc.back().robot,
                                                   options_for_robot(*sc.back().robot, cfg.robot.physics).limits);
      if (!f.impossible.empty()) throw NoAnswer(w + ": no episode can succeed: " + f.impossible.front() + " (rlnav check " + w + ")");
    }
    return std::make_unique<CheckedEnv>(std::make_unique<RobotEnv>(std::move(sc), cfg.robot));
  }
  const auto world = load_world(cfg.world);
  auto env = std::make_unique<GridEnv>(world, cfg.reward, cfg.tabular_state);
  env->set_filter(cfg.prior.filter_illegal);
  return std::make_unique<CheckedEnv>(std::move(env));
}

std::unique_ptr<agent::Learner> make_learner(const RunConfig& cfg, const EnvSpec& spec) {
  const std::uint64_t seed = derive_seed(cfg.seed, "learner");
  if (cfg.agent.is_tabular()) {
    if (spec.num_states <= 0 || spec.num_actions <= 0)
      throw InputError(cfg.file + ": key 'agent.type': " + cfg.agent.type + " needs a tabular env (the " + to_string(spec.tier) +
                       " tier has none)");
    // Sizes are checked before anything is allocated (docs/formats.md#limits).
    if (spec.num_states * spec.num_actions > kMaxTabularEntries)
      throw InputError(cfg.file + ": key 'env.tabular_state': " + std::to_string(spec.num_states) + " states x " +
                       std::to_string(spec.num_actions) + " actions exceed the Q-table limit of " +
                       std::to_string(kMaxTabularEntries) + " entries (the moving obstacles' motion repeats only " +
                       "after many steps; tabular_state: cell, or simpler speed ratios)");
    return std::make_unique<agent::TabularLearner>(static_cast<int>(spec.num_states), spec.num_actions, cfg.agent.tabular, seed);
  }
  // The replay buffer holds s, a, r, s2 and flags per transition as floats (plus PER's tree).
  const double floats = 2.0 * static_cast<double>(spec.observation.size()) + static_cast<double>(spec.action.size()) + 3.0;
  const double bytes = static_cast<double>(cfg.agent.ddpg.buffer) * (floats * 4.0 + 16.0);
  if (bytes > kMaxReplayBytes)
    throw InputError(cfg.file + ": key 'agent.buffer': " + std::to_string(cfg.agent.ddpg.buffer) + " transitions of " +
                     std::to_string(spec.observation.size()) + "-float observations take " +
                     std::to_string(static_cast<long long>(bytes / (1 << 20))) + " MiB; the limit is " +
                     std::to_string(static_cast<long long>(kMaxReplayBytes / (1 << 20))) + " MiB");
  return agent::make_ddpg(spec.observation.size(), spec.action.size(), cfg.agent.ddpg, seed);
}

Recorder make_recorder(const RunConfig& cfg) {
  // The grid tier has no sensors of its own: its scans are cast with the world file's lidar.
  LidarConfig lc;
  if (cfg.record.lidar && cfg.tier == Tier::Grid) lc = load_sensor_config(cfg.world).lidar;
  return Recorder(cfg.record.lidar, lc);
}

void check_perturbation(const RunConfig& cfg, const Randomization& perturb) {
  if (perturb.any() && cfg.tier != Tier::Physics)
    throw InputError("--perturb: only for physics-tier runs (" + cfg.file + " is the grid tier's)");
}

namespace {
// Whether a learner made for one env fits another: the same observation, actions and states.
bool same_spaces(const EnvSpec& a, const EnvSpec& b) {
  return a.observation.names == b.observation.names && a.observation.low == b.observation.low &&
         a.observation.high == b.observation.high && a.action.names == b.action.names && a.action.low == b.action.low &&
         a.action.high == b.action.high && a.num_actions == b.num_actions && a.num_states == b.num_states;
}
}  // namespace

LoadedRun load_checkpoint(const std::string& checkpoint, const std::vector<std::string>& worlds, bool random_pairs,
                          const Randomization& perturb, const std::pair<const LoadedRun*, EnvSpec>* same_policy) {
  const fs::path dir = fs::path(checkpoint).parent_path();
  const std::string cfg_file = (dir / "config.resolved.yaml").string();
  if (!input_exists(checkpoint)) throw InputError(checkpoint + ": checkpoint not found");
  if (!input_exists(cfg_file))
    throw InputError(checkpoint + ": no config.resolved.yaml beside it (a checkpoint is read with its run folder's config)");
  LoadedRun r;
  // --world replaces the run's worlds before its config is read, so a run folder copied from
  // elsewhere, whose worlds are not at their old paths, still loads.
  std::vector<std::string> sets;
  if (!worlds.empty()) {
    std::vector<std::string> abs;
    for (const auto& w : worlds) {
      if (!input_exists(w)) throw InputError("--world " + w + ": file not found");
      abs.push_back(fs::absolute(w).lexically_normal().string());
    }
    YAML::Emitter one, list;
    one << abs.front();
    list << YAML::Flow << abs;
    sets.push_back(std::string("world=") + one.c_str());
    const YAML::Node n = load_yaml_file(cfg_file);
    if (n["env"] && n["env"]["worlds"]) sets.push_back(std::string("env.worlds=") + list.c_str());
  }
  r.cfg = load_run_config(cfg_file, sets);
  if (!worlds.empty()) {
    r.cfg.world = fs::absolute(worlds.front()).lexically_normal().string();
    r.cfg.worlds.clear();
    r.cfg.generate.reset();
    for (const auto& w : worlds) r.cfg.worlds.push_back(fs::absolute(w).lexically_normal().string());
  }
  if (random_pairs && r.cfg.tier != Tier::Physics)
    throw InputError("--random-pairs: only for physics-tier runs (the grid tier has one start)");
  // The world's start and goal unless asked for pairs, whatever the run trained on.
  r.cfg.robot.starts.random = random_pairs;
  check_perturbation(r.cfg, perturb);
  r.cfg.robot.randomize = perturb;
  r.env = make_env(r.cfg);
  if (same_policy && same_spaces(r.env->spec(), same_policy->second)) {
    const LoadedRun& p = *same_policy->first;
    r.learner = p.learner;
    r.policy_episode = p.policy_episode;
    r.kept = p.kept;
    r.policy = p.policy;
    return r;
  }
  r.learner = make_learner(r.cfg, r.env->spec());
  try {
    if (is_full_checkpoint(checkpoint)) {
      const Checkpoint c = read_checkpoint(checkpoint, true);
      MemBuf mb(c.data.data() + c.learner_offset, c.data.size() - c.learner_offset);
      std::istream in(&mb);
      r.learner->load(in);  // the policy: the prefix of the training state
      try {
        const LoopState L = decode_loop(c.sections.loop, r.cfg);
        if (L.episode > r.cfg.train.episodes && r.cfg.train.keep_best && L.best_episode > 0) {
          r.policy_episode = L.best_episode;
          r.kept = true;
          r.policy = "the kept policy (train.keep_best) of episode " + std::to_string(L.best_episode) + ", test success " +
                     csv_number(L.best_success, "%.2f");
        } else {
          r.policy_episode = L.episode - 1;
          r.policy = "the policy after episode " + std::to_string(L.episode - 1);
        }
      } catch (const std::runtime_error&) {
        r.policy = "the checkpoint's policy";
      }
    } else {
      std::istringstream in(read_text_file(checkpoint, kMaxCheckpointBytes));
      r.learner->load(in);
      // A policy-only file is the policy and nothing else.
      if (in.peek() != std::char_traits<char>::eof()) throw InputError(checkpoint + ": trailing bytes after the policy");
    }
  } catch (const InputError&) {
    throw;
  } catch (const std::runtime_error& e) {
    throw InputError(checkpoint + ": " + e.what());
  }
  try {
    r.learner->check_finite();  // a NaN policy is refused, never evaluated or filmed
  } catch (const std::runtime_error& e) {
    throw InputError(checkpoint + ": the policy holds non-finite values (" + e.what() + ")");
  }
  return r;
}

CheckpointEval evaluate_checkpoint(const std::string& checkpoint, const std::vector<std::string>& worlds, int episodes,
                                   std::uint64_t seed, bool random_pairs, const std::string& record_dir, int record,
                                   const Randomization& perturb) {
  // The file is read once: every further world shares the first's learner (a greedy policy holds
  // no state between episodes, so each world's episodes are what a fresh load gives).
  LoadedRun first;  // its learner, config and policy (not its env)
  std::optional<std::pair<const LoadedRun*, EnvSpec>> shared;
  auto load = [&](const std::vector<std::string>& ws) {
    if (shared) return load_checkpoint(checkpoint, ws, random_pairs, perturb, &*shared);
    LoadedRun r = load_checkpoint(checkpoint, ws, random_pairs, perturb);
    first.cfg = r.cfg;
    first.learner = r.learner;
    first.policy_episode = r.policy_episode;
    first.kept = r.kept;
    first.policy = r.policy;
    shared.emplace(&first, r.env->spec());
    return r;
  };
  return evaluate_runs(load, worlds, episodes, seed, record_dir, record);
}

CheckpointEval evaluate_runs(const std::function<LoadedRun(const std::vector<std::string>&)>& load,
                             const std::vector<std::string>& worlds, int episodes, std::uint64_t seed,
                             const std::string& record_dir, int record) {
  const auto t0 = std::chrono::steady_clock::now();
  CheckpointEval out;
  std::vector<std::string> ws;
  for (const auto& w : worlds) {
    if (!input_exists(w)) throw InputError("--world " + w + ": file not found");
    std::vector<std::string> expanded;
    try {
      expanded = expand_world_arg(w);  // a folder or a world list: each of its worlds
    } catch (const InputError& e) {
      throw InputError("--world " + w + ": " + e.what());
    }
    for (const auto& x : expanded) ws.push_back(fs::absolute(x).lexically_normal().string());
  }
  std::sort(ws.begin(), ws.end());
  ws.erase(std::unique(ws.begin(), ws.end()), ws.end());
  if (ws.size() <= 1) {
    LoadedRun r = load(ws);
    out.pooled = evaluate(*r.env, *r.learner, episodes, seed, r.cfg, record_dir, record);
    if (!ws.empty()) out.worlds.emplace_back(ws.front(), out.pooled);
    out.cfg = std::move(r.cfg);
    out.policy_episode = r.policy_episode;
    out.policy = r.policy;
  } else {
    std::vector<EvalSummary> parts;
    for (std::size_t k = 0; k < ws.size(); ++k) {
      LoadedRun r = load({ws[k]});
      const std::string rec =
          record_dir.empty() ? "" : (fs::path(record_dir) / (std::to_string(k) + "_" + fs::path(ws[k]).stem().string())).string();
      parts.push_back(evaluate(*r.env, *r.learner, episodes, seed, r.cfg, rec, record));
      out.worlds.emplace_back(ws[k], parts.back());
      if (k == 0) {
        out.cfg = std::move(r.cfg);
        out.policy_episode = r.policy_episode;
        out.policy = r.policy;
      }
    }
    out.cfg.worlds = ws;
    out.pooled = pool(parts);
  }
  out.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

EpisodeRecord greedy_episode(const std::string& checkpoint, const std::string& world_file, bool lidar) {
  LoadedRun r = load_checkpoint(checkpoint, world_file.empty() ? std::vector<std::string>{} : std::vector<std::string>{world_file});
  RunConfig rc = r.cfg;
  rc.record.lidar = lidar;
  Recorder recorder = make_recorder(rc);
  // Numbered by the episode whose policy it is (it was train.episodes: a kept policy read as the last one's).
  run_episode(*r.env, *r.learner, EpisodeMode::Eval, derive_seed(r.cfg.seed, "eval"), &recorder, r.policy_episode,
              r.kept ? "kept policy" : "policy");
  return recorder.record();
}

}  // namespace rlnav::exp
