#pragma once
// Whether a physics-tier world can be solved at all by a robot (docs/environments.md#feasibility):
// its body through the map's narrowest passage on the route, and the route within the time limit
// at the robot's top speed. `rlnav check` prints it; training and evaluation refuse a world that
// can never succeed, as they do an unreachable goal.
#include <string>
#include <vector>

#include "sim/physics/diff_drive.hpp"
#include "sim/robot/robot_model.hpp"
#include "sim/world/world.hpp"

namespace rlnav {

struct Feasibility {
  double half_width_m = 0;    // half the footprint box's width across the direction of travel
  double radius_m = 0;        // the footprint circle's radius
  bool body_passes = false;   // a route exists for the body's width (each cell's centre half a cell generous)
  bool circle_passes = false; // ... and for the footprint circle
  double route_m = 0;         // the route's length for the body (inf when it does not pass)
  double top_speed = 0;       // m/s: the drive's box cut by the wheels' servo speed
  double time_needed_s = 0;   // route_m / top_speed
  double time_limit_s = 0;    // the world's physics episode limit
  // The reasons a run can never succeed (empty: it can), and the warnings that it may not.
  std::vector<std::string> impossible, warnings;
};

// The fraction of the time limit a route at top speed may take before `check` warns.
inline constexpr double kTightTimeFraction = 0.6;

Feasibility physics_feasibility(const World& w, const RobotModel& robot, const DiffDriveLimits& limits);

}  // namespace rlnav
