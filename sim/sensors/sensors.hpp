#pragma once
// The robot's senses (docs/simulation.md#sensors): 2D lidar, IMU, ultrasonic rangers and wheel encoders,
// mounted at URDF frames, each with configurable noise drawn from its own seeded stream.
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "core/rng.hpp"
#include "sim/physics/physics_sim.hpp"
#include "sim/sensors/raycast.hpp"

namespace rlnav {

struct LidarConfig {
  // ROBOTIS LDS-01 (HLS-LFCD2): 360 beams, 360 degrees, 0.12-3.5 m.
  std::string frame = "base_scan";
  int beams = 360;
  double angle_min = 0.0;                    // rad, CCW from the sensor's +x
  double fov = 2 * std::numbers::pi;         // rad; increment = fov / beams
  double range_min = 0.12, range_max = 3.5;  // m
  bool no_return_zero = false;               // false: +inf (REP-117); true: 0 as the LDS driver
  double sigma = 0.01;                       // m, Gaussian range noise
  double sigma_proportional = 0.0;           // fraction of the range
  double bias = 0.0;                         // m
  double dropout = 0.0;                      // probability a beam returns nothing
  double angular_jitter = 0.0;               // rad, Gaussian on each beam's direction
};

struct ImuConfig {
  // Noise as in the Burger's Gazebo model (turtlebot3_description, turtlebot3_burger.gazebo.xacro).
  std::string frame = "imu_link";
  double rate_hz = 0;            // 0: every physics step; else must divide the physics rate
  double gyro_sigma = 2e-4;      // rad/s per sample
  double accel_sigma = 1.7e-2;   // m/s^2 per sample
  double gyro_bias_walk = 8e-7;  // rad/s per sqrt(s)
  double accel_bias_walk = 1e-3; // m/s^2 per sqrt(s)
};

struct UltrasonicConfig {
  // HC-SR04 (datasheet: 2 cm - 4 m, 15 degree measuring angle, 3 mm resolution).
  std::vector<std::string> frames{"sonar_front", "sonar_front_left", "sonar_front_right"};
  double range_min = 0.02, range_max = 4.0;
  double fov = 15.0 * std::numbers::pi / 180;  // full cone angle
  int rays = 5;                                 // across the cone, in the horizontal plane
  double sigma = 0.003;                         // m
};

struct EncoderConfig {
  int ticks_per_rev = 4096;  // XL430-W250 position resolution
  double slip_sigma = 0.01;  // relative error of each wheel-angle increment
};

struct SensorConfig {
  bool noise = true;  // false: every sensor exact (quantisation of encoders stays)
  LidarConfig lidar;
  ImuConfig imu;
  UltrasonicConfig ultrasonic;
  EncoderConfig encoders;
  std::string imu_rate_where = "sensors.imu.rate_hz";  // "file:line: key ..." for messages
};

// The world file's optional `sensors:` section (strict keys; InputError with file:line).
SensorConfig load_sensor_config(const std::string& world_file);

struct LaserScan {  // sensor_msgs/LaserScan
  double angle_min = 0, angle_max = 0, angle_increment = 0, range_min = 0, range_max = 0;
  std::vector<double> ranges;
  double x = 0, y = 0, z = 0, yaw = 0;  // the sensor's world pose (origin)
};

struct ImuReading {  // sensor_msgs/Imu, in the IMU frame
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();
  Eigen::Vector3d linear_acceleration = Eigen::Vector3d::Zero();  // specific force: +g up at rest
};

struct RangeReading {  // sensor_msgs/Range, ULTRASOUND
  std::string frame;
  double field_of_view = 0, min_range = 0, max_range = 0;
  double range = std::numeric_limits<double>::infinity();  // +inf: nothing in the cone
  double yaw_in_base = 0;                                   // mounting direction in the robot frame
};

struct EncoderReading {
  std::int64_t left = 0, right = 0;  // ticks, positive forward
  int ticks_per_rev = 0;
};

// One lidar scan from a world pose: exact geometry, then noise when rng is given.
LaserScan scan_lidar(const Raycaster2D& rc, const LidarConfig& c, const Eigen::Isometry3d& X_WS,
                     const std::vector<Circle>& circles, Rng* rng);
// One ultrasonic reading: the nearest echo of `rays` rays fanned across the cone.
double range_ultrasonic(const Raycaster2D& rc, const UltrasonicConfig& c, const Eigen::Isometry3d& X_WS,
                        const std::vector<Circle>& circles, Rng* rng);

// What an episode changes of the sensors (env.randomize, docs/environments.md#domain-randomization):
// another lidar, miscalibrated; IMU biases. The identity by default.
struct SensorPerturbation {
  int lidar_beams = 0;           // 0: the configured lidar's beams, fov and angle_min
  double lidar_fov = 0, lidar_angle_min = 0;
  double lidar_range_offset = 0;  // m, added to every return
  double lidar_range_scale = 1;   // every return x this (before the offset)
  double lidar_burst_prob = 0;    // per scan: a run of beams returns nothing
  int lidar_burst_min = 0, lidar_burst_max = 0;  // its length, beams
  double lidar_yaw_offset = 0;    // rad: the lidar's true mount turned from the URDF's
  Eigen::Vector3d gyro_bias = Eigen::Vector3d::Zero();   // rad/s, in the IMU frame
  Eigen::Vector3d accel_bias = Eigen::Vector3d::Zero();  // m/s^2
  bool active() const;
};

// The lidar a perturbation makes of the configured one: its model (beams, field of view,
// angle_min) and, mount_yaw, its true mount's turn about z from the URDF's.
LidarConfig perturbed_lidar(const LidarConfig& configured, const SensorPerturbation& p);
inline Eigen::AngleAxisd perturbed_mount_turn(const SensorPerturbation& p) {
  return Eigen::AngleAxisd(p.lidar_yaw_offset, Eigen::Vector3d::UnitZ());
}

// Pass the suite to every PhysicsSim::step (it samples the IMU after each substep), then call
// sense(). The sim must outlive the suite.
class SensorSuite final : public PhysicsSim::SubstepObserver {
 public:
  SensorSuite(const PhysicsSim& sim, SensorConfig cfg, std::uint64_t seed);
  ~SensorSuite();
  SensorSuite(const SensorSuite&) = delete;
  SensorSuite& operator=(const SensorSuite&) = delete;

