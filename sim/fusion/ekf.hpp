#pragma once
// Pose estimation in the odom frame (REP-105): wheel odometry from encoder ticks, and an extended
// Kalman filter on [x, y, yaw, v, omega] that fuses the encoders' (v, omega) with the gyro's
// yaw rate. Pure Eigen; the inputs are plain numbers so the filter is tested without physics.
#include <Eigen/Core>
#include <cstdint>

#include "sim/physics/obstacle_path.hpp"

namespace rlnav {

// Dead reckoning from tick counts (midpoint integration of each interval's twist).
class WheelOdometry {
 public:
  WheelOdometry(double wheel_radius, double wheel_separation, int ticks_per_rev);
  void reset(PlanarPose start, std::int64_t left_ticks = 0, std::int64_t right_ticks = 0);
  // Twist over the interval since the last update, and the integrated pose.
  void update(std::int64_t left_ticks, std::int64_t right_ticks, double dt);
  const PlanarPose& pose() const { return pose_; }
  double v() const { return v_; }
  double omega() const { return omega_; }

 private:
  double r_, sep_, rad_per_tick_;
  std::int64_t l_ = 0, rt_ = 0;
  PlanarPose pose_;
  double v_ = 0, omega_ = 0;
};

struct EkfNoise {
  double enc_v_sigma = 0.002;       // m/s: encoder v over one control step
  double enc_v_rel = 0.01;          // fraction of |v| (wheel slip)
  double enc_omega_sigma = 0.02;    // rad/s
  double enc_omega_rel = 0.05;      // fraction of |v| / separation + |omega| (slip, caster drag)
  double gyro_sigma = 2e-4;         // rad/s
  double accel_process = 2.0;       // m/s^2: how fast v may change between steps
  double alpha_process = 10.0;      // rad/s^2
};

class PoseEkf {
 public:
  explicit PoseEkf(EkfNoise n = {});
  void reset(PlanarPose start);
  // One control step of length dt: the encoders' mean (v, omega) over it and the gyro's yaw rate.
  void step(double dt, double enc_v, double enc_omega, double gyro_omega);
  // Error the pose may have gathered that the twist's noise does not model (odometry's drift
  // between map fixes): added to the pose's covariance.
  void add_pose_noise(const Eigen::Matrix3d& Q);
  // A measurement of the pose (a map fix) with covariance R; refused (false) when its innovation's
  // squared Mahalanobis distance exceeds gate_chi2.
  bool correct_pose(const PlanarPose& z, const Eigen::Matrix3d& R, double gate_chi2);
  PlanarPose pose() const { return {x_[0], x_[1], x_[2]}; }
  double v() const { return x_[3]; }
  double omega() const { return x_[4]; }
  const Eigen::Matrix<double, 5, 5>& covariance() const { return P_; }

 private:
  EkfNoise n_;
  Eigen::Matrix<double, 5, 1> x_;
  Eigen::Matrix<double, 5, 5> P_;
};

}  // namespace rlnav
