#pragma once
// The physics tier's environment (docs/environments.md#the-physics-tier): the Bullet Burger driven
// through its sensors and fusion, on the Env interface. It owns the order of everything at
// reset (sim -> sensors -> perception -> task) and at each step (command -> physics substeps
// with IMU sampling -> sensing -> fusion -> reward and termination).
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/rng.hpp"
#include "sim/env/env.hpp"
#include "sim/env/nav_task.hpp"
#include "sim/env/randomize.hpp"
#include "sim/env/safety_filter.hpp"
#include "sim/fusion/pipeline.hpp"
#include "sim/physics/physics_sim.hpp"
#include "sim/robot/footprint.hpp"
#include "sim/sensors/sensors.hpp"

namespace rlnav {

// One world as the physics tier needs it, loaded and validated once: the world, its robot and
// its sensor configuration (every check `rlnav sense` makes).
struct Scenario {
  std::shared_ptr<const World> world;
  std::shared_ptr<const RobotModel> robot;
  SensorConfig sensors;
};
// Robots loaded so far, by the URDF's canonical path: worlds naming the same robot share one model
// (a pool of 100 generated worlds loaded the Burger, meshes and all, 100 times).
using RobotCache = std::map<std::string, std::shared_ptr<const RobotModel>>;
Scenario load_scenario(const std::string& world_file, const std::string& robot_override = {},
                       const std::vector<std::string>& package_path = {}, RobotCache* robots = nullptr);

// Routes keep the footprint this far off the walls (on 0.25 m cells: off the cells next to a wall):
// they are planned on the map inflated by the footprint's radius plus this.
inline constexpr double kPlanClearanceM = 0.05;

struct RobotEnvConfig {
  NavTaskConfig task;
  StateVectorConfig state;
  StartConfig starts;
  // Action a in [-1, 1]^2: v = v_max (a0 + 1) / 2 (forward only, as peers drive), or
  // v = v_max a0 with reverse; omega = omega_max a1; then the drive's wheel-speed diamond.
  bool reverse = false;
  // The route's next point as an observation (a planner's subgoal, from the known map and the
  // EKF pose): its distance / ahead and bearing sin, cos in the robot frame.
  bool route_hint = true;
  double route_ahead_m = 0.75;
  // How each lidar sector changed over the last 0.5 s (5 steps), x 20, clamped to [-1, 1]: a
  // single scan cannot tell which way the moving obstacle goes.
  bool lidar_motion = false;
  SafetyConfig safety;          // radius_m is set from the robot's footprint
  bool filter = false;
  // The filter may replace a command by a reverse one although the action box drives forward only.
  bool filter_reverse = false;
  PhysicsOptions physics;
  // The EKF's pose from odometry and gyro alone (default), or corrected by the scan matched to the
  // known map each step (docs/environments.md#localization-on-the-map).
  LocalizationConfig localization;
  // Drawn per episode from its seed; nothing by default (docs/environments.md#domain-randomization).
  Randomization randomize;
};

// A world per episode, built when the episode starts (generated worlds): the scenario of an episode
// seed at a curriculum level (-1: the whole distribution).
using ScenarioDraw = std::function<Scenario(std::uint64_t episode_seed, int level)>;

class RobotEnv final : public Env {
 public:
  // Several scenarios: each episode's seed picks one (training on a list of worlds). They must
  // give the same observation.
  RobotEnv(std::vector<Scenario> scenarios, RobotEnvConfig cfg);
  // Each reset draws its episode's world; until the first, the world of probe_seed stands. Every
  // world must give the same observation as the first.
  RobotEnv(ScenarioDraw draw, std::uint64_t probe_seed, RobotEnvConfig cfg);
  ~RobotEnv() override;

