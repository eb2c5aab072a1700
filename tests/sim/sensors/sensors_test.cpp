#include "sim/sensors/sensors.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>

#include "core/error.hpp"
#include "sim/sim_test_util.hpp"

namespace rlnav {

namespace {

using test::box_distance;
using test::burger;

// A 16 x 16 room of 0.25 m cells, free inside [0.25, 3.75]^2, with a hole in the east wall at
// cell (15, 8) (y in [2.0, 2.25)).
std::string room_file(const std::string& extra = "") {
  const auto d = test::temp_dir();
  std::string t = test::room_text(16, 16);
  t[(15 - 8) * 17 + 15] = '.';  // row y = 8 is text line 15 - 8 (17 characters a line)
  test::write(d / "room.txt", t);
  return test::write(d / "room.yaml", "map: room.txt\ncell_size: 0.25\nstart: {cell: [7, 7], yaw: 0}\n"
                                      "goal: {cell: [12, 12]}\nrobot: " + test::burger_urdf() + "\n" + extra);
}

// The room with its hole: through it the ray leaves the map (+inf), or meets the hole's sides.
double room_distance(double x, double y, double a) {
  const double t = box_distance(x, y, a, 0.25, 3.75);
  const double c = std::cos(a), s = std::sin(a);
  const double hx = x + t * c, hy = y + t * s;
  if (std::abs(hx - 3.75) > 1e-9 || hy < 2.0 || hy >= 2.25) return t;
  if (std::abs(s) < 1e-12) return INFINITY;
  const double t2 = ((s > 0 ? 2.25 : 2.0) - y) / s;
  return x + t2 * c <= 4.0 ? t2 : INFINITY;
}

SensorConfig quiet() {
  SensorConfig c;
  c.noise = false;
  return c;
}

}  // namespace

TEST(Lidar, SquareRoomBeamsEqualGeometry) {
  const std::string f = room_file();
  auto w = load_world(f);
  PhysicsSim sim(w, burger());
  for (PlanarPose p : {PlanarPose{1.0, 1.0, 0.0}, PlanarPose{2.9, 1.3, 2.0}, PlanarPose{1.5, 3.0, -0.7}}) {
    sim.reset(p);
    SensorSuite s(sim, quiet(), 1);
    const LaserScan& scan = s.lidar();
    ASSERT_EQ(scan.ranges.size(), 360u);
    EXPECT_DOUBLE_EQ(scan.angle_increment, 2 * std::numbers::pi / 360);
    EXPECT_NEAR(scan.z, 0.172, 1e-9);
    for (std::size_t i = 0; i < 360; ++i) {
      const double a = scan.yaw + scan.angle_min + static_cast<double>(i) * scan.angle_increment;
      const double want = room_distance(scan.x, scan.y, a);
      if (want > 3.5) {
        EXPECT_TRUE(std::isinf(scan.ranges[i])) << i;
      } else {
        EXPECT_NEAR(scan.ranges[i], want, 1e-3) << i;
      }
    }
  }
  // Facing the hole from its row: the beams through it return +inf.
  sim.reset({2.0, 2.125, 0.0});
  SensorSuite s(sim, quiet(), 1);
  EXPECT_TRUE(std::isinf(s.lidar().ranges[0]));
  EXPECT_NEAR(s.lidar().ranges[180], s.lidar().x - 0.25, 1e-9);
}

TEST(Lidar, NoReturnAsZeroAndNeverSeesTheRobot) {
  auto w = load_world(room_file());
  PhysicsSim sim(w, burger());
  SensorConfig c = quiet();
  c.lidar.no_return_zero = true;
  c.lidar.range_max = 1.0;
  SensorSuite s(sim, c, 1);
  int zeros = 0;
  for (double r : s.lidar().ranges) {
    EXPECT_FALSE(std::isinf(r));
    EXPECT_TRUE(r == 0.0 || r >= c.lidar.range_min);  // nothing at the robot's own body
    zeros += r == 0.0;
  }
  EXPECT_EQ(zeros, 360);  // the start (1.875, 1.875) is 1.6 m from every wall
}

TEST(Lidar, MovingObstacleAppearsWhereGeometrySays) {
  // The obstacle patrols x = 2.875 m from y = 0.375 to 3.375 m; the robot at the start looks east.
  auto w = load_world(room_file("dynamic_obstacles:\n  - {radius: 0.15, speed_ratio: 0.5, waypoints: [[11, 1], [11, 13]]}\n"));
  PhysicsSim sim(w, burger());
  SensorSuite s(sim, quiet(), 1);
  bool seen = false;
  for (int k = 0; k < 150; ++k) {
    sim.step(0, 0, &s);
    s.sense();
    const PlanarPose o = sim.obstacle_poses()[0];
    const LaserScan& scan = s.lidar();
    for (std::size_t i = 0; i < 360; ++i) {
      const double a = scan.yaw + static_cast<double>(i) * scan.angle_increment;
      // Analytic ray-circle distance.
      const double ox = scan.x - o.x, oy = scan.y - o.y, b = ox * std::cos(a) + oy * std::sin(a);
      const double disc = b * b - (ox * ox + oy * oy - 0.15 * 0.15);
      const double wall = room_distance(scan.x, scan.y, a);
      double want = wall;
      if (disc >= 0 && b < 0) want = std::min(want, -b - std::sqrt(disc));
      if (want > 3.5) continue;
      if (want < wall) seen = true;
      ASSERT_NEAR(scan.ranges[i], want, 1e-3) << "step " << k << " beam " << i;
    }
  }
  EXPECT_TRUE(seen);
}

TEST(Lidar, NoiseStatisticsMatchTheConfiguration) {
  const GridMap m = load_world(room_file())->map;
  const Raycaster2D rc(m);
  LidarConfig c;
  c.beams = 1;
  c.sigma = 0.02;
  c.bias = 0.05;
  c.sigma_proportional = 0.01;
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(1.75, 1.0, 0.17);  // 2.0 m from the east wall
  Rng rng(7);
  const int n = 10000;
  double sum = 0, sq = 0;
  for (int i = 0; i < n; ++i) {
    const double r = scan_lidar(rc, c, X, {}, &rng).ranges[0];
    sum += r;
    sq += r * r;
  }
  const double mean = sum / n, sd = std::sqrt(sq / n - mean * mean);
  EXPECT_NEAR(mean - 2.0, 0.05, 0.05 * 0.05);
  const double want_sd = std::hypot(0.02, 0.01 * 2.0);
  EXPECT_NEAR(sd, want_sd, 0.05 * want_sd);
  // Dropouts at their rate.
  c.sigma = c.bias = c.sigma_proportional = 0;
  c.dropout = 0.1;
  c.beams = 100;
  c.angle_min = -0.25;  // all beams towards the east wall, about 2 m away
  c.fov = 0.5;
  int drops = 0;
  for (int i = 0; i < 100; ++i)
    for (double r : scan_lidar(rc, c, X, {}, &rng).ranges) drops += std::isinf(r);
  EXPECT_NEAR(drops / 10000.0, 0.1, 0.1 * 0.05);
}

namespace {
struct Moments {
  double n = 0, sum = 0, sq = 0;
  void add(double v) { n += 1, sum += v, sq += v * v; }
  double mean() const { return sum / n; }
  double sd() const { return std::sqrt(sq / n - mean() * mean()); }
};
}  // namespace

// White noise at rest, bias walks off: each axis scatters by its sigma about the truth (zero turn
// rate, gravity up). The samples of a control step stay readable after sense().
TEST(Imu, WhiteNoiseMatchesTheConfiguration) {
  auto w = load_world(room_file());
  PhysicsSim sim(w, burger());
  SensorConfig c;
  c.imu.gyro_bias_walk = c.imu.accel_bias_walk = 0;
  c.imu.gyro_sigma = 0.01;
  c.imu.accel_sigma = 0.05;
  SensorSuite s(sim, c, 3);
  Moments gx, gz, ax, az;
  for (int k = 0; k < 400; ++k) {
    sim.step(0.0, 0.0, &s);
    s.sense();
    ASSERT_EQ(s.imu_samples().size(), static_cast<std::size_t>(w->substeps));  // one per physics step
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const ImuReading& m : s.imu_samples()) {
      gx.add(m.angular_velocity.x()), gz.add(m.angular_velocity.z());
      ax.add(m.linear_acceleration.x()), az.add(m.linear_acceleration.z());
      mean += m.linear_acceleration / static_cast<double>(s.imu_samples().size());
    }
    EXPECT_NEAR((s.imu_mean().linear_acceleration - mean).norm(), 0, 1e-12);
  }
  // 2000 samples: the sd is known to about 1.6%, the mean to sigma / 45.
  EXPECT_NEAR(gx.sd(), 0.01, 0.001);
  EXPECT_NEAR(gz.sd(), 0.01, 0.001);
  EXPECT_NEAR(ax.sd(), 0.05, 0.005);
  EXPECT_NEAR(az.sd(), 0.05, 0.005);
  EXPECT_NEAR(gx.mean(), 0, 0.01 / 10);
  EXPECT_NEAR(az.mean(), 9.80665, 0.05 / 10);
}

