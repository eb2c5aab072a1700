#include "sim/env/robot_env.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <numbers>

#include "core/error.hpp"
#include "sim/control/pure_pursuit.hpp"
#include "sim/plan/any_angle.hpp"
#include "sim/plan/astar.hpp"
#include "sim/robot/footprint.hpp"

namespace rlnav {

namespace {

// A point given in the robot frame, in the world frame of the robot's pose p.
void robot_to_world(const PlanarPose& p, double rx, double ry, double& wx, double& wy) {
  wx = p.x + std::cos(p.yaw) * rx - std::sin(p.yaw) * ry;
  wy = p.y + std::sin(p.yaw) * rx + std::cos(p.yaw) * ry;
}

bool unit_interval(const std::string& n) {
  return n.rfind("lidar_s", 0) == 0 || n.rfind("us_", 0) == 0 || n == "goal_dist" || n == "route_dist";
}

}  // namespace

Scenario load_scenario(const std::string& world_file, const std::string& robot_override,
                       const std::vector<std::string>& package_path_opt, RobotCache* robots) {
  Scenario s;
  s.world = load_world(world_file);
  const std::string urdf = robot_override.empty() ? s.world->robot : robot_override;
  std::error_code ec;
  const std::string key = urdf.empty() ? "" : std::filesystem::weakly_canonical(urdf, ec).string();
  if (robots && !key.empty() && !ec) {
    std::shared_ptr<const RobotModel>& cached = (*robots)[key];
    if (!cached) cached = load_world_robot(*s.world, robot_override, package_path_opt);
    s.robot = cached;
  } else {
    s.robot = load_world_robot(*s.world, robot_override, package_path_opt);
  }
  s.sensors = load_sensor_config(world_file);
  // What SensorSuite checks (frames on the robot's base, the IMU rate), now, with the file named.
  PhysicsSim probe(s.world, s.robot);
  try {
    SensorSuite check(probe, s.sensors, 0);
  } catch (const InputError& e) {
    throw InputError(world_file + ": sensors: " + e.what());
  }
  return s;
}

struct RobotEnv::Rig {
  Scenario sc;
  GridMap plan;                    // inflated by the footprint
  std::vector<double> clearance;   // per cell, of the raw map
  StartSampler starts;             // random pairs
  std::unique_ptr<PhysicsSim> sim;
  std::unique_ptr<SensorSuite> sensors;
  std::unique_ptr<Perception> perception;
  std::unique_ptr<SafetyFilter> safety;
  GeodesicField field;             // to this episode's goal
  GeodesicField world_field;       // to the world's goal (kept: most episodes use it)
  AnyAngle free_space;             // of the raw map, for the lower bound
  Eigen::Isometry3d X_RS = Eigen::Isometry3d::Identity();  // lidar in the robot frame
  SceneInfo info;
};

// No driver can reach the goal disk on a shorter path than a point through the free cells.
// +inf where the goal cannot be reached (a pose put by place()).
static double lower_bound(const AnyAngle& free_space, const World& w, double sx, double sy, double gx, double gy) {
  return to_goal_disk_m(free_space.shortest_m(sx, sy, gx, gy), w.goal_radius);
}

std::unique_ptr<RobotEnv::Rig> RobotEnv::build_rig(Scenario s) const {
  auto rig = std::make_unique<Rig>();
  rig->sc = std::move(s);
  const World& w = *rig->sc.world;
  const double radius = footprint_radius(*rig->sc.robot);
  rig->plan = inflate(w.map, radius + kPlanClearanceM);
  // Inflation must not close the world's start or goal: plan on the raw map then.
  if (!rig->plan.free(w.start) || !rig->plan.free(w.goal) ||
      !std::isfinite(distance_field(rig->plan, w.goal)[static_cast<std::size_t>(w.map.index(w.start))]))
    rig->plan = w.map;
  rig->clearance = clearance_field(w.map, std::max(cfg_.starts.clearance_m, radius) + w.map.resolution);
  // The drive limits are the robot's own (a Waffle is faster than a Burger and turns slower).
  rig->sim = std::make_unique<PhysicsSim>(rig->sc.world, rig->sc.robot, options_for_robot(*rig->sc.robot, cfg_.physics));
  rig->sensors = std::make_unique<SensorSuite>(*rig->sim, rig->sc.sensors, 0);
  rig->perception = std::make_unique<Perception>(*rig->sensors, *rig->sim, cfg_.state, cfg_.localization);
  SafetyConfig sc = cfg_.safety;
  sc.radius_m = radius;
  footprint_box(*rig->sc.robot, sc.x_min, sc.x_max, sc.y_min, sc.y_max);
  rig->safety = std::make_unique<SafetyFilter>(w.map, sc, rig->sim->options().limits);
  rig->world_field = GeodesicField(rig->plan, w.goal);
  rig->free_space = AnyAngle(w.map);
  rig->X_RS = rig->sc.robot->X_RL.at(rig->sc.sensors.lidar.frame);
  rig->info.world = rig->sc.world;
  rig->info.robot = rig->sc.robot;
  rig->info.lidar = &rig->sc.sensors.lidar;
  rig->info.lidar_mount = rig->X_RS;
  rig->starts = StartSampler(w, rig->plan, rig->clearance, cfg_.starts);
  return rig;
}

void RobotEnv::check_rig(const Rig& r) const {
  const Rig& first = *rigs_.front();
  if (r.perception->names() != first.perception->names())
    throw InputError(r.sc.world->file + ": its sensors give another state vector than " + first.sc.world->file);
  if (std::abs(first.sc.world->control_dt - r.sc.world->control_dt) > 1e-12)
    throw InputError(r.sc.world->file + ": physics.control_dt differs from the other worlds'");
}

RobotEnv::RobotEnv(std::vector<Scenario> scenarios, RobotEnvConfig cfg) : cfg_(std::move(cfg)), task_(cfg_.task) {
  RLNAV_CHECK(!scenarios.empty());
  for (Scenario& s : scenarios) {
    rigs_.push_back(build_rig(std::move(s)));
    check_rig(*rigs_.back());
  }
  init();
}

RobotEnv::RobotEnv(ScenarioDraw draw, std::uint64_t probe_seed, RobotEnvConfig cfg)
    : draw_(std::move(draw)), cfg_(std::move(cfg)), task_(cfg_.task) {
  RLNAV_CHECK(draw_);
  rigs_.push_back(build_rig(draw_(probe_seed, -1)));
  init();
}

void RobotEnv::init() {
  const auto& names0 = rigs_.front()->perception->names();
  goal_cell_ = rigs_.front()->sc.world->goal;
  {
    const World& w0 = *rigs_.front()->sc.world;
    const double sx = w0.map.center_x(w0.start.x), sy = w0.map.center_y(w0.start.y);
    route_m_ = rigs_.front()->world_field.at(sx, sy);
    bound_m_ = lower_bound(rigs_.front()->free_space, w0, sx, sy, w0.map.center_x(w0.goal.x), w0.map.center_y(w0.goal.y));
  }
  spec_.tier = Tier::Physics;
  spec_.observation.names = names0;
  if (cfg_.route_hint) spec_.observation.names.insert(spec_.observation.names.end(), {"route_dist", "route_sin", "route_cos"});
  if (cfg_.lidar_motion) {
    if (!cfg_.state.lidar) throw InputError("env.lidar_motion: needs the lidar sectors in the state");
    for (int k = 0; k < cfg_.state.lidar_sectors; ++k) {
      char b[32];
      std::snprintf(b, sizeof b, "lidar_d%02d", k);
      spec_.observation.names.push_back(b);
    }
  }
  for (const auto& n : spec_.observation.names) {
    spec_.observation.low.push_back(unit_interval(n) ? 0.0f : -1.0f);
    spec_.observation.high.push_back(1.0f);
  }
  spec_.action.names = {"v", "omega"};
  spec_.action.low = {-1.0f, -1.0f};
  spec_.action.high = {1.0f, 1.0f};
  spec_.control_dt = rigs_.front()->sc.world->control_dt;
}

RobotEnv::~RobotEnv() = default;

const World& RobotEnv::world() const { return *rigs_[static_cast<std::size_t>(k_)]->sc.world; }
const SceneInfo& RobotEnv::scene_info() const { return rigs_[static_cast<std::size_t>(k_)]->info; }

LidarConfig RobotEnv::true_lidar() const {
  return perturbed_lidar(rigs_[static_cast<std::size_t>(k_)]->sc.sensors.lidar, pert_.sensors);
}

Eigen::Isometry3d RobotEnv::true_lidar_mount() const {
  return rigs_[static_cast<std::size_t>(k_)]->X_RS * perturbed_mount_turn(pert_.sensors);
}
const Scenario& RobotEnv::scenario() const { return rigs_[static_cast<std::size_t>(k_)]->sc; }
const PhysicsSim& RobotEnv::sim() const { return *rigs_[static_cast<std::size_t>(k_)]->sim; }
const SensorSuite& RobotEnv::sensors() const { return *rigs_[static_cast<std::size_t>(k_)]->sensors; }
const Perception& RobotEnv::perception() const { return *rigs_[static_cast<std::size_t>(k_)]->perception; }
const SafetyFilter& RobotEnv::safety() const { return *rigs_[static_cast<std::size_t>(k_)]->safety; }

void RobotEnv::command_of(const std::vector<float>& a, double& v, double& omega) const {
  box_to_command(a, cfg_.reverse, limits(), v, omega);
}

std::vector<float> RobotEnv::action_of(double v, double omega) const {
  return command_to_box(v, omega, cfg_.reverse, limits());
}

void RobotEnv::begin_episode(const PlanarPose& start, CellXY goal_cell, std::uint64_t sensor_seed) {
  Rig& R = *rigs_[static_cast<std::size_t>(k_)];
  const World& w = *R.sc.world;
  if (!(goal_cell == R.world_field.goal())) R.field = GeodesicField(R.plan, goal_cell);
  else R.field = R.world_field;
  goal_cell_ = goal_cell;
  goal_x_ = w.map.center_x(goal_cell.x);
  goal_y_ = w.map.center_y(goal_cell.y);
  R.sim->set_dynamics(pert_.dynamics);
  R.sim->reset(start);
  R.sensors->reset(sensor_seed, pert_.sensors);
  R.perception->set_goal(goal_x_, goal_y_);
  R.perception->reset(start, pert_.odom_radius_scale, pert_.odom_separation_scale);
  issued_.clear();
  route_m_ = R.field.at(start.x, start.y);
  bound_m_ = lower_bound(R.free_space, w, start.x, start.y, goal_x_, goal_y_);
  route_.clear();
  for (CellXY c : R.field.route(w.map.cell_at(start.x, start.y))) route_.push_back({w.map.center_x(c.x), w.map.center_y(c.y), 0});
  if (!route_.empty()) route_.front() = start;
  route_i_ = 0;
  sector_history_.clear();
  history_i_ = 0;
  steps_ = 0;
  path_m_ = 0;
  done_ = false;
  terms_ = {};
  update_filter_points();
}

TimeStep RobotEnv::reset(std::uint64_t episode_seed) {
  Rng rng(episode_seed, "robot_env.episode");
  if (draw_) {
    std::unique_ptr<Rig> next = build_rig(draw_(episode_seed, level_));
    check_rig(*next);
    rigs_.front() = std::move(next);
  }
  k_ = rigs_.size() > 1 ? static_cast<int>(rng.below(rigs_.size())) : 0;
  Rig& R = *rigs_[static_cast<std::size_t>(k_)];
  const World& w = *R.sc.world;
  const GridMap& m = w.map;
  PlanarPose start{m.center_x(w.start.x), m.center_y(w.start.y), w.start_yaw};
  CellXY goal = w.goal;
  if (cfg_.starts.random) {
    std::vector<StartSampler::Disc> obstacles;
    for (std::size_t o = 0; o < w.dynamic_obstacles.size(); ++o) {
      const PlanarPose p = R.sim->obstacle_paths()[o].at(0.0);
      obstacles.push_back({p.x, p.y, w.dynamic_obstacles[o].radius});
    }
    R.starts.sample(rng, obstacles, R.safety->config().radius_m + 0.2, start, goal);
  }
  pert_ = cfg_.randomize.any() ? draw_episode_perturbation(cfg_.randomize, episode_seed, w, R.sc.sensors.lidar)
                               : EpisodePerturbation{};
  pert_rng_ = Rng(episode_seed, "robot_env.randomize.steps");
  begin_episode(start, goal, derive_seed(episode_seed, "robot_env.sensors"));
  return observe();
}

TimeStep RobotEnv::place(const PlanarPose& pose) {
  Rig& R = *rigs_[static_cast<std::size_t>(k_)];
  RLNAV_CHECK(R.sc.world->map.free(R.sc.world->map.cell_at(pose.x, pose.y)));
  pert_ = {};
  begin_episode(pose, goal_cell_, 0);
  return observe();
}

void RobotEnv::update_filter_points() {
  Rig& R = *rigs_[static_cast<std::size_t>(k_)];
  const LaserScan& s = R.sensors->lidar();
  const PlanarPose est = R.perception->ekf().pose();
  const SafetyConfig& c = R.safety->config();
  const double reach = limits().v_max * c.horizon_s + c.radius_m + c.margin_m +
                       c.obstacle_speed * (c.horizon_s + c.lead_s) + limits().v_max * c.delay_s + 0.1;
  double ox, oy;
  robot_to_world(est, R.X_RS.translation().x(), R.X_RS.translation().y(), ox, oy);
  const double yaw0 = est.yaw + planar_from_3d(R.X_RS).yaw + R.perception->lidar_yaw_correction();
  // Every return counts: the scan is measured from the robot, so it stays right where the pose
  // estimate has drifted from the map (centimetres over a long episode). Returns no known wall
  // explains may be the moving obstacle, and are given room for its motion.
  std::vector<double> walls, moving;
  for (std::size_t i = 0; i < s.ranges.size(); ++i) {
    const double r = s.ranges[i];
    if (!std::isfinite(r) || r <= 0 || r > reach) continue;
    const double a = yaw0 + s.angle_min + static_cast<double>(i) * s.angle_increment;
    const double px = ox + r * std::cos(a), py = oy + r * std::sin(a);
    auto& to = R.safety->wall_distance(px, py, 0.08) < 0.08 ? walls : moving;
    // Beams 1 degree apart put returns millimetres apart up close: keep one every 2 cm.
    const std::size_t n = to.size();
    if (n >= 2 && (to[n - 2] - px) * (to[n - 2] - px) + (to[n - 1] - py) * (to[n - 1] - py) < 0.02 * 0.02) continue;
    to.push_back(px);
    to.push_back(py);
  }
  // The sonars see what is nearer than the lidar's 0.12 m minimum range (the chassis' front is
  // 0.07 m ahead of the lidar): each echo is a point on its cone's axis.
  for (const RangeReading& u : R.sensors->ultrasonic()) {
    if (!std::isfinite(u.range) || u.range > reach) continue;
    const Eigen::Vector3d o = R.sc.robot->X_RL.at(u.frame).translation();
    double sx, sy;
    robot_to_world(est, o.x(), o.y(), sx, sy);
    const double r = std::max(u.range, 0.0), a = est.yaw + u.yaw_in_base;
    walls.push_back(sx + r * std::cos(a));
    walls.push_back(sy + r * std::sin(a));
  }
  R.safety->set_points(std::move(walls), std::move(moving));
}

void RobotEnv::actuate(double v, double omega) {
  Rig& R = *rigs_[static_cast<std::size_t>(k_)];
  const int S = R.sc.world->substeps;
  StepActuation a;
  // A command issued D physics steps ago reaches the wheels now: within this control step, the
  // one of ceil(D / S) steps ago for the first D mod S substeps, then the one of floor(D / S).
  // step() has appended this one, (v, omega), to issued_.
  RLNAV_CHECK((!issued_.empty() && issued_.back() == std::pair<double, double>{v, omega}));
  const long long t = static_cast<long long>(issued_.size()) - 1;
  const long long q = pert_.delay_substeps / S;
  auto issued = [&](long long i) { return i >= 0 ? issued_[static_cast<std::size_t>(i)] : std::pair<double, double>{0, 0}; };
  const auto late = issued(t - q), early = issued(t - q - 1);
  a.early_substeps = pert_.delay_substeps % S;
  a.early_v = early.first;
  a.early_omega = early.second;
  if (pert_.jitter_sigma_s > 0) {
    const double dt = R.sc.world->physics_dt;
    const long long extra = std::llround(std::clamp(pert_rng_.normal(0, pert_.jitter_sigma_s), -1.0, 1.0) / dt);
    a.substeps = static_cast<int>(std::max<long long>(1, S + extra));
  }
  a.gain_left = pert_.gain_left;
  a.gain_right = pert_.gain_right;
  a.turn_scale = pert_.turn_scale;
  if (pert_.wheel_noise > 0) {
    a.gain_left *= 1 + pert_rng_.normal(0, pert_.wheel_noise);
    a.gain_right *= 1 + pert_rng_.normal(0, pert_.wheel_noise);
  }
  R.sim->step(late.first, late.second, R.sensors.get(), &a);
}

bool RobotEnv::command_safe(double v, double omega) const {
  const Rig& R = *rigs_[static_cast<std::size_t>(k_)];
  return R.safety->safe(R.perception->ekf().pose(), R.sim->drive().v(), R.sim->drive().omega(), v, omega);
}

TimeStep RobotEnv::step(const EnvAction& a) {
  RLNAV_CHECK(!done_);
  if (a.value.size() != 2) throw InputError("action: expected 2 values (v, omega in [-1, 1]), got " + std::to_string(a.value.size()));
  if (!std::isfinite(a.value[0]) || !std::isfinite(a.value[1])) throw InputError("action: not finite");
  Rig& R = *rigs_[static_cast<std::size_t>(k_)];
  const World& w = *R.sc.world;
  StepInfo info;
  double v, omega;
  command_of(a.value, v, omega);
  R.sim->drive().limit(v, omega);
  if (const double d = R.safety->config().delay_s; d > 0) {
    // Under a delay d the wheels still drive, from now on, the commands sent in the last d
    // seconds (the oldest for what remains of its period); before the episode: at rest.
    const double T = w.control_dt;
    const int J = static_cast<int>(std::ceil(d / T - 1e-9));
    std::vector<PendingCommand> pending;
    for (int j = J; j >= 1; --j) {
      const long long at = static_cast<long long>(issued_.size()) - j;
      const auto c = at >= 0 ? issued_[static_cast<std::size_t>(at)] : std::pair<double, double>{0, 0};
      pending.push_back({c.first, c.second, j == J ? d - (J - 1) * T : T});
    }
    R.safety->set_pending(std::move(pending));
  }
  if (!command_safe(v, omega)) {
    info.illegal = true;
    if (cfg_.filter) {
      R.safety->nearest_safe(R.perception->ekf().pose(), R.sim->drive(), {cfg_.reverse, cfg_.filter_reverse && !cfg_.reverse},
                             v, omega);
      info.filtered = true;
    }
  }
  if (pert_.actuation || R.safety->config().delay_s > 0) issued_.emplace_back(v, omega);
  const PlanarPose from = R.sim->pose();
  const double t_before = R.sim->time();
  if (pert_.actuation) actuate(v, omega);
  else R.sim->step(v, omega, R.sensors.get());
  ++steps_;
  if (R.sim->diverged()) {
    // The last good observation stands; nothing non-finite reaches a learner.
    done_ = true;
    TimeStep ts;
    ts.obs = &obs_;
    ts.truncated = true;
    info.outcome = Outcome::Diverged;
    info.steps = steps_;
    info.path_m = path_m_;
    info.time_s = steps_ * w.control_dt;
    info.executed = {static_cast<float>(v), static_cast<float>(omega)};
    ts.info = std::move(info);
    terms_ = {};
    return ts;
  }
  R.sensors->sense();
  // A jittered step is timed by the robot's clock (ROS stamps its messages); only the policy acts
  // at an unsteady rate.
  R.perception->update(v, omega, pert_.jitter_sigma_s > 0 ? R.sim->time() - t_before : 0.0);
  update_filter_points();
  const PlanarPose to = R.sim->pose();
  path_m_ += std::hypot(to.x - from.x, to.y - from.y);
  bool terminated = false, truncated = false;
  Outcome outcome = Outcome::None;
  const ContactKind contact = R.sim->contacts().kind();
  if (contact == ContactKind::Obstacle) outcome = Outcome::Obstacle;
  else if (contact == ContactKind::Wall) outcome = Outcome::Wall;
  else if (std::hypot(to.x - goal_x_, to.y - goal_y_) <= w.goal_radius) outcome = Outcome::Goal;
  terminated = outcome != Outcome::None;
  const long long limit = static_cast<long long>(std::ceil(w.time_limit() / w.control_dt - 1e-9));
  if (!terminated && steps_ >= limit) {
    outcome = Outcome::TimeLimit;
    truncated = true;
  }
  double nearest = 1e9;
  for (double r : R.sensors->lidar().ranges)
    if (std::isfinite(r) && r > 0) nearest = std::min(nearest, r);
  double rx, ry;
  R.field.lookahead(to.x, to.y, cfg_.route_ahead_m, rx, ry);
  terms_ = task_.reward(R.field, from, to, outcome, w.control_dt, nearest, std::atan2(ry - to.y, rx - to.x),
                        route_m_);
  done_ = terminated || truncated;
  TimeStep ts = observe();
  ts.reward = terms_.total();
  ts.terminated = terminated;
  ts.truncated = truncated;
  info.outcome = outcome;
  info.steps = steps_;
  info.path_m = path_m_;
  info.time_s = ts.info.time_s;
  info.executed = {static_cast<float>(v), static_cast<float>(omega)};
  ts.info = std::move(info);
  return ts;
}

TimeStep RobotEnv::observe() {
  const Rig& R = *rigs_[static_cast<std::size_t>(k_)];
  const std::vector<double>& st = R.perception->state();
  obs_.resize(spec_.observation.names.size());
  for (std::size_t i = 0; i < st.size(); ++i) obs_[i] = static_cast<float>(st[i]);
  if (cfg_.route_hint) {
    const PlanarPose e = R.perception->ekf().pose();
    double px, py;
    R.field.lookahead(e.x, e.y, cfg_.route_ahead_m, px, py);
    const double b = std::atan2(py - e.y, px - e.x) - e.yaw;
    obs_[st.size()] = static_cast<float>(std::hypot(px - e.x, py - e.y) / (cfg_.route_ahead_m + R.sc.world->map.resolution * 2));
    obs_[st.size() + 1] = static_cast<float>(std::sin(b));
    obs_[st.size() + 2] = static_cast<float>(std::cos(b));
  }
  if (cfg_.lidar_motion) {
    constexpr std::size_t kSteps = 5;
    const std::size_t K = static_cast<std::size_t>(cfg_.state.lidar_sectors), at = obs_.size() - K;
    std::vector<float> now(obs_.begin(), obs_.begin() + static_cast<std::ptrdiff_t>(K));
    if (sector_history_.empty()) sector_history_.assign(kSteps, now);
    const std::vector<float>& old = sector_history_[history_i_];
    for (std::size_t k = 0; k < K; ++k) obs_[at + k] = std::clamp(20.0f * (now[k] - old[k]), -1.0f, 1.0f);
    sector_history_[history_i_] = std::move(now);
    history_i_ = (history_i_ + 1) % kSteps;
  }
  for (std::size_t i = 0; i < obs_.size(); ++i) {
    // A non-finite estimate would poison a learner: clamp and keep finite.
    if (!std::isfinite(obs_[i])) obs_[i] = 0.0f;
    obs_[i] = std::clamp(obs_[i], spec_.observation.low[i], spec_.observation.high[i]);
  }
  TimeStep ts;
  ts.obs = &obs_;
  ts.info.steps = steps_;
  ts.info.path_m = path_m_;
  ts.info.time_s = steps_ * R.sc.world->control_dt;
  return ts;
}

bool RobotEnv::expert_action(EnvAction& out) {
  if (done_ || route_.empty()) return false;
  double v = 0, omega = 0;
  pure_pursuit(sim().pose(), route_, route_i_, limits(), PursuitConfig{}, v, omega);  // on ground truth: a teacher
  out.index = -1;
  out.value = action_of(v, omega);
  return true;
}

void RobotEnv::scene(SceneState& out) const {
  out.robot = sim().pose();
  out.obstacles = sim().obstacle_poses();
}

}  // namespace rlnav
