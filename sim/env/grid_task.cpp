#include "sim/env/grid_task.hpp"

namespace rlnav {

double GridTask::potential(CellXY c) const { return -c_.shaping_scale * (*dist_)[world_->map.index(c)]; }

GridStepResult GridTask::step(CellXY from, CellXY to, bool legal, double moved, Outcome collision, int t) const {
  GridStepResult r;
  if (legal) r.reward += c_.step * moved;
  r.outcome = collision;
  if (collision != Outcome::None) {
    r.reward += c_.collision;
    r.terminated = true;
  } else if (to == world_->goal) {
    r.reward += c_.goal;
    r.outcome = Outcome::Goal;
    r.terminated = true;
  } else if (t >= world_->max_steps) {
    r.outcome = Outcome::TimeLimit;
    r.truncated = true;
  }
  if (c_.shaping) {
    // Terminal states keep their cell's potential rather than 0: the goal's is 0 anyway, and
    // since Phi <= 0 a crash far from the goal is not paid a bonus of -Phi(s). An optimal policy
    // that reaches the goal stays optimal (docs/learners.md#reward-shaping).
    r.reward += c_.shaping_gamma * potential(to) - potential(from);
  }
  return r;
}

}  // namespace rlnav