// Bias random walks, white noise off: after T seconds each bias has spread b sqrt(T) over seeds.
TEST(Imu, BiasWalksSpreadAsTheSquareRootOfTime) {
  auto w = load_world(room_file());
  PhysicsSim sim(w, burger());
  SensorConfig c;
  c.imu.gyro_sigma = c.imu.accel_sigma = 0;
  c.imu.gyro_bias_walk = 1e-3;   // rad/s per sqrt(s), far above the physics' residual at rest
  c.imu.accel_bias_walk = 1e-2;  // m/s^2 per sqrt(s)
  Moments g, a;
  const int steps = 20;  // 2 s
  const std::uint64_t seeds = test::under_sanitizer() ? 120 : 300;  // the sanitizers cost 10x
  for (std::uint64_t seed = 1; seed <= seeds; ++seed) {
    sim.reset();
    SensorSuite s(sim, c, seed);
    for (int k = 0; k < steps; ++k) {
      sim.step(0.0, 0.0, &s);
      s.sense();
    }
    g.add(s.imu().angular_velocity.y());
    a.add(s.imu().linear_acceleration.x());
  }
  const double T = steps * w->control_dt;
  // 300 seeds: the sd is known to about 4% (120: 6.5%).
  EXPECT_NEAR(g.sd(), 1e-3 * std::sqrt(T), 0.2 * 1e-3 * std::sqrt(T));
  EXPECT_NEAR(a.sd(), 1e-2 * std::sqrt(T), 0.2 * 1e-2 * std::sqrt(T));
  EXPECT_NEAR(g.mean(), 0, 3 * 1e-3 * std::sqrt(T / static_cast<double>(seeds)));
}

