#pragma once
// The dynamic window approach (Fox, Burgard and Thrun, "The Dynamic Window Approach to Collision
// Avoidance", IEEE RAM 1997), following a global route as ROS's dwa_local_planner follows its A*
// plan (docs/planners.md#dwa): velocities reachable within one control step under the drive's
// acceleration limits, each rolled out as a circular arc over a horizon, arcs along which the
// footprint's rectangle would touch a lidar return dropped, the rest scored by heading to the
// route, progress, clearance and speed.
#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "sim/physics/diff_drive.hpp"
#include "sim/physics/obstacle_path.hpp"

namespace rlnav {

struct DwaConfig {
  double horizon_s = 1.7;       // ROS dwa_local_planner's sim_time
  double step_s = 0.1;          // rollout resolution
  int v_samples = 7;            // across the window (ROS: vx_samples 6 .. 20)
  int omega_samples = 21;       // (ROS: vth_samples 20)
  double lookahead_m = 0.4;     // the route point headed for (farther ones cut corners into walls)
  double heading_weight = 1.0;  // Fox et al.'s alpha, beta, gamma
  double clearance_weight = 0.3;
  double speed_weight = 0.3;
  double progress_weight = 1.0;  // towards that point over the horizon (ROS's goal_distance_bias)
  double path_weight = 1.0;      // the arc's end near the route (ROS's path_distance_bias)
  double path_cap_m = 0.5;       // farther off the route scores no worse
  double clearance_cap_m = 0.5;  // clearance beyond this scores no better
  double margin_m = 0.03;        // an arc is dropped when the footprint comes closer than this to a return,
  double graze_m = 0.01;         // or, already closer, when it comes this much closer still
  double point_range_m = 2.0;    // returns farther than this are ignored
  std::size_t search = 40;       // route points ahead searched for the nearest
};

struct DwaCommand {
  double v = 0, omega = 0;
  bool found = true;  // false: every arc touches a return; braking and turning in place instead
  double score = 0;
};

// The robot's horizontal bounding rectangle in its base frame (footprint_box), and the lidar's
// blind disc: returns nearer the lidar than its range_min are not reported, so an arc must keep
// every return outside that disc too, or the wall it saw would vanish as it drove on.
struct FootprintBox {
  double x_min = -0.1, x_max = 0.1, y_min = -0.1, y_max = 0.1;
  double lidar_x = 0, lidar_y = 0, lidar_blind_m = 0;
};

class Dwa {
 public:
  // control_dt: the window's reach.
  Dwa(DwaConfig c, DiffDriveLimits lim, FootprintBox box, double control_dt);
  const DwaConfig& config() const { return c_; }
  // A new episode: at rest, at the route's start.
  void reset();
  // From the pose estimate, the obstacle points in the robot frame and the route (metres, start
  // to goal, not empty). The window is centred on the last command (the drive tracks it under
  // the same limits), so successive commands never step more than a_max and alpha_max allow.
  DwaCommand command(const PlanarPose& pose, const std::vector<Eigen::Vector2d>& points, const std::vector<PlanarPose>& route);
  double v() const { return v_; }
  double omega() const { return omega_; }

 private:
  DwaConfig c_;
  DiffDriveLimits lim_;
  FootprintBox box_;
  double dt_;
  double v_ = 0, omega_ = 0;
  std::size_t route_i_ = 0;
  std::vector<Eigen::Vector2d> near_;  // this step's returns within reach
  std::vector<Eigen::Vector2d> path_;  // the route ahead in the robot frame
};

}  // namespace rlnav
