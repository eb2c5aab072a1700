#include "sim/sensors/sensors.hpp"

#include <cmath>
#include <cstdio>

#include "core/error.hpp"
#include "core/text.hpp"
#include "sim/world/yaml_reader.hpp"

namespace rlnav {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
const Eigen::Vector3d kGravity(0, 0, -9.80665);

double yaw_of(const Eigen::Isometry3d& X) {
  const Eigen::Vector3d a = X.linear().col(0);
  return std::atan2(a.y(), a.x());
}

// The longest range a lidar or sonar may have: a map is at most 1e6 m across (docs/formats.md#limits).
constexpr double kMaxRange = 1e6;

}  // namespace

SensorConfig load_sensor_config(const std::string& world_file) {
  SensorConfig c;
  YamlReader root(load_yaml_file(world_file), world_file);
  if (!root.has("sensors")) return c;
  const YamlReader s = root.child("sensors");
  c.noise = s.get_bool("noise", true);
  if (s.has("lidar")) {
    const YamlReader y = s.child("lidar");
    LidarConfig& l = c.lidar;
    l.frame = y.get_string("frame", l.frame);
    const long long beams = y.get_int("beams", l.beams);
    if (beams < 1 || beams > 100000) y.fail("beams", "must be in 1..100000");
    l.beams = static_cast<int>(beams);
    l.angle_min = y.get_double_in("angle_min", l.angle_min, -2 * std::numbers::pi, 2 * std::numbers::pi, "rad");
    l.fov = y.get_double("fov", l.fov);
    if (!(l.fov > 0 && l.fov <= 2 * std::numbers::pi + 1e-9)) y.fail("fov", "must be in (0, 2 pi]");
    l.range_min = y.get_double_in("range_min", l.range_min, 0, kMaxRange, "metres");
    l.range_max = y.get_double_in("range_max", l.range_max, 0, kMaxRange, "metres");
    if (!(l.range_max > l.range_min)) y.fail("range_max", "must exceed range_min");
    const std::string no_return = y.get_string("no_return", "inf");
    if (no_return != "zero" && no_return != "inf") y.fail("no_return", "must be 'inf' (REP-117) or 'zero' (the LDS driver)");
    l.no_return_zero = no_return == "zero";
    // A jitter of 1e308 rad passed and made the beam's direction NaN in the ray caster.
    l.sigma = y.get_double_in("sigma", l.sigma, 0, 10, "metres");
    l.sigma_proportional = y.get_double_in("sigma_proportional", l.sigma_proportional, 0, 1);
    l.angular_jitter = y.get_double_in("angular_jitter", l.angular_jitter, 0, std::numbers::pi, "rad");
    l.bias = y.get_double_in("bias", l.bias, -10, 10, "metres");
    l.dropout = y.get_double("dropout", l.dropout);
    if (!(l.dropout >= 0 && l.dropout <= 1)) y.fail("dropout", "must be in [0, 1]");
    y.finish();
  }
  if (s.has("imu")) {
    const YamlReader y = s.child("imu");
    ImuConfig& m = c.imu;
    m.frame = y.get_string("frame", m.frame);
    m.rate_hz = y.get_double_in("rate_hz", m.rate_hz, 0, 100000, "Hz");
    m.gyro_sigma = y.get_double_in("gyro_sigma", m.gyro_sigma, 0, 10, "rad/s");
    m.accel_sigma = y.get_double_in("accel_sigma", m.accel_sigma, 0, 100, "m/s^2");
    m.gyro_bias_walk = y.get_double_in("gyro_bias_walk", m.gyro_bias_walk, 0, 10, "rad/s per sqrt(s)");
    m.accel_bias_walk = y.get_double_in("accel_bias_walk", m.accel_bias_walk, 0, 100, "m/s^2 per sqrt(s)");
    c.imu_rate_where = y.where("rate_hz");
    y.finish();
  }
  if (s.has("ultrasonic")) {
    const YamlReader y = s.child("ultrasonic");
    UltrasonicConfig& u = c.ultrasonic;
    if (y.has("frames")) {
      u.frames.clear();
      const YAML::Node f = y.raw("frames");
      if (!f.IsSequence()) y.fail("frames", "expected a list of link names");
      for (std::size_t i = 0; i < f.size(); ++i) {
        if (!f[i].IsScalar()) throw InputError(y.where("frames", i) + ": expected a link name");
        u.frames.push_back(f[i].Scalar());
      }
    }
    u.range_min = y.get_double_in("range_min", u.range_min, 0, kMaxRange, "metres");
    u.range_max = y.get_double_in("range_max", u.range_max, 0, kMaxRange, "metres");
    if (!(u.range_max > u.range_min)) y.fail("range_max", "must exceed range_min");
    u.fov = y.get_double("fov", u.fov);
    if (!(u.fov >= 0 && u.fov < std::numbers::pi)) y.fail("fov", "must be in [0, pi)");
    const long long rays = y.get_int("rays", u.rays);
    if (rays < 1 || rays > 1000) y.fail("rays", "must be in 1..1000");
    u.rays = static_cast<int>(rays);
    u.sigma = y.get_double_in("sigma", u.sigma, 0, 10, "metres");
    y.finish();
  }
  if (s.has("encoders")) {
    const YamlReader y = s.child("encoders");
    const long long t = y.get_int("ticks_per_rev", c.encoders.ticks_per_rev);
    if (t < 1 || t > 100000000) y.fail("ticks_per_rev", "must be in 1..100000000");
    c.encoders.ticks_per_rev = static_cast<int>(t);
    c.encoders.slip_sigma = y.get_double_in("slip_sigma", c.encoders.slip_sigma, 0, 1);
    y.finish();
  }
  s.finish();
  return c;
}