// The sonar's white noise, 2.0 m from a wall straight ahead.
TEST(Ultrasonic, NoiseMatchesTheConfiguration) {
  const GridMap m = load_world(room_file())->map;
  const Raycaster2D rc(m);
  UltrasonicConfig c;
  c.sigma = 0.01;
  c.rays = 1;
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(1.75, 1.0, 0.1);
  Rng rng(11);
  Moments r;
  for (int i = 0; i < 10000; ++i) r.add(range_ultrasonic(rc, c, X, {}, &rng));
  EXPECT_NEAR(r.mean(), 2.0, 0.01 * 0.05);
  EXPECT_NEAR(r.sd(), 0.01, 0.01 * 0.05);
  EXPECT_DOUBLE_EQ(range_ultrasonic(rc, c, X, {}, nullptr), 2.0);
}

// Encoder slip: each increment is scaled by (1 + N(0, slip_sigma)), so over n equal increments d
// the count strays from the true one by slip_sigma d sqrt(n) (in radians; ticks add quantisation).
TEST(Encoders, SlipNoiseGrowsAsTheSquareRootOfTheIncrements) {
  auto w = load_world(room_file());
  SensorConfig c;
  c.lidar.beams = 4;
  c.encoders.slip_sigma = 0.05;
  c.encoders.ticks_per_rev = 1 << 20;  // quantisation far below the slip
  Moments err;
  double d = 0;
  const int steps = 10;
  const std::uint64_t seeds = test::under_sanitizer() ? 80 : 200;
  for (std::uint64_t seed = 1; seed <= seeds; ++seed) {
    PhysicsSim sim(w, burger());
    SensorSuite s(sim, c, seed);
    std::vector<double> inc;
    double prev = sim.wheel_angle_left();
    for (int k = 0; k < steps; ++k) {
      sim.step(0.2, 0.0, &s);
      s.sense();
      inc.push_back(sim.wheel_angle_left() - prev);
      prev = sim.wheel_angle_left();
    }
    double sq = 0;
    for (double v : inc) sq += v * v;
    d = std::sqrt(sq);  // the same for every seed: physics is deterministic
    const double per_rad = c.encoders.ticks_per_rev / (2 * std::numbers::pi);
    err.add(static_cast<double>(s.encoders().left) / per_rad - sim.wheel_angle_left());
  }
  EXPECT_NEAR(err.sd(), 0.05 * d, 0.2 * 0.05 * d);
  EXPECT_NEAR(err.mean(), 0, 3 * 0.05 * d / std::sqrt(static_cast<double>(seeds)));
}

