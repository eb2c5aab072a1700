#pragma once
// Run configs (docs/formats.md#run-configs): one YAML file names the world, the agent, the reward and
// the training budget. Parsed strictly; `--set key=value` overrides are applied before parsing.
#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "agent/ddpg.hpp"
#include "core/text.hpp"  // shortest_text, used with configs
#include "agent/tabular.hpp"
#include "experiments/run/recording.hpp"
#include "sim/env/grid_env.hpp"
#include "sim/env/robot_env.hpp"
#include "sim/gen/mix.hpp"

namespace rlnav::exp {

struct AgentConfig {
  std::string type;  // q_learning | sarsa | dyna_q | ddpg | td3
  agent::TabularConfig tabular;
  agent::DdpgConfig ddpg;
  bool is_tabular() const { return type == "q_learning" || type == "sarsa" || type == "dyna_q"; }
};

// The paper's a priori knowledge (docs/learners.md#the-improved-ddpg): each part a switch.
struct PriorConfig {
  bool filter_illegal = false;  // replace actions the static map says are illegal by the nearest legal one
  double filter_horizon_s = 0.4;  // physics: the predicted arc's length (docs/environments.md#the-physics-tier)
  double filter_lead_s = 0.0;     // physics: unmapped lidar points grow as if already moving this long
  double filter_delay_s = 0.0;    // physics: the actuation delay the filter predicts through
  bool filter_reverse = false;    // physics: replacements may reverse (forward-only action box)
  double filter_obstacle_speed = 0.11;  // physics, m/s: how fast unmapped lidar points may come (paper30's obstacle)
  int demonstrations = 0;       // planner (A*) episodes fed to the learner before training
};

struct TrainConfig {
  int episodes = 500;
  int eval_every = 1;       // greedy evaluation after every Nth training episode
  // eval.csv: every test_every episodes (0: never), test_episodes greedy episodes on a fixed test set.
  int test_every = 0;
  int test_episodes = 10;
  // End the run with the policy of the best test (success, then SPL; ties: the later): model
  // selection on the training-time test set, whose seeds are apart from rlnav eval's.
  bool keep_best = false;
  int stats_every = 100;    // train.csv: learner statistics every N updates
  int progress_every = 0;   // plain progress line every N episodes when stderr is not a terminal; 0: 10%
  int checkpoint_every = 25;  // full checkpoint every N episodes (and at the end, and on SIGINT/SIGTERM)
  // ... but not sooner than this after the last one: a tabular run does thousands of episodes a
  // second, and a checkpoint every 25 of them cost 8x the training. Changes no result.
  double checkpoint_interval_s = 10.0;
  // Exploring actors, each with its own env on its own thread, feeding one learner on a fixed
  // schedule (docs/run-folders.md#parallel-actors); 1 is the serial loop.
  int actors = 1;
};

// The most training worlds a run may name (a folder's worlds counted one by one): each is built,
// Bullet world and all, when the env is.
inline constexpr std::size_t kMaxWorlds = 10000;

struct RunConfig {
  std::string file;        // the config file as given
  std::vector<std::string> overrides;  // the --set overrides applied to it, as given
  YAML::Node node;         // after overrides, with paths made absolute
  std::string world;       // resolved world file
  // The world keys as the file wrote them (after overrides), before resolution: in a run
  // folder's config, relative to the folder (portable_path), which is how the run's checkpoints
  // name its worlds, so a folder moved with its project resumes without a config change.
  std::string world_text;
  std::vector<std::string> worlds_text;
  std::uint64_t seed = 0;
  AgentConfig agent;
  Tier tier = Tier::Grid;
  std::vector<std::string> worlds;  // physics: training worlds (default: world alone), folders expanded
  // physics: env.worlds: {generate: ...}, a world per episode in memory (worlds then empty); the
  // worlds take `world`'s robot, sensors and physics rates.
  std::optional<WorldMix> generate;
  GridRewardConfig reward;          // grid tier
  TabularState tabular_state = TabularState::CellPhase;
  RobotEnvConfig robot;             // physics tier
  PriorConfig prior;
  TrainConfig train;
  RecordConfig record;
};

// Applies one "dotted.key=value" override; the value is read as YAML (so 0.5, true, [1, 2] keep their type).
void apply_override(YAML::Node& root, const std::string& assignment);

RunConfig load_run_config(const std::string& file, const std::vector<std::string>& overrides = {});
// Every key the parser reads, defaults included, written from the structs (not from the user's
// YAML), so a run re-run or resumed later uses the values it started with even when a default
// changes. parse_run_config(to_yaml(c)) gives c back; doubles are written to round-trip exactly.
// as_written: the worlds as world_text and worlds_text name them (a run folder's config and
// checkpoints), else their resolved absolute paths.
YAML::Node to_yaml(const RunConfig& c, bool as_written = false);
// to_yaml as text (the config part of config.resolved.yaml and of checkpoints).
std::string canonical_yaml(const RunConfig& c, bool as_written = false);
// "key: old -> new" for every key that differs between two canonical configs.
std::vector<std::string> config_diff(const std::string& was, const std::string& now);
// Keys that change how a run is run but not its results (checkpoint and progress frequency).
bool is_operational_key(const std::string& key);
RunConfig parse_run_config(YAML::Node node, const std::string& file);

}  // namespace rlnav::exp