LaserScan scan_lidar(const Raycaster2D& rc, const LidarConfig& c, const Eigen::Isometry3d& X_WS,
                     const std::vector<Circle>& circles, Rng* rng) {
  LaserScan s;
  s.angle_min = c.angle_min;
  s.angle_increment = c.fov / c.beams;
  s.angle_max = c.angle_min + s.angle_increment * (c.beams - 1);
  s.range_min = c.range_min;
  s.range_max = c.range_max;
  s.x = X_WS.translation().x();
  s.y = X_WS.translation().y();
  s.z = X_WS.translation().z();
  s.yaw = yaw_of(X_WS);
  s.ranges.resize(static_cast<std::size_t>(c.beams));
  const double none = c.no_return_zero ? 0.0 : kInf;
  // Noise can carry a reading beyond range_max; cast a little farther so such beams exist.
  const double reach = c.range_max * (1 + 5 * c.sigma_proportional) + 5 * c.sigma + std::abs(c.bias);
  for (int i = 0; i < c.beams; ++i) {
    double a = s.yaw + c.angle_min + i * s.angle_increment;
    if (rng && c.angular_jitter > 0) a += rng->normal(0, c.angular_jitter);
    double r = rc.cast(s.x, s.y, a, rng ? reach : c.range_max, circles);
    if (rng && std::isfinite(r)) {
      r += c.bias + rng->normal(0, c.sigma) + (c.sigma_proportional > 0 ? r * rng->normal(0, c.sigma_proportional) : 0.0);
      if (c.dropout > 0 && rng->bernoulli(c.dropout)) r = kInf;
    }
    s.ranges[static_cast<std::size_t>(i)] = (r >= c.range_min && r <= c.range_max) ? r : none;
  }
  return s;
}

double range_ultrasonic(const Raycaster2D& rc, const UltrasonicConfig& c, const Eigen::Isometry3d& X_WS,
                        const std::vector<Circle>& circles, Rng* rng) {
  const double x = X_WS.translation().x(), y = X_WS.translation().y(), yaw = yaw_of(X_WS);
  double best = kInf;
  for (int i = 0; i < c.rays; ++i) {
    const double f = c.rays == 1 ? 0.0 : -0.5 + static_cast<double>(i) / (c.rays - 1);
    best = std::min(best, rc.cast(x, y, yaw + f * c.fov, c.range_max, circles));
  }
  if (rng && std::isfinite(best)) best += rng->normal(0, c.sigma);
  if (best < c.range_min) return -kInf;  // too close (sensor_msgs/Range)
  return best <= c.range_max ? best : kInf;
}

SensorSuite::SensorSuite(const PhysicsSim& sim, SensorConfig cfg, std::uint64_t seed)
    : sim_(sim), cfg_(std::move(cfg)), rc_(sim.world().map) {
  const RobotModel& r = sim.robot();
  auto need = [&](const std::string& frame, const char* what) {
    if (!r.X_RL.count(frame))
      throw InputError(r.file + ": no link '" + frame + "' for the " + what + " (set its frame in the world's sensors:)");
    if (!sim.on_base(frame))
      throw InputError(r.file + ": the " + std::string(what) + " frame '" + frame + "' must be fixed to the base");
  };
  need(cfg_.lidar.frame, "lidar");
  need(cfg_.imu.frame, "IMU");
  for (const auto& f : cfg_.ultrasonic.frames) need(f, "ultrasonic sensor");
  const double phys_rate = 1.0 / sim.world().physics_dt;
  if (cfg_.imu.rate_hz > 0) {
    const double k = phys_rate / cfg_.imu.rate_hz;
    if (std::abs(k - std::round(k)) > 1e-6 * k || std::round(k) < 1 ||
        sim.world().substeps % static_cast<int>(std::round(k)) != 0)
      throw InputError(cfg_.imu_rate_where + ": " + shortest_text(cfg_.imu.rate_hz) + " Hz must divide the physics rate (" +
                       shortest_text(phys_rate) + " Hz) and be a multiple of the control rate (" +
                       shortest_text(1.0 / sim.world().control_dt) + " Hz)");
    imu_every_ = static_cast<int>(std::round(k));
  } else {
    imu_every_ = 1;
  }
  reset(seed);
}

