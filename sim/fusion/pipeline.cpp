#include "sim/fusion/pipeline.hpp"

#include <cmath>
#include <limits>
#include <numbers>

#include "core/error.hpp"

namespace rlnav {

EkfNoise ekf_noise_for(const SensorConfig& c, const PhysicsSim& sim) {
  EkfNoise n;
  const double r = sim.robot().wheels->radius, dt = sim.world().control_dt;
  // Tick quantisation: uniform over one tick per wheel, sigma = tick / sqrt(12), per interval.
  const double q = r * 2 * std::numbers::pi / c.encoders.ticks_per_rev / std::sqrt(12.0) / dt;
  const double slip = c.noise ? c.encoders.slip_sigma : 0.0;
  n.enc_v_sigma = q + 1e-4;
  n.enc_v_rel = slip + 0.005;  // physics: 0.1-1% slip even with noise off
  n.enc_omega_sigma = 2 * q / sim.robot().wheels->separation + 1e-3;
  n.enc_omega_rel = slip + 0.02;
  // The mean of the step's samples: sigma / sqrt(samples per step).
  const double per_step = c.imu.rate_hz > 0 ? c.imu.rate_hz * dt : sim.world().substeps;
  n.gyro_sigma = c.noise ? std::max(c.imu.gyro_sigma / std::sqrt(per_step), 1e-6) : 1e-6;
  return n;
}

Perception::Perception(const SensorSuite& sensors, const PhysicsSim& sim, StateVectorConfig sc, LocalizationConfig loc)
    : sensors_(sensors),
      sim_(sim),
      sc_(sc),
      odom_(sim.robot().wheels->radius, sim.robot().wheels->separation, sensors.config().encoders.ticks_per_rev),
      ekf_(ekf_noise_for(sensors.config(), sim)) {
  std::vector<std::string> frames;
  for (const auto& s : sensors.ultrasonic()) frames.push_back(s.frame);
  names_ = state_names(sc_, frames);
  if (sc_.blind_from_map) {
    const Eigen::Vector3d lidar = sim.robot().X_RL.at(sensors.config().lidar.frame).translation();
    lidar_x_ = lidar.x();
    lidar_y_ = lidar.y();
  }
  const World& w = sim.world();
  if (loc.map) {
    matcher_ = std::make_unique<ScanMatcher>(w.map, loc, planar_from_3d(sim.robot().X_RL.at(sensors.config().lidar.frame)));
  }
  set_goal(w.map.center_x(w.goal.x), w.map.center_y(w.goal.y));
  reset(sim.pose());
}

void Perception::reset(PlanarPose start, double radius_scale, double separation_scale) {
  RLNAV_CHECK(radius_scale > 0 && separation_scale > 0);
  const DriveWheels& g = *sim_.robot().wheels;
  odom_ = WheelOdometry(g.radius * radius_scale, g.separation * separation_scale, sensors_.config().encoders.ticks_per_rev);
  reset(start);
}

void Perception::reset(PlanarPose start) {
  odom_.reset(start, sensors_.encoders().left, sensors_.encoders().right);
  ekf_.reset(start);
  fixes_ = refused_ = 0;
  calib_.reset();
  build(0, 0);
}

void Perception::update(double prev_v, double prev_omega, double dt) {
  if (dt <= 0) dt = sim_.world().control_dt;
  odom_.update(sensors_.encoders().left, sensors_.encoders().right, dt);
  ekf_.step(dt, odom_.v(), odom_.omega(), sensors_.imu_mean().angular_velocity.z());
  if (matcher_) {
    const LocalizationConfig& c = matcher_->config();
    const double ds = std::abs(odom_.v()) * dt, dth = std::abs(odom_.omega()) * dt;
    const double sp = c.drift_per_m * ds, sy = c.drift_per_rad * dth + c.yaw_drift_rad_s * dt;
    ekf_.add_pose_noise(Eigen::Vector3d(sp * sp, sp * sp, sy * sy).asDiagonal());
    const PlanarPose pred = ekf_.pose();
    const PoseFix f = matcher_->match(sensors_.lidar(), pred, calib_.estimate());
    // No Mahalanobis gate: a lidar mounted a few degrees off makes every fix disagree with the
    // odometry by more than the fix's own sigma, for the whole episode. A fix that moved the pose
    // this far from the prediction is a wrong match.
    bool taken = false;
    if (f.valid) {
      const bool near = std::hypot(f.pose.x - pred.x, f.pose.y - pred.y) <= 0.15 &&
                        std::abs(std::remainder(f.pose.yaw - pred.yaw, 2 * std::numbers::pi)) <= 0.15;
      taken = near && ekf_.correct_pose(f.pose, f.cov, std::numeric_limits<double>::infinity());
      ++(taken ? fixes_ : refused_);
    }
    if (c.calibrate_mount_yaw) calib_.step(odom_.v() * dt, odom_.omega() * dt, dt, taken ? &f.pose : nullptr);
  }
  build(prev_v, prev_omega);
}

void Perception::build(double prev_v, double prev_omega) {
  StateInputs in;
  in.scan = &sensors_.lidar();
  in.scan_yaw = calib_.estimate();
  in.sonar = &sensors_.ultrasonic();
  in.pose = ekf_.pose();
  in.goal_x = goal_x_;
  in.goal_y = goal_y_;
  in.v = ekf_.v();
  in.omega = ekf_.omega();
  in.prev_v = prev_v;
  in.prev_omega = prev_omega;
  in.v_max = sim_.options().limits.v_max;
  in.omega_max = sim_.options().limits.omega_max;
  if (sc_.blind_from_map) {
    in.map_rays = &sensors_.raycaster();
    in.lidar_x = lidar_x_;
    in.lidar_y = lidar_y_;
  }
  build_state(sc_, in, state_);
  RLNAV_CHECK(state_.size() == names_.size());
}

}  // namespace rlnav
