#pragma once
// Grid-tier motion of the dynamic obstacles: each follows the 8-connected cell path through its
// waypoints at speed_ratio cells per step. The motion is eventually periodic, so the time step
// folds into a finite phase that makes the tabular state Markov.
#include <vector>

#include "sim/world/world.hpp"

namespace rlnav {

class ObstacleSchedule {
 public:
  ObstacleSchedule() = default;
  // speed_ratio is quantised to 1/1000 cell per step so the period is exact.
  explicit ObstacleSchedule(const std::vector<DynamicObstacleSpec>& obstacles);

  int num_obstacles() const { return static_cast<int>(paths_.size()); }
  // Phase after `t` steps: t while in the transient, then transient + (t - transient) % period.
  int phase(long long t) const;
  int num_phases() const { return transient_ + period_; }
  CellXY cell(int obstacle, int phase) const { return table_[static_cast<std::size_t>(phase) * paths_.size() + obstacle]; }
  int period() const { return period_; }
  int transient() const { return transient_; }

 private:
  std::vector<std::vector<CellXY>> paths_;
  std::vector<CellXY> table_;  // phase-major
  int transient_ = 0;
  int period_ = 1;
};

}  // namespace rlnav