  // After sim.reset(): fresh noise streams and biases, encoders zeroed, the IMU at rest.
  void reset(std::uint64_t seed, const SensorPerturbation& perturb = {});
  void after_substep(int index) override;
  // After sim.step(v, omega, this) (or a reset): reads every sensor.
  void sense();

  const SensorConfig& config() const { return cfg_; }
  const LaserScan& lidar() const { return scan_; }
  const ImuReading& imu() const { return imu_; }                  // the latest sample
  const ImuReading& imu_mean() const { return imu_mean_; }        // mean over the control step
  // The samples of the last control step: valid from that step until the next step's first substep.
  const std::vector<ImuReading>& imu_samples() const { return imu_samples_; }
  const std::vector<RangeReading>& ultrasonic() const { return sonar_; }
  const EncoderReading& encoders() const { return enc_; }
  double encoder_dt() const { return sim_.world().control_dt; }
  std::vector<Circle> obstacle_circles() const;
  const Raycaster2D& raycaster() const { return rc_; }

 private:
  void sample_imu(double dt);
  void add_imu_noise(ImuReading& m, double dt);

  const PhysicsSim& sim_;
  SensorConfig cfg_;
  Raycaster2D rc_;
  int imu_every_ = 1;  // substeps per IMU sample
  Rng lidar_rng_, imu_rng_, sonar_rng_, enc_rng_, burst_rng_;
  SensorPerturbation perturb_;
  bool perturbed_ = false;
  Eigen::Vector3d gyro_bias_ = Eigen::Vector3d::Zero(), accel_bias_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d imu_v_prev_ = Eigen::Vector3d::Zero();
  double wheel_prev_[2] = {0, 0}, wheel_meas_[2] = {0, 0};
  LaserScan scan_;
  ImuReading imu_, imu_mean_;
  std::vector<ImuReading> imu_samples_;
  std::vector<RangeReading> sonar_;
  EncoderReading enc_;
};

}  // namespace rlnav