SensorSuite::~SensorSuite() = default;

void SensorSuite::after_substep(int s) {
  if (s == 0) imu_samples_.clear();  // a new control step
  if ((s + 1) % imu_every_ == 0) sample_imu(imu_every_ * sim_.world().physics_dt);
}

// Constant biases are the sensor's, noise or not.
static void add_constant_bias(ImuReading& m, const SensorPerturbation& p) {
  m.angular_velocity += p.gyro_bias;
  m.linear_acceleration += p.accel_bias;
}

LidarConfig perturbed_lidar(const LidarConfig& configured, const SensorPerturbation& p) {
  LidarConfig c = configured;
  if (p.lidar_beams > 0) {
    c.beams = p.lidar_beams;
    c.fov = p.lidar_fov;
    c.angle_min = p.lidar_angle_min;
  }
  return c;
}

bool SensorPerturbation::active() const {
  return lidar_beams != 0 || lidar_range_offset != 0 || lidar_range_scale != 1 || lidar_burst_prob != 0 ||
         lidar_yaw_offset != 0 || !gyro_bias.isZero(0) || !accel_bias.isZero(0);
}

void SensorSuite::reset(std::uint64_t seed, const SensorPerturbation& perturb) {
  RLNAV_CHECK(perturb.lidar_beams >= 0 && perturb.lidar_range_scale > 0 && perturb.lidar_burst_prob >= 0 &&
              perturb.lidar_burst_prob <= 1 && perturb.lidar_burst_min <= perturb.lidar_burst_max);
  perturb_ = perturb;
  perturbed_ = perturb.active();
  burst_rng_ = Rng(seed, "sensor.lidar.bursts");
  lidar_rng_ = Rng(seed, "sensor.lidar");
  imu_rng_ = Rng(seed, "sensor.imu");
  sonar_rng_ = Rng(seed, "sensor.ultrasonic");
  enc_rng_ = Rng(seed, "sensor.encoders");
  gyro_bias_.setZero();
  accel_bias_.setZero();
  imu_v_prev_ = sim_.point_velocity(cfg_.imu.frame);
  wheel_prev_[0] = sim_.wheel_angle_left();
  wheel_prev_[1] = sim_.wheel_angle_right();
  wheel_meas_[0] = wheel_meas_[1] = 0;
  // At rest: a reading before the first step.
  const Eigen::Matrix3d R = sim_.link_pose(cfg_.imu.frame).linear();
  imu_.angular_velocity = R.transpose() * sim_.angular_velocity(cfg_.imu.frame);
  imu_.linear_acceleration = R.transpose() * (-kGravity);
  add_imu_noise(imu_, 0.0);
  if (perturbed_) add_constant_bias(imu_, perturb_);
  imu_mean_ = imu_;
  imu_samples_.clear();
  sense();
}

void SensorSuite::sample_imu(double dt) {
  const Eigen::Matrix3d R = sim_.link_pose(cfg_.imu.frame).linear();
  const Eigen::Vector3d v = sim_.point_velocity(cfg_.imu.frame);
  ImuReading m;
  m.angular_velocity = R.transpose() * sim_.angular_velocity(cfg_.imu.frame);
  m.linear_acceleration = R.transpose() * ((v - imu_v_prev_) / dt - kGravity);
  imu_v_prev_ = v;
  add_imu_noise(m, dt);
  if (perturbed_) add_constant_bias(m, perturb_);
  imu_samples_.push_back(m);
}

void SensorSuite::add_imu_noise(ImuReading& m, double dt) {
  if (!cfg_.noise) return;
  const ImuConfig& c = cfg_.imu;
  for (int i = 0; i < 3; ++i) {
    gyro_bias_[i] += imu_rng_.normal(0, c.gyro_bias_walk * std::sqrt(dt));
    accel_bias_[i] += imu_rng_.normal(0, c.accel_bias_walk * std::sqrt(dt));
    m.angular_velocity[i] += gyro_bias_[i] + imu_rng_.normal(0, c.gyro_sigma);
    m.linear_acceleration[i] += accel_bias_[i] + imu_rng_.normal(0, c.accel_sigma);
  }
}

