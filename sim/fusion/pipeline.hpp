#pragma once
// Sensors to state vector for one control step: wheel odometry, the EKF, then the named state.
#include <memory>
#include <string>
#include <vector>

#include "sim/fusion/ekf.hpp"
#include "sim/fusion/mount_yaw.hpp"
#include "sim/fusion/scan_match.hpp"
#include "sim/fusion/state_vector.hpp"
#include "sim/sensors/sensors.hpp"

namespace rlnav {

// The goal is the task's: the world's goal until set_goal says otherwise.
class Perception {
 public:
  // loc.map: each step's scan is matched to the world's map and corrects the EKF's pose.
  Perception(const SensorSuite& sensors, const PhysicsSim& sim, StateVectorConfig sc = {}, LocalizationConfig loc = {});
  // After SensorSuite::reset: the odom frame is the world frame at the start pose; the state
  // is built from the readings at rest (no filter step).
  void reset(PlanarPose start);
  // The same, with the odometry believing wheels radius_scale x and separation_scale x the
  // robot's (a miscalibrated robot, env.randomize); 1, 1 is reset(start).
  void reset(PlanarPose start, double radius_scale, double separation_scale);
  void set_goal(double x, double y) { goal_x_ = x, goal_y_ = y; }
  // After SensorSuite::sense for a control step: one odometry and EKF step, then the state;
  // prev_v/prev_omega is the command just applied.
  // dt: the step's duration as the robot's clock measured it (0: the world's control period).
  void update(double prev_v, double prev_omega, double dt = 0);
  const std::vector<double>& state() const { return state_; }
  const std::vector<std::string>& names() const { return names_; }
  const PoseEkf& ekf() const { return ekf_; }
  const WheelOdometry& odometry() const { return odom_; }
  // Map fixes the EKF took since the last reset, and those it refused (localization on the map).
  int fixes() const { return fixes_; }
  int fixes_refused() const { return refused_; }
  // rad: the lidar mount's yaw error as calibrated so far from the map fixes (MountYawCalibrator;
  // 0 without localization on the map), to add to every beam's angle.
  double lidar_yaw_correction() const { return calib_.estimate(); }

 private:
  const SensorSuite& sensors_;
  const PhysicsSim& sim_;
  StateVectorConfig sc_;
  WheelOdometry odom_;
  PoseEkf ekf_;
  std::unique_ptr<ScanMatcher> matcher_;
  int fixes_ = 0, refused_ = 0;
  MountYawCalibrator calib_;
  std::vector<std::string> names_;
  std::vector<double> state_;
  double goal_x_ = 0, goal_y_ = 0;
  double lidar_x_ = 0, lidar_y_ = 0;  // the lidar's origin in the base frame (blind sectors from the map)

  void build(double prev_v, double prev_omega);
};

EkfNoise ekf_noise_for(const SensorConfig& c, const PhysicsSim& sim);

}  // namespace rlnav
