#include "sim/env/randomize.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <set>

#include "core/error.hpp"
#include "sim/env/robot_env.hpp"
#include "sim/sim_test_util.hpp"

namespace rlnav {
namespace {

// A 40 x 12 room of 0.25 m cells with the Burger; noise off, so every difference is the perturbation's.
Scenario room(const std::string& extra = "") {
  const auto d = test::temp_dir();
  test::write(d / "room.txt", test::room_text(40, 12));
  return load_scenario(test::write(d / "room.yaml", "map: room.txt\ncell_size: 0.25\nstart: {cell: [4, 6], yaw: 0}\n"
                                                    "goal: {cell: [36, 6]}\ntime_limit_s: 60\nrobot: " +
                                                        test::burger_urdf() + "\nsensors: {noise: false}\n" + extra));
}

Randomization knobs(const std::string& yaml) {
  YamlReader root(load_yaml_text("randomize: " + yaml, "test"), "test.yaml");
  return parse_randomization(root, "randomize");
}

RobotEnvConfig with(const std::string& yaml) {
  RobotEnvConfig c;
  c.route_hint = false;
  if (!yaml.empty()) c.randomize = knobs(yaml);
  return c;
}

// The robot's x after each of n full-speed-ahead steps.
std::vector<double> drive(RobotEnv& env, int n, float a1 = 0) {
  env.reset(7);
  std::vector<double> xs;
  for (int i = 0; i < n; ++i) {
    env.step({-1, {1, a1}});
    xs.push_back(env.sim().pose().x);
  }
  return xs;
}

std::string error_of(const std::string& yaml) {
  try {
    knobs(yaml);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Randomize, KeysParseValidateAndRoundTrip) {
  const Randomization r = knobs("{latency_s: [0, 0.1], action_delay_steps: 2, lidar_models: [360x360, 720x270], "
                                "imu_gyro_bias: [-0.01, 0.01]}");
  EXPECT_TRUE(r.any());
  EXPECT_EQ(*r[Knob::LatencyS], (Span{0, 0.1}));
  EXPECT_EQ(*r[Knob::ActionDelaySteps], (Span{2, 2}));
  ASSERT_EQ(r.lidar_models.size(), 2u);
  EXPECT_EQ(r.lidar_models[1], (LidarModel{720, 270}));
  EXPECT_FALSE(r[Knob::MassScale]);
  YAML::Node y(YAML::NodeType::Map);
  y["randomize"] = randomization_yaml(r);
  EXPECT_EQ(parse_randomization(YamlReader(YAML::Load(YAML::Dump(y)), "again.yaml"), "randomize"), r);
  EXPECT_EQ(randomization_text(r), "action_delay_steps=2, latency_s=[0, 0.1], imu_gyro_bias=[-0.01, 0.01], "
                                   "lidar_models=360x360,720x270");
  EXPECT_FALSE(Randomization{}.any());
  // Each mistake named with its key and what is wrong.
  EXPECT_NE(error_of("{latncy_s: 0.1}").find("unknown randomization 'latncy_s'"), std::string::npos);
  EXPECT_NE(error_of("{latency_s: 11}").find("randomize.latency_s': must be within [0, 10] s"), std::string::npos);
  EXPECT_NE(error_of("{mass_scale: [1.2, 0.8]}").find("lo must not exceed hi"), std::string::npos);
  EXPECT_NE(error_of("{action_delay_steps: 1.5}").find("action_delay_steps"), std::string::npos);
  EXPECT_NE(error_of("{lidar_models: [720y270]}").find("expected BEAMSxFOV_DEG"), std::string::npos);
  EXPECT_NE(error_of("{lidar_models: [720x400]}").find("(0, 360] degrees"), std::string::npos);
  EXPECT_NE(error_of("{wheel_gain_error: [1, 2, 3]}").find("expected a number or [lo, hi]"), std::string::npos);
  EXPECT_NE(error_of("[1]").find("expected a mapping"), std::string::npos);
  Randomization p;
  apply_perturbation("latency_s=0.2", "--perturb", p);
  EXPECT_EQ(*p[Knob::LatencyS], (Span{0.2, 0.2}));
  EXPECT_THROW(apply_perturbation("latency_s", "--perturb", p), InputError);
  EXPECT_THROW(apply_perturbation("speed=2", "--perturb", p), InputError);
}

TEST(Randomize, EachKnobDrawsFromItsOwnStreamPerEpisode) {
  const Scenario s = room();
  const Randomization a = knobs("{mass_scale: [0.5, 2]}");
  const Randomization b = knobs("{mass_scale: [0.5, 2], latency_s: [0, 0.3]}");
  std::set<double> seen;
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    const auto pa = draw_episode_perturbation(a, seed, *s.world, s.sensors.lidar);
    const auto pb = draw_episode_perturbation(b, seed, *s.world, s.sensors.lidar);
    EXPECT_EQ(pa.dynamics.mass_scale, pb.dynamics.mass_scale);  // another knob on changes nothing
    EXPECT_GE(pa.dynamics.mass_scale, 0.5);
    EXPECT_LE(pa.dynamics.mass_scale, 2.0);
    EXPECT_FALSE(pa.actuation);
    EXPECT_TRUE(pb.actuation);
    seen.insert(pa.dynamics.mass_scale);
  }
  EXPECT_EQ(seen.size(), 20u);
}

TEST(Randomize, AnActionDelayOfTwoStepsStartsTheRobotTwoStepsLater) {
  const Scenario s = room();
  RobotEnv nominal({s}, with("")), delayed({s}, with("{action_delay_steps: 2}"));
  const auto xn = drive(nominal, 8), xd = drive(delayed, 8);
  const double x0 = s.world->map.center_x(4);
  EXPECT_GT(xn[0] - x0, 1e-3);
  EXPECT_NEAR(xd[0], x0, 1e-4);
  EXPECT_NEAR(xd[1], x0, 1e-4);
  EXPECT_GT(xd[2] - x0, 1e-3);
  // Two steps late, the same motion (only the start is shifted).
  for (int i = 0; i + 2 < 8; ++i) EXPECT_NEAR(xd[static_cast<std::size_t>(i + 2)] - x0, xn[static_cast<std::size_t>(i)] - x0, 2e-3);
}

TEST(Randomize, ALatencyOfHalfAStepDelaysWithinTheStep) {
  const Scenario s = room();
  RobotEnv nominal({s}, with("")), late({s}, with("{latency_s: 0.06}"));  // 3 of the 5 physics steps
  const auto xn = drive(nominal, 3), xl = drive(late, 3);
  const double x0 = s.world->map.center_x(4);
  EXPECT_GT(xl[0] - x0, 1e-4);
  EXPECT_LT(xl[0] - x0, 0.6 * (xn[0] - x0));
  EXPECT_EQ(late.perturbation().delay_substeps, 3);
}

TEST(Randomize, WheelErrorsChangeTheDriveAndFoolTheOdometry) {
  const Scenario s = room();
  RobotEnv nominal({s}, with("")), gain({s}, with("{wheel_gain_error: 0.2}")), big({s}, with("{wheel_radius_error: 0.1}"));
  const double x0 = s.world->map.center_x(4);
  const double dn = drive(nominal, 20).back() - x0, dg = drive(gain, 20).back() - x0, db = drive(big, 20).back() - x0;
  EXPECT_NEAR(dg / dn, 1.2, 0.03);
  EXPECT_NEAR(db / dn, 1.1, 0.03);
  // The larger wheel drives farther than the odometry, which counts with the URDF's, believes.
  const double odom = big.perception().odometry().pose().x - x0;
  EXPECT_NEAR(odom / db, 1 / 1.1, 0.02);
  EXPECT_NEAR((nominal.perception().odometry().pose().x - x0) / dn, 1.0, 0.02);
  // A wider wheel base turns slower for the same command.
  RobotEnv wide({s}, with("{wheel_separation_error: 0.25}"));
  nominal.reset(7);
  wide.reset(7);
  for (int i = 0; i < 30; ++i) {
    nominal.step({-1, {-1, 0.3f}});
    wide.step({-1, {-1, 0.3f}});
  }
  EXPECT_NEAR(wide.sim().pose().yaw / nominal.sim().pose().yaw, 0.8, 0.05);
  // ... while its odometry, mixing with the URDF's separation, believes it turns as commanded.
  EXPECT_NEAR(wide.perception().odometry().pose().yaw / wide.sim().pose().yaw, 1.25, 0.08);
}

TEST(Randomize, WheelNoiseAndJitterAreDrawnPerStepAndRepeatable) {
  const Scenario s = room();
  RobotEnv a({s}, with("{wheel_speed_noise: 0.1, control_jitter_s: 0.04}")),
      b({s}, with("{wheel_speed_noise: 0.1, control_jitter_s: 0.04}")), nominal({s}, with(""));
  const auto xa = drive(a, 20), xb = drive(b, 20), xn = drive(nominal, 20);
  EXPECT_EQ(xa, xb);
  EXPECT_NE(xa, xn);
  EXPECT_EQ(a.perturbation().jitter_sigma_s, 0.04);
  // Some control step lasted other than 5 physics steps: time no longer steps by 0.1 s.
  EXPECT_GT(std::abs(a.sim().time() - 20 * 0.1), 1e-9);
  EXPECT_NEAR(nominal.sim().time(), 2.0, 1e-12);
}

TEST(Randomize, MassAndFrictionChangeTheDynamics) {
  const Scenario s = room();
  RobotEnv nominal({s}, with("")), heavy({s}, with("{mass_scale: 8}")), slippery({s}, with("{friction_scale: 0.05}"));
  const double x0 = s.world->map.center_x(4);
  const double dn = drive(nominal, 2).back() - x0, dh = drive(heavy, 2).back() - x0, ds = drive(slippery, 2).back() - x0;
  EXPECT_LT(dh, 0.97 * dn);  // the servos' torque limit binds
  EXPECT_LT(ds, 0.97 * dn);  // the wheels slip
  EXPECT_GT(dh, 0.0);
}

TEST(Randomize, ObstaclesRunFasterAtTheirSpeedScale) {
  const Scenario s = room("dynamic_obstacles:\n  - {radius: 0.1, speed_ratio: 0.5, waypoints: [[10, 2], [30, 2]], loop: true}\n");
  RobotEnv nominal({s}, with("")), fast({s}, with("{obstacle_speed_scale: 2}"));
  nominal.reset(7);
  fast.reset(7);
  for (int i = 0; i < 10; ++i) {
    nominal.step({-1, {-1, 0}});
    fast.step({-1, {-1, 0}});
  }
  const double start = s.world->map.center_x(10);
  EXPECT_NEAR(fast.sim().obstacle_poses()[0].x - start, 2 * (nominal.sim().obstacle_poses()[0].x - start), 1e-9);
}

TEST(Randomize, LidarRangeOffsetAndScaleShiftEveryReturn) {
  const Scenario s = room();
  RobotEnv nominal({s}, with("")), shifted({s}, with("{lidar_range_offset_m: 0.05, lidar_range_scale_error: 0.1}"));
  nominal.reset(7);
  shifted.reset(7);
  const auto& n = nominal.sensors().lidar().ranges;
  const auto& p = shifted.sensors().lidar().ranges;
  ASSERT_EQ(n.size(), p.size());
  int compared = 0;
  for (std::size_t i = 0; i < n.size(); ++i) {
    if (!std::isfinite(n[i]) || n[i] * 1.1 + 0.05 > 3.5) continue;
    EXPECT_NEAR(p[i], n[i] * 1.1 + 0.05, 1e-9) << i;
    ++compared;
  }
  EXPECT_GT(compared, 100);
}

TEST(Randomize, AnotherLidarModelAndAMountYawOffset) {
  const Scenario s = room();
  RobotEnv nominal({s}, with("")), hokuyo({s}, with("{lidar_models: 720x270}")), turned({s}, with("{lidar_yaw_offset_deg: 90}"));
  nominal.reset(7);
  hokuyo.reset(7);
  turned.reset(7);
  const LaserScan& h = hokuyo.sensors().lidar();
  ASSERT_EQ(h.ranges.size(), 720u);
  EXPECT_NEAR(h.angle_min, -135 * std::numbers::pi / 180, 1e-12);
  EXPECT_NEAR(h.angle_increment, 270.0 / 720 * std::numbers::pi / 180, 1e-12);
  // To the left: the Hokuyo's beam 600 and the LDS-01's beam 90 see the same wall.
  const auto& n = nominal.sensors().lidar().ranges;
  ASSERT_TRUE(std::isfinite(n[90]));
  EXPECT_NEAR(h.ranges[600], n[90], 1e-9);
  // The sectors behind, outside 270 degrees, read as far (nothing seen).
  const auto& names = hokuyo.spec().observation.names;
  const auto& obs = hokuyo.perception().state();
  std::size_t back = 0;
  while (back < names.size() && names[back] != "lidar_s12") ++back;  // of 24: 180-195 degrees
  ASSERT_LT(back, names.size());
  EXPECT_EQ(obs[back], 1.0);
  // With env.blind_sectors: map they read the room's walls there, as the LDS-01 does (within the
  // one-degree sampling: its beams at whole degrees, the map's rays at half degrees).
  RobotEnvConfig bc = with("{lidar_models: 720x270}");
  bc.state.blind_from_map = true;
  RobotEnv filled({s}, bc);
  filled.reset(7);
  const auto& f = filled.perception().state();
  const auto& lds = nominal.perception().state();
  for (std::size_t k = 9; k <= 14; ++k) {
    EXPECT_LT(f[k], 1.0) << k;
    EXPECT_NEAR(f[k], lds[k], 0.01) << k;
  }
  for (std::size_t k = 0; k < 24; ++k) {
    if (k < 9 || k > 14) {
      EXPECT_EQ(f[k], obs[k]) << k;
    }
  }
  // The lidar turned 90 degrees left on its mount: its beam i looks where the URDF's beam i + 90 does.
  const auto& t = turned.sensors().lidar().ranges;
  for (std::size_t i = 0; i < 360; i += 7)
    if (std::isfinite(n[(i + 90) % 360])) {
      EXPECT_NEAR(t[i], n[(i + 90) % 360], 1e-6) << i;
    }
}

TEST(Randomize, DropoutBurstsBlankARunOfBeams) {
  const Scenario s = room();
  RobotEnv nominal({s}, with("")), bursts({s}, with("{lidar_burst_prob: 1, lidar_burst_beams: 12}"));
  nominal.reset(7);
  bursts.reset(7);
  auto none = [](const std::vector<double>& r) {
    int k = 0;
    for (double x : r) k += !std::isfinite(x);
    return k;
  };
  const auto& p = bursts.sensors().lidar().ranges;
  EXPECT_EQ(none(p) - none(nominal.sensors().lidar().ranges), 12 - 0) << "in a closed room every beam returns but the burst's";
  std::size_t first = 0;
  while (std::isfinite(p[first])) ++first;
  for (std::size_t i = 0; i < 12; ++i) EXPECT_FALSE(std::isfinite(p[(first + i) % p.size()]));
}

TEST(Randomize, AnImuBiasShowsAtRest) {
  const Scenario s = room();
  RobotEnv biased({s}, with("{imu_gyro_bias: 0.02, imu_accel_bias: -0.3}"));
  biased.reset(7);
  EXPECT_NEAR(biased.sensors().imu().angular_velocity.z(), 0.02, 1e-6);
  EXPECT_NEAR(biased.sensors().imu().linear_acceleration.z(), 9.80665 - 0.3, 1e-3);
  biased.step({-1, {-1, 0}});  // at rest: the command stops
  EXPECT_NEAR(biased.sensors().imu_mean().angular_velocity.z(), 0.02, 1e-3);
}

TEST(Randomize, ARandomizedRunRepeatsItself) {
  const Scenario s = room("dynamic_obstacles:\n  - {radius: 0.1, speed_ratio: 0.5, waypoints: [[10, 2], [10, 9]], loop: true}\n");
  const std::string all = "{action_delay_steps: [0, 2], latency_s: [0, 0.05], control_jitter_s: 0.02, wheel_speed_noise: 0.05, "
                          "wheel_gain_error: [-0.05, 0.05], wheel_radius_error: [-0.02, 0.02], wheel_separation_error: [-0.05, 0.05], "
                          "mass_scale: [0.8, 1.2], friction_scale: [0.7, 1.3], lidar_range_offset_m: [-0.02, 0.02], "
                          "lidar_range_scale_error: [-0.02, 0.02], lidar_burst_prob: 0.2, lidar_yaw_offset_deg: [-3, 3], "
                          "imu_gyro_bias: [-0.01, 0.01], imu_accel_bias: [-0.1, 0.1], obstacle_speed_scale: [0.5, 1.5], "
                          "lidar_models: [360x360, 720x270]}";
  auto trace = [&](std::uint64_t seed) {
    RobotEnv env({s}, with(all));
    std::vector<float> out;
    env.reset(seed);
    for (int i = 0; i < 40 && !env.done(); ++i) {
      const TimeStep ts = env.step({-1, {0.8f, 0.2f * std::sin(0.3f * static_cast<float>(i))}});
      out.insert(out.end(), ts.obs->begin(), ts.obs->end());
    }
    return out;
  };
  EXPECT_EQ(trace(3), trace(3));
  EXPECT_NE(trace(3), trace(4));
}

}  // namespace rlnav