std::vector<Circle> SensorSuite::obstacle_circles() const {
  std::vector<Circle> out;
  const auto poses = sim_.obstacle_poses();
  for (std::size_t i = 0; i < poses.size(); ++i) out.push_back({poses[i].x, poses[i].y, sim_.world().dynamic_obstacles[i].radius});
  return out;
}

void SensorSuite::sense() {
  const auto circles = obstacle_circles();
  Rng* lr = cfg_.noise ? &lidar_rng_ : nullptr;
  if (!perturbed_) {
    scan_ = scan_lidar(rc_, cfg_.lidar, sim_.link_pose(cfg_.lidar.frame), circles, lr);
  } else {
    // Another lidar, cast from its true mount out to where a scaled or offset return can still
    // fall in range; then the miscalibration, the range limits and the bursts.
    const SensorPerturbation& P = perturb_;
    LidarConfig c = perturbed_lidar(cfg_.lidar, P);
    c.range_min = 0;
    c.range_max = std::max(cfg_.lidar.range_max, (cfg_.lidar.range_max - P.lidar_range_offset) / P.lidar_range_scale);
    c.no_return_zero = false;
    const Eigen::Isometry3d X_WS = sim_.link_pose(cfg_.lidar.frame) * perturbed_mount_turn(P);
    scan_ = scan_lidar(rc_, c, X_WS, circles, lr);
    const LidarConfig& n = cfg_.lidar;
    const double none = n.no_return_zero ? 0.0 : kInf;
    scan_.range_min = n.range_min;
    scan_.range_max = n.range_max;
    for (double& r : scan_.ranges) {
      if (!std::isfinite(r)) {
        r = none;
        continue;
      }
      r = r * P.lidar_range_scale + P.lidar_range_offset;
      if (!(r >= n.range_min && r <= n.range_max)) r = none;
    }
    if (P.lidar_burst_prob > 0 && burst_rng_.bernoulli(P.lidar_burst_prob)) {
      const std::size_t N = scan_.ranges.size();
      const std::size_t len = std::min<std::size_t>(
          N, static_cast<std::size_t>(P.lidar_burst_min) +
                 burst_rng_.below(static_cast<std::uint64_t>(P.lidar_burst_max - P.lidar_burst_min + 1)));
      const std::size_t at = burst_rng_.below(N);
      for (std::size_t i = 0; i < len; ++i) scan_.ranges[(at + i) % N] = none;
    }
  }
  if (!imu_samples_.empty()) {
    imu_ = imu_samples_.back();
    imu_mean_ = {};
    for (const ImuReading& m : imu_samples_) {
      imu_mean_.angular_velocity += m.angular_velocity / static_cast<double>(imu_samples_.size());
      imu_mean_.linear_acceleration += m.linear_acceleration / static_cast<double>(imu_samples_.size());
    }
  }
  const Eigen::Isometry3d X_WB = sim_.link_pose(sim_.robot().root);
  sonar_.clear();
  for (const std::string& f : cfg_.ultrasonic.frames) {
    RangeReading r;
    r.frame = f;
    r.field_of_view = cfg_.ultrasonic.fov;
    r.min_range = cfg_.ultrasonic.range_min;
    r.max_range = cfg_.ultrasonic.range_max;
    const Eigen::Isometry3d X = sim_.link_pose(f);
    r.range = range_ultrasonic(rc_, cfg_.ultrasonic, X, circles, cfg_.noise ? &sonar_rng_ : nullptr);
    r.yaw_in_base = yaw_of(X_WB.inverse() * X);
    sonar_.push_back(r);
  }
  const double w[2] = {sim_.wheel_angle_left(), sim_.wheel_angle_right()};
  for (int i = 0; i < 2; ++i) {
    const double d = w[i] - wheel_prev_[i];
    wheel_prev_[i] = w[i];
    wheel_meas_[i] += cfg_.noise ? d * (1 + enc_rng_.normal(0, cfg_.encoders.slip_sigma)) : d;
  }
  const double per_rad = cfg_.encoders.ticks_per_rev / (2 * std::numbers::pi);
  enc_.left = static_cast<std::int64_t>(std::floor(wheel_meas_[0] * per_rad));
  enc_.right = static_cast<std::int64_t>(std::floor(wheel_meas_[1] * per_rad));
  enc_.ticks_per_rev = cfg_.encoders.ticks_per_rev;
}

}  // namespace rlnav