TEST(Imu, AtRestReadsGravityAndNoRotation) {
  auto w = load_world(room_file());
  PhysicsSim sim(w, burger());
  SensorSuite s(sim, SensorConfig{}, 3);
  for (int k = 0; k < 5; ++k) {  // settle on the wheels and caster
    sim.step(0, 0, &s);
    s.sense();
  }
  Eigen::Vector3d acc = Eigen::Vector3d::Zero(), gyro = Eigen::Vector3d::Zero();
  const int n = 200;
  for (int k = 0; k < n; ++k) {
    sim.step(0, 0, &s);
    s.sense();
    acc += s.imu().linear_acceleration;
    gyro += s.imu().angular_velocity;
  }
  acc /= n;
  gyro /= n;
  const double se_a = 1.7e-2 / std::sqrt(double(n)), se_g = 2e-4 / std::sqrt(double(n));
  EXPECT_NEAR(acc.z(), 9.80665, 5 * se_a + 1e-3);
  EXPECT_NEAR(acc.x(), 0, 5 * se_a + 1e-3);
  EXPECT_NEAR(acc.y(), 0, 5 * se_a + 1e-3);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(gyro[i], 0, 5 * se_g + 1e-5);
}

TEST(Imu, ConstantTurnReadsTheTurnRate) {
  auto w = load_world(room_file("physics: {rate_hz: 240}\nsensors: {imu: {rate_hz: 80}}\n"));
  PhysicsSim sim(w, burger());
  SensorSuite s(sim, load_sensor_config(w->file), 3);
  for (int k = 0; k < 20; ++k) {
    sim.step(0, 1.0, &s);
    s.sense();
  }
  EXPECT_EQ(s.imu().angular_velocity.size(), 3);
  double sum = 0;
  const int n = 20;
  for (int k = 0; k < n; ++k) {
    sim.step(0, 1.0, &s);
    EXPECT_EQ(s.imu_samples().size(), 8u * (k == 0 ? 1 : 1));  // 80 Hz in a 0.1 s step
    s.sense();
    sum += s.imu().angular_velocity.z();
  }
  EXPECT_NEAR(sum / n, 1.0, 0.03);
  // Centripetal acceleration of the IMU 0.032 m behind the axle: omega^2 r towards the centre.
  EXPECT_NEAR(s.imu().linear_acceleration.z(), 9.80665, 0.1);
}

