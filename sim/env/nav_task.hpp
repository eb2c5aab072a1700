#pragma once
// The physics tier's navigation task (docs/environments.md#the-physics-tier): reward and
// termination apart from the plumbing, as dm_control separates Task from Physics.
#include <vector>

#include "core/rng.hpp"
#include "sim/env/env.hpp"
#include "sim/physics/obstacle_path.hpp"
#include "sim/plan/geodesic.hpp"
#include "sim/world/grid_map.hpp"
#include "sim/world/world.hpp"

namespace rlnav {

struct StartConfig {
  bool random = false;          // false: the world's start and goal; true: random pairs in free space
  double min_geodesic_m = 2.0;  // random pairs: at least this far apart along the route
  double clearance_m = 0.3;     // random pairs: start and goal this far from any wall
};

// Random start/goal pairs (env.starts: random): cells free on the planning map with
// clearance_m to any wall, at least min_geodesic_m apart along the route, the start clear of the
// moving obstacles where they begin.
class StartSampler {
 public:
  struct Disc {
    double x = 0, y = 0, radius = 0;
  };
  StartSampler() = default;
  // InputError naming the world when random pairs are asked for and fewer than two cells qualify.
  StartSampler(const World& world, const GridMap& plan, const std::vector<double>& clearance, StartConfig c);
  // A start (facing a random way) and a goal, drawn from rng; InputError after 1000 draws with none.
  void sample(Rng& rng, const std::vector<Disc>& obstacles, double keep_off, PlanarPose& start, CellXY& goal) const;
  std::size_t candidates() const { return candidates_.size(); }

 private:
  const World* world_ = nullptr;
  const GridMap* plan_ = nullptr;
  StartConfig c_;
  std::vector<int> candidates_;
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