  const EnvSpec& spec() const override { return spec_; }
  TimeStep reset(std::uint64_t episode_seed) override;
  TimeStep step(const EnvAction& a) override;
  void set_filter(bool on) { cfg_.filter = on; }
  // The randomizations the next resets draw from (rlnav eval --perturb).
  void set_randomization(Randomization r) { cfg_.randomize = std::move(r); }
  // What this episode's draw changed (nominal when nothing is randomized).
  const EpisodePerturbation& perturbation() const { return pert_; }
  // The lidar this episode really has: env.randomize's model (beams, field of view) on its true
  // mount (the yaw offset), else the configured one where scene_info() says. Ground truth for
  // recordings; the robot's software (planners, filter) knows only scene_info()'s.
  LidarConfig true_lidar() const;
  Eigen::Isometry3d true_lidar_mount() const;
  // The curriculum level the next resets draw their worlds at (drawn worlds only; -1: the whole
  // distribution, the default).
  void set_level(int level) { level_ = level; }
  // Pure pursuit along the episode's A* route from the ground-truth pose (a privileged teacher).
  bool expert_action(EnvAction& out) override;
  void scene(SceneState& out) const override;
  // The free space's shortest path to the goal disk (AnyAngle), not the route: SPL's reference.
  double reference_length_m() const override { return bound_m_; }
  double reference_time_s() const override { return bound_m_ / limits().v_max; }
  double route_length_m() const { return route_m_; }  // the planning map's route to the goal cell
  bool done() const override { return done_; }
  const World& world() const;
  const SceneInfo& scene_info() const override;

  // Episode starts: the world's by default; place() puts the robot at a pose at rest (tests,
  // Python's sensor studies) without stepping time.
  TimeStep place(const PlanarPose& pose);
  const Scenario& scenario() const;
  const PhysicsSim& sim() const;
  // The drive limits of the current world's robot (options_for_robot).
  const DiffDriveLimits& limits() const { return sim().options().limits; }
  const SensorSuite& sensors() const;
  const Perception& perception() const;
  const SafetyFilter& safety() const;
  const RobotEnvConfig& config() const { return cfg_; }
  PlanarPose goal() const { return {goal_x_, goal_y_, 0}; }
  const std::vector<PlanarPose>& route() const { return route_; }  // metres, start to goal
  RewardTerms last_reward() const { return terms_; }
  int steps() const { return steps_; }  // control steps of this episode so far
  // Command for an action, before the drive's limits.
  void command_of(const std::vector<float>& a, double& v, double& omega) const;
  std::vector<float> action_of(double v, double omega) const;  // the inverse, clipped to the box

 private:
  struct Rig;
  std::unique_ptr<Rig> build_rig(Scenario s) const;
  void check_rig(const Rig& r) const;  // the same observation and control step as the first world's
  void init();
  void begin_episode(const PlanarPose& start, CellXY goal_cell, std::uint64_t sensor_seed);
  void actuate(double v, double omega);  // one control step through the perturbed actuation
  TimeStep observe();
  bool command_safe(double v, double omega) const;
  void update_filter_points();

  std::vector<std::unique_ptr<Rig>> rigs_;
  ScenarioDraw draw_;  // set: rigs_ holds the current episode's world alone
  int level_ = -1;
  RobotEnvConfig cfg_;
  EnvSpec spec_;
  NavTask task_;
  int k_ = 0;  // the rig of this episode
  std::vector<float> obs_;
  std::vector<std::vector<float>> sector_history_;  // ring of the last lidar_motion_steps sector vectors
  std::size_t history_i_ = 0;
  CellXY goal_cell_;
  double goal_x_ = 0, goal_y_ = 0;
  double route_m_ = 0;  // the shaping potential's origin
  double bound_m_ = 0;
  std::vector<PlanarPose> route_;
  std::size_t route_i_ = 0;
  int steps_ = 0;
  double path_m_ = 0;
  bool done_ = true;
  RewardTerms terms_;
  EpisodePerturbation pert_;
  Rng pert_rng_;                                    // per-step draws (jitter, wheel noise)
  std::vector<std::pair<double, double>> issued_;   // this episode's commands, for the delays (actuation, filter)
};

}  // namespace rlnav
