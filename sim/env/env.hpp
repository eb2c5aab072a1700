#pragma once
// The one environment interface of both tiers (docs/environments.md): Gymnasium semantics on
// plain data. sim/ never sees agent/ and agent/ never sees sim/; experiments/ joins them.
//
// Seeding: reset(episode_seed) re-seeds every stream of the episode (start pair, sensor noise)
// from that one number, where Gymnasium seeds once and carries state between episodes. A run
// derives episode seeds from (run seed, episode), so an episode can be replayed alone and a run
// resumed between episodes without saving any env state.
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "sim/physics/obstacle_path.hpp"

namespace rlnav {

struct World;
struct LidarConfig;
struct RobotModel;

// The two tiers: cells and moves, or the Bullet robot through its sensors.
enum class Tier : std::uint8_t { Grid, Physics };
const char* to_string(Tier t);  // "grid", "physics"
// false when `s` names no tier.
bool parse_tier(const std::string& s, Tier& out);

// How an episode ended, one spelling everywhere (CSV, JSON, recordings, reports).
enum class Outcome : std::uint8_t { None, Goal, Wall, Obstacle, TimeLimit, Diverged };
const char* to_string(Outcome o);  // "none", "goal", "wall", "obstacle", "time_limit", "diverged"
bool is_collision(Outcome o);       // wall or obstacle

// A box of named float elements; names are CSV and recording headers.
struct Box {
  std::vector<std::string> names;
  std::vector<float> low, high;
  int size() const { return static_cast<int>(names.size()); }
  bool contains(const std::vector<float>& v) const;
};

struct EnvSpec {
  Tier tier = Tier::Grid;
  Box observation, action;
  long long num_states = 0;  // tabular state count; 0 when the env has none (cells x phases can be large)
  int num_actions = 0;     // discrete action count; 0 when the env has none
  double control_dt = 0;   // seconds of the world per step
};

// An action: a discrete index (tabular learners) or a vector in the action box (continuous).
// Envs with both accept either; index >= 0 wins.
struct EnvAction {
  int index = -1;
  std::vector<float> value;
};

struct StepInfo {
  Outcome outcome = Outcome::None;  // set on the step that ends the episode
  bool illegal = false;             // the proposed action was illegal on the known map (grid) / predicted to collide (physics)
  bool filtered = false;            // the a priori filter replaced it
  int steps = 0;                    // steps so far
  double path_m = 0;                // metres driven so far
  double time_s = 0;                // simulated seconds so far
  std::vector<float> executed;      // the action executed (after the filter): grid {move}, physics {v, omega}
};

// What reset and step return. obs is owned by the env and valid until its next call.
struct TimeStep {
  const std::vector<float>* obs = nullptr;
  int state = -1;  // tabular index, -1 when none
  double reward = 0;
  bool terminated = false, truncated = false;
  StepInfo info;
};

// What a recording keeps of the current moment.
struct SceneState {
  PlanarPose robot;
  std::vector<PlanarPose> obstacles;
};

// What a recording needs to know of the current episode's world (docs/environments.md#scene-info):
// a multi-world env changes it at each reset.
struct SceneInfo {
  std::shared_ptr<const World> world;
  std::shared_ptr<const RobotModel> robot;  // the physics robot; none on the grid
  const LidarConfig* lidar = nullptr;  // the world's lidar on the physics tier; none on the grid
  Eigen::Isometry3d lidar_mount = Eigen::Isometry3d::Identity();  // the lidar in the robot frame
};

class Env {
 public:
  virtual ~Env() = default;
  virtual const EnvSpec& spec() const = 0;
  virtual TimeStep reset(std::uint64_t episode_seed) = 0;
  // Stepping a finished episode (or before the first reset) is a logic error (RLNAV_CHECK).
  virtual TimeStep step(const EnvAction& a) = 0;
  // An expert's action for the current state (demonstrations); false when it has none.
  virtual bool expert_action(EnvAction& out) = 0;
  virtual void scene(SceneState& out) const = 0;
  // The shortest path a perfect driver could take from this episode's start to its goal, metres:
  // the reference of SPL and the path ratio (docs/metrics.md#spl). The grid: the 8-connected optimum
  // it moves on; the physics tier: a point's shortest path through the free cells to the goal disk.
  virtual double reference_length_m() const = 0;
  // That path at the robot's top speed, seconds: the reference of the time ratio (docs/metrics.md).
  // The grid: one move per control step; the physics tier: reference_length_m() / v_max.
  virtual double reference_time_s() const = 0;
  virtual bool done() const = 0;
  // The current episode's world (before the first reset: the first world's).
  virtual const SceneInfo& scene_info() const = 0;
};

}  // namespace rlnav
