#pragma once
// The grid tier's task (docs/environments.md#the-grid-tier): reward and termination apart from
// the moves and observations, as NavTask is for the physics tier.
#include <vector>

#include "sim/env/env.hpp"
#include "sim/world/world.hpp"

namespace rlnav {

// The task's reward (documented defaults; all overridable from a run config).
struct GridRewardConfig {
  double goal = 10.0;        // on reaching the goal
  double collision = -10.0;  // wall, map edge, corner cut or dynamic obstacle
  double step = -0.1;        // per cell moved (diagonals cost sqrt(2) times more): return tracks path length
  bool shaping = false;      // potential-based shaping F = gamma * Phi(s') - Phi(s), Phi = -scale * geodesic distance (cells)
  double shaping_scale = 0.1;
  double shaping_gamma = 0.99;  // must equal the learner's discount for policy invariance (Ng et al. 1999)
};

struct GridStepResult {
  double reward = 0;
  Outcome outcome = Outcome::None;
  bool terminated = false, truncated = false;
};

class GridTask {
 public:
  // dist: the static map's distance field to the goal (cells), for the shaping potential.
  GridTask(GridRewardConfig c, const World& world, const std::vector<double>& dist) : c_(c), world_(&world), dist_(&dist) {}
  const GridRewardConfig& config() const { return c_; }
  // One move from `from` to `to` at step t (counted after the move): `moved` cells when the move
  // was legal, `collision` Wall (the robot stayed) or Obstacle when it hit one.
  GridStepResult step(CellXY from, CellXY to, bool legal, double moved, Outcome collision, int t) const;
  // Phi = -scale * geodesic distance (cells).
  double potential(CellXY c) const;

 private:
  GridRewardConfig c_;
  const World* world_;
  const std::vector<double>* dist_;
};

}  // namespace rlnav