TEST(Ultrasonic, SeesInsideItsConeAndIgnoresJustOutside) {
  const GridMap m = parse_ascii_map(std::string(40, '.') + "\n" + std::string(40, '.') + "\n", "open");
  const Raycaster2D rc(m);
  UltrasonicConfig c;  // 15 degree cone, 5 rays
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(0.5, 1.0, 0.05);
  // An obstacle 2 m ahead, 7 degrees off axis (inside the 7.5 degree half-angle)...
  const double d = 2.0, r = 0.02;
  auto at = [&](double deg) {
    const double a = deg * std::numbers::pi / 180;
    return Circle{0.5 + d * std::cos(a), 1.0 + d * std::sin(a), r};
  };
  const double in = range_ultrasonic(rc, c, X, {at(7.0)}, nullptr);
  EXPECT_NEAR(in, d - r, 0.02);  // the edge ray meets the obstacle off its centre line
  // ...and one 9 degrees off: outside the cone, no echo.
  EXPECT_TRUE(std::isinf(range_ultrasonic(rc, c, X, {at(9.5)}, nullptr)));
  // Too close is -inf (sensor_msgs/Range), nearest echo wins.
  EXPECT_EQ(range_ultrasonic(rc, c, X, {Circle{0.51 + 0.02, 1.0, 0.02}}, nullptr), -INFINITY);
  EXPECT_NEAR(range_ultrasonic(rc, c, X, {at(0), Circle{1.5, 1.0, 0.1}}, nullptr), 0.9, 1e-9);
}

TEST(Encoders, TicksFollowTheWheels) {
  auto w = load_world(room_file());
  PhysicsSim sim(w, burger());
  SensorSuite s(sim, quiet(), 1);
  for (int k = 0; k < 20; ++k) {
    sim.step(0.2, 0.0, &s);
    s.sense();
  }
  const double per_rad = 4096 / (2 * std::numbers::pi);
  EXPECT_EQ(s.encoders().left, static_cast<std::int64_t>(std::floor(sim.wheel_angle_left() * per_rad)));
  EXPECT_EQ(s.encoders().right, static_cast<std::int64_t>(std::floor(sim.wheel_angle_right() * per_rad)));
  EXPECT_GT(s.encoders().left, 3000);  // about 0.36 m / (2 pi 0.033) * 4096
}

// The ROBOTIS Waffle from testdata (its URDF's xacro leftovers resolved): it drives and its lidar
// and IMU read what the geometry and gravity say.
TEST(Sensors, RobotisWaffleDrivesAndSenses) {
  const std::string root = test::testdata_dir() + "/turtlebot3";
  const std::string f = root + "/turtlebot3_description/urdf/turtlebot3_waffle.urdf";
  if (!std::filesystem::exists(f)) GTEST_SKIP() << "shared testdata absent";
  RobotLoadOptions o;
  o.package_path = {root};
  const auto waffle = std::make_shared<const RobotModel>(load_robot(f, o));
  auto w = load_world(room_file());
  PhysicsSim sim(w, waffle);
  sim.reset({1.5, 1.5, 0.0});  // clear of the hole's row
  SensorConfig c = quiet();
  c.ultrasonic.frames.clear();  // the Waffle has no sonars
  SensorSuite s(sim, c, 1);
  EXPECT_NEAR(s.imu().linear_acceleration[2], 9.81, 0.05);
  const double x0 = sim.pose().x;
  for (int k = 0; k < 20; ++k) {
    sim.step(0.2, 0.0, &s);
    s.sense();
  }
  EXPECT_NEAR(sim.pose().x - x0, 0.36, 0.05);  // 2 s at 0.2 m/s after the ramp
  EXPECT_NEAR(sim.pose().y, 1.5, 0.01);
  EXPECT_GT(s.encoders().left, 3000);
  const LaserScan& scan = s.lidar();
  EXPECT_NEAR(scan.ranges[0], room_distance(scan.x, scan.y, scan.yaw), 1e-3);  // the east wall ahead
  EXPECT_NEAR(scan.ranges[180], room_distance(scan.x, scan.y, scan.yaw + std::numbers::pi), 1e-3);
}

