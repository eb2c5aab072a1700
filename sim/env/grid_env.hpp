#pragma once
// The grid tier: a Gymnasium-style environment over a World (README, "The grid tier").
// reset(seed) -> observation; step(action) -> observation, reward, terminated, truncated, typed info.
#include <memory>
#include <string>
#include <vector>

#include "core/rng.hpp"
#include "sim/env/obstacle_track.hpp"
#include "sim/world/world.hpp"

namespace rlnav {

// The Task's reward (documented defaults; all overridable from a run config).
struct GridRewardConfig {
  double goal = 10.0;        // on reaching the goal
  double collision = -10.0;  // wall, map edge, corner cut or dynamic obstacle
  double step = -0.1;        // per cell moved (diagonals cost sqrt(2) times more): return tracks path length
  bool shaping = false;      // potential-based shaping F = gamma * Phi(s') - Phi(s), Phi = -scale * geodesic distance (cells)
  double shaping_scale = 0.1;
  double shaping_gamma = 0.99;  // must equal the learner's discount for policy invariance (Ng et al. 1999)
};

// How the tabular state index is formed. cell_phase is Markov (the obstacle's motion phase is
// part of the state); cell alone is what the paper's tabular baselines appear to use, and is
// not Markov when obstacles move.
enum class TabularState { CellPhase, Cell };

enum class Collision { None = 0, Wall = 1, Obstacle = 2 };
const char* to_string(Collision c);

struct GridStepInfo {
  bool goal_reached = false;
  Collision collision = Collision::None;
  bool illegal_action = false;  // the move was into a wall, off the map or cutting a corner
  int steps = 0;                // steps so far in the episode
  double path_length = 0.0;     // cells travelled so far
};

struct GridObservation {
  int state = 0;                // tabular index: cell * num_phases + obstacle phase, or the cell alone
  std::vector<float> features;  // see GridEnv::feature_names()
};

struct GridStep {
  GridObservation obs;
  double reward = 0.0;
  bool terminated = false;
  bool truncated = false;
  GridStepInfo info;
};

class GridEnv {
 public:
  GridEnv(std::shared_ptr<const World> world, GridRewardConfig reward = {},
          TabularState tabular = TabularState::CellPhase);

  GridObservation reset(std::uint64_t seed);
  GridStep step(int move);
  // Moves the robot to a free cell without stepping time (tests, policy maps).
  GridObservation place(CellXY cell);
  // Continuous action a in [-1, 1]^2: the move nearest in angle (see move_from_direction).
  GridStep step_continuous(float ax, float ay);

  int num_states() const;
  int num_actions() const { return 8; }
  int feature_dim() const { return static_cast<int>(feature_names().size()); }
  static const std::vector<std::string>& feature_names();

  const World& world() const { return *world_; }
  const GridRewardConfig& reward_config() const { return reward_; }
  CellXY robot() const { return robot_; }
  CellXY obstacle(int i) const { return schedule_.cell(i, schedule_.phase(t_)); }
  const std::vector<double>& distance_to_goal() const { return dist_; }
  bool legal(int move) const;           // on the static map, from the robot's cell
  int steps() const { return t_; }
  bool done() const { return done_; }
  const ObstacleSchedule& schedule() const { return schedule_; }

 private:
  GridObservation observe() const;
  double potential(CellXY c) const;

  std::shared_ptr<const World> world_;
  GridRewardConfig reward_;
  TabularState tabular_;
  ObstacleSchedule schedule_;
  std::vector<double> dist_;
  Rng rng_;
  CellXY robot_;
  int t_ = 0;
  double path_length_ = 0.0;
  bool done_ = true;
};

}  // namespace rlnav
