#pragma once
// The physics tier's navigation task (README, "The physics environment"): reward and
// termination apart from the plumbing, as dm_control separates Task from Physics.
#include <vector>

#include "sim/env/env.hpp"
#include "sim/physics/obstacle_path.hpp"
#include "sim/world/grid_map.hpp"

namespace rlnav {

// The map as the planner sees it: cells whose centre lies within `inflate_m` of a blocked cell
// are blocked too (a costmap's inflation by the robot's radius), so routes keep the robot off
// the walls. Where inflation would close the start or goal, the raw map is used.
GridMap inflate(const GridMap& map, double inflate_m);
// Distance (m) from each cell centre to the nearest blocked or unknown cell's edge, capped at cap_m.
std::vector<double> clearance_field(const GridMap& map, double cap_m);

// Geodesic distance to a goal cell in metres, continuous in the position: the least of
// (cell distance + straight line to that cell's centre) over the 3x3 cells around a point.
class GeodesicField {
 public:
  GeodesicField() = default;
  GeodesicField(const GridMap& plan, CellXY goal);
  double at(double x, double y) const;  // +inf where unreachable
  // The point `ahead_m` further along the route from (x, y): down the field cell by cell.
  void lookahead(double x, double y, double ahead_m, double& px, double& py) const;
  // The route from `start` to the goal as cell centres (start first); empty when unreachable.
  std::vector<CellXY> route(CellXY start) const;
  double cells_at(CellXY c) const { return dist_[static_cast<std::size_t>(map_->index(c))]; }
  const GridMap& map() const { return *map_; }
  CellXY goal() const { return goal_; }

 private:
  const GridMap* map_ = nullptr;
  CellXY goal_;
  std::vector<double> dist_;  // cells
};

struct NavTaskConfig {
  double goal = 10.0;        // on reaching goal_radius
  double collision = -10.0;  // on touching a wall or a moving obstacle
  double progress = 1.0;     // per metre of geodesic distance gained (lost: paid back)
  double time = -0.1;        // per simulated second
  double proximity = 0.0;    // per second, times (1 - d / proximity_m) while the lidar's nearest return d < proximity_m
  double proximity_m = 0.3;
  double heading = 0.0;      // per second, times the cosine between heading and the route direction
  // Potential-based shaping (Ng et al. 1999), the paper's a priori knowledge (b):
  // F = gamma * Phi(s') - Phi(s), Phi = shaping_scale * (D - geodesic distance (m)), D the
  // episode's reference length: Phi is 0 at the start, so standing still costs
  // (1 - gamma) * Phi(s) <= 0 instead of earning (1 - gamma) * scale * d as Phi = -scale * d would.
  bool shaping = false;
  double shaping_scale = 1.0;
  double shaping_gamma = 1.0;   // 1: Phi(s') - Phi(s), undiscounted, telescoping over each episode
};

// One step's reward terms, for logging and tests.
struct RewardTerms {
  double progress = 0, goal = 0, collision = 0, time = 0, proximity = 0, heading = 0, shaping = 0;
  double total() const { return progress + goal + collision + time + proximity + heading + shaping; }
};

class NavTask {
 public:
  explicit NavTask(NavTaskConfig c = {}) : c_(c) {}
  const NavTaskConfig& config() const { return c_; }
  // from/to: ground-truth poses before and after the step; route_dir: the route's direction at
  // `to` (rad); nearest_m: the lidar's nearest return.
  // reference_m: D above.
  RewardTerms reward(const GeodesicField& f, const PlanarPose& from, const PlanarPose& to, Outcome outcome, double dt,
                     double nearest_m, double route_dir, double reference_m) const;

 private:
  NavTaskConfig c_;
};

}  // namespace rlnav
