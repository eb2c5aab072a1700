#pragma once
// Pure pursuit along a route (Coulter, "Implementation of the Pure Pursuit Path Tracking
// Algorithm", CMU-RI-TR-92-01): steer on the arc through the route point a lookahead ahead,
// turning in place first when that point lies far off the heading (docs/planners.md).
#include <cstddef>
#include <vector>

#include "sim/physics/diff_drive.hpp"
#include "sim/physics/obstacle_path.hpp"

namespace rlnav {

struct PursuitConfig {
  double lookahead_m = 0.35;    // about two Burger lengths: smooth at 0.2 m/s
  double turn_in_place = 0.7;   // rad: farther off the heading, the robot turns in place
  double turn_gain = 3.0;       // rad/s per rad while turning in place
  std::size_t search = 12;      // route points ahead searched for the nearest (the route never folds back within them)
};

// The route point to head for: route_i advanced to the nearest of the next `search` points, then
// the first point from there at least lookahead_m from the pose (else the last).
PlanarPose route_target(const PlanarPose& pose, const std::vector<PlanarPose>& route, std::size_t& route_i,
                        std::size_t search, double lookahead_m);

// The command (v, omega) before the drive's limits, from `pose` along `route` (metres, start to
// goal, not empty); `route_i` is the nearest point so far, advanced here.
void pure_pursuit(const PlanarPose& pose, const std::vector<PlanarPose>& route, std::size_t& route_i,
                  const DiffDriveLimits& lim, const PursuitConfig& c, double& v, double& omega);

}  // namespace rlnav