TEST(Sensors, DeterministicWithNoiseAndASeed) {
  auto w = load_world(room_file("dynamic_obstacles:\n  - {speed_ratio: 0.5, waypoints: [[11, 1], [11, 13]]}\n"));
  auto run = [&](std::uint64_t seed) {
    PhysicsSim sim(w, burger());
    SensorSuite s(sim, SensorConfig{}, seed);
    std::vector<double> out;
    for (int k = 0; k < 10; ++k) {
      sim.step(0.1, 0.3, &s);
      s.sense();
      out.insert(out.end(), s.lidar().ranges.begin(), s.lidar().ranges.end());
      for (int i = 0; i < 3; ++i) out.push_back(s.imu().linear_acceleration[i]);
      for (const auto& u : s.ultrasonic()) out.push_back(u.range);
      out.push_back(static_cast<double>(s.encoders().left));
    }
    return out;
  };
  const auto a = run(5), b = run(5), c = run(6);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(double)), 0);
  EXPECT_NE(std::memcmp(a.data(), c.data(), a.size() * sizeof(double)), 0);
}

TEST(SensorConfig, LoadsAndRejects) {
  const auto c = load_sensor_config(room_file("sensors:\n  noise: false\n  lidar: {beams: 180, sigma: 0.02, no_return: zero}\n"
                                              "  ultrasonic: {frames: [sonar_front], rays: 3}\n  encoders: {ticks_per_rev: 1024}\n"));
  EXPECT_FALSE(c.noise);
  EXPECT_EQ(c.lidar.beams, 180);
  EXPECT_TRUE(c.lidar.no_return_zero);
  EXPECT_EQ(c.ultrasonic.frames.size(), 1u);
  EXPECT_EQ(c.encoders.ticks_per_rev, 1024);
  auto err = [&](const std::string& extra) {
    try {
      load_sensor_config(room_file(extra));
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(err("sensors: {lidar: {beams: 0}}\n").find("sensors.lidar.beams"), std::string::npos);
  EXPECT_NE(err("sensors: {lidar: {dropout: 2}}\n").find("dropout"), std::string::npos);
  EXPECT_NE(err("sensors: {lidar: {no_return: nan}}\n").find("no_return"), std::string::npos);
  EXPECT_NE(err("sensors: {imu: {gyro_sigma: -1}}\n").find("gyro_sigma"), std::string::npos);
  EXPECT_NE(err("sensors: {sonar: {}}\n").find("unknown key 'sensors.sonar'"), std::string::npos);
  // Every number has a range, so nothing accepted overflows what is computed from it (a jitter of
  // 1e308 rad passed check and aborted sense inside the ray caster).
  for (const char* bad : {"lidar: {angular_jitter: 1e308}", "lidar: {sigma: 1e300}", "lidar: {bias: -1e300}",
                          "lidar: {angle_min: 1e300}", "lidar: {range_max: 1e300}", "lidar: {sigma_proportional: 5}",
                          "imu: {accel_sigma: 1e300}", "imu: {rate_hz: 1e300}", "imu: {gyro_bias_walk: 1e300}",
                          "ultrasonic: {range_max: 1e300}", "ultrasonic: {sigma: 1e300}", "encoders: {slip_sigma: 1e3}"}) {
    const std::string e = err(std::string("sensors: {") + bad + "}\n");
    const std::string key = std::string(bad).substr(0, std::string(bad).find(':')) + "." +
                            std::string(bad).substr(std::string(bad).find('{') + 1, std::string(bad).rfind(':') - std::string(bad).find('{') - 1);
    EXPECT_NE(e.find("sensors." + key + "'"), std::string::npos) << bad << ": " << e;
    EXPECT_NE(e.find("must be in ["), std::string::npos) << bad << ": " << e;
  }
  EXPECT_EQ(load_sensor_config(room_file("sensors: {lidar: {angular_jitter: 0.01}}\n")).lidar.angular_jitter, 0.01);
  // A frame the robot lacks, and an IMU rate that does not divide the physics rate.
  auto w = load_world(room_file());
  PhysicsSim sim(w, burger());
  SensorConfig bad;
  bad.lidar.frame = "no_such_link";
  EXPECT_THROW(SensorSuite(sim, bad, 1), InputError);
  SensorConfig rate;
  rate.imu.rate_hz = 70;
  EXPECT_THROW(SensorSuite(sim, rate, 1), InputError);
}

}  // namespace rlnav
