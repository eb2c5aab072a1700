#include "experiments/run/planner.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/error.hpp"
#include "core/fs.hpp"
#include "core/text.hpp"
#include "sim/plan/costmap.hpp"
#include "sim/robot/footprint.hpp"

namespace rlnav::exp {

const std::vector<std::string>& planner_names() {
  static const std::vector<std::string> n = {"dwa", "pure_pursuit"};
  return n;
}

void scan_points(const RobotEnv& env, std::vector<Eigen::Vector2d>& out) {
  out.clear();
  const LaserScan& s = env.sensors().lidar();
  // The URDF's fixed frames, turned by the mount's yaw error as calibrated on the map (if at all).
  const PlanarPose m = planar_from_3d(env.scene_info().lidar_mount);
  const double yaw = m.yaw + env.perception().lidar_yaw_correction();
  for (std::size_t i = 0; i < s.ranges.size(); ++i) {
    const double r = s.ranges[i];
    if (!std::isfinite(r) || r < s.range_min || r <= 0) continue;  // no return
    const double a = yaw + s.angle_min + s.angle_increment * static_cast<double>(i);
    out.emplace_back(m.x + r * std::cos(a), m.y + r * std::sin(a));
  }
}

namespace {

// InputError naming the known planners (and the closest) for another name.
void require_planner(const std::string& name) {
  const auto& n = planner_names();
  if (std::find(n.begin(), n.end(), name) != n.end()) return;
  const std::string near = closest_word(name, n);
  throw InputError("--planner '" + name + "': no such planner (dwa or pure_pursuit" +
                   (near.empty() ? std::string(")") : "; did you mean '" + near + "'?)"));
}

// The global plan keeps the body's half-width plus this off the walls.
constexpr double kPlanMarginM = 0.02;

FootprintBox box_of(const RobotEnv& env) {
  FootprintBox b;
  footprint_box(*env.scenario().robot, b.x_min, b.x_max, b.y_min, b.y_max);
  const Eigen::Isometry3d& X = env.scene_info().lidar_mount;
  b.lidar_x = X.translation().x();
  b.lidar_y = X.translation().y();
  b.lidar_blind_m = env.sensors().config().lidar.range_min;
  return b;
}

class PlannerPolicy final : public agent::Learner {
 public:
  PlannerPolicy(std::string name, const RobotEnv& env, const DwaConfig& dwa, const PursuitConfig& pursuit)
      : name_(std::move(name)),
        env_(env),
        box_(box_of(env)),
        dwa_(dwa, env.limits(), box_, env.world().control_dt),
        pursuit_(pursuit) {}

  void begin_episode() override {
    dwa_.reset();
    route_i_ = 0;
  }
  agent::Action act(const agent::Observation&, bool) override {
    const PlanarPose pose = env_.perception().ekf().pose();  // the estimate, never ground truth
    if (env_.steps() == 0) {
      begin_episode();  // evaluation never calls it
      // The global plan, once per episode from the known map: centred where it can be.
      const PlanarPose g = env_.goal();
      route_ = costmap_route(env_.world().map, 0.5 * (box_.y_max - box_.y_min) + kPlanMarginM, pose.x, pose.y, g.x, g.y);
      if (route_.empty()) route_ = env_.route();
    }
    const std::vector<PlanarPose>& route = route_;
    double v = 0, omega = 0;
    if (route.empty()) {
      // no route: stand still (the env ends the episode at its time limit)
    } else if (name_ == "dwa") {
      scan_points(env_, points_);
      const DwaCommand c = dwa_.command(pose, points_, route);
      v = c.v, omega = c.omega;
    } else {
      pure_pursuit(pose, route, route_i_, env_.limits(), pursuit_, v, omega);
    }
    const std::vector<float> a = env_.action_of(v, omega);
    agent::Action out;
    out.value = Eigen::Map<const Eigen::VectorXf>(a.data(), static_cast<Eigen::Index>(a.size()));
    return out;
  }
  void observe(const agent::Observation&, const agent::Action&, double, const agent::Observation&, bool, bool) override {}
  void save(std::ostream&) const override { throw std::runtime_error("a planner has no policy to save"); }
  void load(std::istream&) override { throw std::runtime_error("a planner has no policy to load"); }
  void save_state(std::ostream&) const override { throw std::runtime_error("a planner has no state to save"); }
  void load_state(std::istream&) override { throw std::runtime_error("a planner has no state to load"); }
  void check_finite() const override {}

 private:
  std::string name_;
  const RobotEnv& env_;
  FootprintBox box_;
  Dwa dwa_;
  PursuitConfig pursuit_;
  std::size_t route_i_ = 0;
  std::vector<Eigen::Vector2d> points_;
  std::vector<PlanarPose> route_;
};

}  // namespace

std::unique_ptr<agent::Learner> make_planner(const std::string& name, const RobotEnv& env, const DwaConfig& dwa,
                                             const PursuitConfig& pursuit) {
  require_planner(name);
  return std::make_unique<PlannerPolicy>(name, env, dwa, pursuit);
}

CheckpointEval evaluate_planner(const std::string& name, const std::string& config, const std::vector<std::string>& worlds,
                                int episodes, std::uint64_t seed, bool random_pairs, const std::string& record_dir, int record,
                                const Randomization& perturb) {
  require_planner(name);  // before any world is loaded
  const std::string cfg_file = config.empty() ? data_file("experiments/paper/physics_improved_ddpg.yaml") : config;
  auto load = [&](const std::vector<std::string>& ws) {
    LoadedRun r;
    r.cfg = load_run_config(cfg_file);
    if (r.cfg.tier != Tier::Physics) throw InputError(cfg_file + ": the planners drive the physics tier; this config is the grid tier's");
    if (!ws.empty()) {
      r.cfg.world = ws.front();
      r.cfg.worlds = ws;
      r.cfg.generate.reset();
    }
    r.cfg.robot.starts.random = random_pairs;
    r.cfg.robot.filter = false;
    r.cfg.robot.randomize = perturb;  // the config's own env.randomize is for training
    r.env = make_env(r.cfg);
    r.learner = make_planner(name, dynamic_cast<const RobotEnv&>(r.env->inner()));
    r.policy = "the " + name + " planner (docs/planners.md)";
    return r;
  };
  return evaluate_runs(load, worlds, episodes, seed, record_dir, record);
}

}  // namespace rlnav::exp
