#pragma once
// The agent's state vector on the physics tier (docs/simulation.md#state-vector): named elements, each
// normalised to about [-1, 1], built from the sensors and the pose estimate.
#include <string>
#include <vector>

#include "sim/physics/obstacle_path.hpp"
#include "sim/sensors/raycast.hpp"
#include "sim/sensors/sensors.hpp"

namespace rlnav {

struct StateVectorConfig {
  int lidar_sectors = 24;  // minimum range per sector / range_max
  bool lidar = true;
  bool ultrasonic = true;  // per sonar: min(sonar, lidar beams in its cone) / sonar range_max
  bool goal = true;        // distance / goal_scale, bearing as sin and cos, in the robot frame
  bool velocity = true;    // v / v_max, omega / omega_max (estimated)
  bool prev_action = true; // the last command, normalised the same way
  double goal_scale = 10.0;  // metres that map to 1
  // Sectors outside the lidar's field of view (a 270-degree lidar leaves the back blind): false,
  // they read 1 (far); true, rays cast on the known map from the pose estimate fill them, so the
  // walls behind read as they would with a 360-degree lidar (the moving obstacles do not).
  bool blind_from_map = false;
};

struct StateInputs {
  const LaserScan* scan = nullptr;
  double scan_yaw = 0;           // rad: added to every beam's angle (the mount's estimated yaw error)
  const std::vector<RangeReading>* sonar = nullptr;
  PlanarPose pose;               // estimated, odom = world frame at reset
  double goal_x = 0, goal_y = 0;
  double v = 0, omega = 0;       // estimated
  double prev_v = 0, prev_omega = 0;
  double v_max = 0.22, omega_max = 2.84;
  // With StateVectorConfig::blind_from_map: the map's rays and the lidar's origin in the base frame.
  const Raycaster2D* map_rays = nullptr;
  double lidar_x = 0, lidar_y = 0;
};

// Element names, in order; they are CSV headers (lidar_s00 .. , us_<frame>, goal_dist, ...).
std::vector<std::string> state_names(const StateVectorConfig& c, const std::vector<std::string>& sonar_frames);
void build_state(const StateVectorConfig& c, const StateInputs& in, std::vector<double>& out);

}  // namespace rlnav
