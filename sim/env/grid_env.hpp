#pragma once
// The grid tier: a Gymnasium-style environment over a World (docs/environments.md#the-grid-tier).
// reset(seed) -> observation; step(action) -> observation, reward, terminated, truncated, typed info.
#include <memory>
#include <string>
#include <vector>

#include "core/rng.hpp"
#include "sim/env/env.hpp"
#include "sim/env/grid_task.hpp"
#include "sim/env/obstacle_track.hpp"
#include "sim/plan/astar.hpp"
#include "sim/world/world.hpp"

namespace rlnav {

// How the tabular state index is formed. cell_phase is Markov (the obstacle's motion phase is
// part of the state); cell alone is what the paper's tabular baselines appear to use, and is
// not Markov when obstacles move.
enum class TabularState { CellPhase, Cell };

// Actions: the 8 moves (index, numbered CCW from +x), or a direction a in [-1, 1]^2 mapped to the
// move nearest in angle. Observation: the feature vector (feature_names()) and the tabular state.
class GridEnv final : public Env {
 public:
  GridEnv(std::shared_ptr<const World> world, GridRewardConfig reward = {},
          TabularState tabular = TabularState::CellPhase);

  const EnvSpec& spec() const override { return spec_; }
  TimeStep reset(std::uint64_t seed) override;
  TimeStep step(const EnvAction& a) override;
  TimeStep step(int move);
  // Continuous action a in [-1, 1]^2: the move nearest in angle (see move_from_direction).
  TimeStep step_continuous(float ax, float ay);
  // A priori knowledge: an illegal move is replaced by the legal move nearest in angle (ties
  // counter-clockwise); info.illegal and info.filtered say what happened.
  void set_filter(bool on) { filter_ = on; }
  // The static A* path from the start while the robot is on it, else down the distance field.
  bool expert_action(EnvAction& out) override;
  // Cell centres; the robot's yaw is the heading of its last move (the world's start yaw first).
  void scene(SceneState& out) const override;
  double reference_length_m() const override { return opt_path_.length * world_->map.resolution; }
  double reference_time_s() const override {
    return opt_path_.cells.empty() ? 0.0 : static_cast<double>(opt_path_.cells.size() - 1) * world_->control_dt;
  }
  bool done() const override { return done_; }
  const World& world() const { return *world_; }
  const SceneInfo& scene_info() const override { return info_; }
  // Moves the robot to a free cell without stepping time (tests, policy maps).
  TimeStep place(CellXY cell);

  long long num_states() const;
  int num_actions() const { return 8; }
  int feature_dim() const { return static_cast<int>(feature_names().size()); }
  static const std::vector<std::string>& feature_names();

  const GridRewardConfig& reward_config() const { return task_.config(); }
  CellXY robot() const { return robot_; }
  CellXY obstacle(int i) const { return schedule_.cell(i, schedule_.phase(t_)); }
  const std::vector<double>& distance_to_goal() const { return dist_; }
  const GridPath& optimal_path() const { return opt_path_; }
  bool legal(int move) const;           // on the static map, from the robot's cell
  // The legal move nearest in angle to `move` (ties counter-clockwise); -1 when boxed in.
  int nearest_legal(int move) const;
  int steps() const { return t_; }
  double path_length_cells() const { return path_length_; }
  const ObstacleSchedule& schedule() const { return schedule_; }

 private:
  TimeStep observe();

  std::shared_ptr<const World> world_;
  SceneInfo info_;
  GridTask task_;
  TabularState tabular_;
  ObstacleSchedule schedule_;
  std::vector<double> dist_;
  GridPath opt_path_;
  EnvSpec spec_;
  Rng rng_;
  CellXY robot_;
  int t_ = 0;
  int last_move_ = -1;
  double path_length_ = 0.0;
  bool done_ = true;
  bool filter_ = false;
  std::vector<float> features_;
  int state_ = 0;
};

}  // namespace rlnav
