#include "experiments/export/policy_export.hpp"

#include <onnx/checker.h>
#include <onnx/onnx_pb.h>

#include <cmath>
#include <cstdio>
#include <map>

#include "agent/ddpg_learner.hpp"
#include "core/error.hpp"
#include "experiments/run/trainer.hpp"
#include "sim/env/robot_env.hpp"
#include "sim/robot/footprint.hpp"

namespace rlnav::exp {

namespace {

const RobotEnv& robot_env(const LoadedRun& r, const std::string& checkpoint) {
  const auto* env = dynamic_cast<const RobotEnv*>(&r.env->inner());
  if (!env) throw InputError(checkpoint + ": a grid-tier run; only physics-tier policies drive a robot");
  return *env;
}

const agent::Mlp& actor_of(const LoadedRun& r, const std::string& checkpoint) {
  const auto* d = dynamic_cast<const agent::DdpgLearner*>(r.learner.get());
  if (!d) throw InputError(checkpoint + ": a " + r.cfg.agent.type + " checkpoint has no actor network (export takes ddpg and td3 runs)");
  return d->actor();
}

void add_dim(onnx::TensorShapeProto* s, const std::string& param, long long value) {
  auto* d = s->add_dim();
  if (param.empty()) d->set_dim_value(value);
  else d->set_dim_param(param);
}

void add_io(onnx::ValueInfoProto* v, const std::string& name, long long width, const std::string& doc) {
  v->set_name(name);
  v->set_doc_string(doc);
  auto* t = v->mutable_type()->mutable_tensor_type();
  t->set_elem_type(onnx::TensorProto::FLOAT);
  add_dim(t->mutable_shape(), "N", 0);
  add_dim(t->mutable_shape(), "", width);
}

}  // namespace

nlohmann::json policy_metadata(const LoadedRun& r, const std::string& checkpoint) {
  const RobotEnv& env = robot_env(r, checkpoint);
  const EnvSpec& spec = env.spec();
  const DiffDriveLimits& L = env.limits();
  const RobotModel& robot = *env.scene_info().robot;
  const SafetyConfig& f = env.safety().config();
  nlohmann::json j;
  j["format"] = "rlnav-policy";
  j["version"] = 1;
  j["checkpoint"] = checkpoint;
  j["policy"] = r.policy;
  j["agent"] = r.cfg.agent.type;
  j["seed"] = r.cfg.seed;
  j["git_revision"] = git_revision();
  j["observation"] = {{"input", "observation"},
                      {"names", spec.observation.names},
                      {"low", spec.observation.low},
                      {"high", spec.observation.high},
                      {"order", "as the names; each clamped to [low, high]; see rlnav export --observation-spec"}};
  const bool rev = r.cfg.robot.reverse;
  j["action"] = {{"output", "action"},
                 {"names", spec.action.names},
                 {"low", spec.action.low},
                 {"high", spec.action.high},
                 {"v", rev ? "v = v_max * clamp(a0, -1, 1)" : "v = v_max * (clamp(a0, -1, 1) + 1) / 2"},
                 {"omega", "omega = omega_max * clamp(a1, -1, 1)"},
                 {"limits",
                  "then both scaled by one factor so that |v| + |omega| * wheel_separation / 2 <= wheel_speed_max * "
                  "wheel_radius; the drive approaches them at a_max and alpha_max"},
                 {"v_max_mps", L.v_max},
                 {"omega_max_radps", L.omega_max},
                 {"a_max_mps2", L.a_max},
                 {"alpha_max_radps2", L.alpha_max},
                 {"wheel_speed_max_radps", L.wheel_speed_max},
                 {"reverse", rev}};
  j["control_dt_s"] = spec.control_dt;
  nlohmann::json rb = {{"name", robot.name}, {"urdf", robot.file}, {"footprint_radius_m", footprint_radius(robot)}};
  if (robot.wheels) {
    rb["wheel_radius_m"] = robot.wheels->radius;
    rb["wheel_separation_m"] = robot.wheels->separation;
  }
  j["robot"] = rb;
  j["filter"] = {{"enabled", r.cfg.prior.filter_illegal},
                 {"what", "the a priori filter (docs/environments.md#the-physics-tier): a command whose arc over horizon_s "
                          "brings the footprint within margin_m of a scan point (unexplained points grown by "
                          "obstacle_speed over lead_s + the arc) is replaced by the nearest safe command of a lattice; each arc "
                          "starts where the commands sent in the last delay_s leave the robot"},
                 {"horizon_s", f.horizon_s},
                 {"arc_dt_s", f.dt},
                 {"margin_m", f.margin_m},
                 {"obstacle_speed_mps", f.obstacle_speed},
                 {"lead_s", f.lead_s},
                 {"delay_s", f.delay_s},
                 {"may_reverse", r.cfg.robot.filter_reverse},
                 {"footprint_box_m", {f.x_min, f.x_max, f.y_min, f.y_max}}};
  const bool on_map = r.cfg.robot.localization.map;
  j["localization"] = {{"pose", on_map ? "map" : "odometry"},
                       {"what", on_map ? "the EKF's pose (wheel odometry and the IMU's yaw rate) corrected each control period by "
                                         "the lidar scan matched to the known map (docs/environments.md#localization-on-the-map): "
                                         "on a robot, a pose localized on the map (AMCL), in the map frame; the lidar's "
                                         "mounting yaw is calibrated from the fixes on the way and taken out of the beams "
                                         "(on a robot: a calibrated base_link -> base_scan)"
                                       : "the EKF's pose from wheel odometry and the IMU's yaw rate alone, in the odom frame"}};
  return j;
}

std::string onnx_model(const LoadedRun& r, const std::string& checkpoint) {
  const agent::Mlp& mlp = actor_of(r, checkpoint);
  const RobotEnv& env = robot_env(r, checkpoint);
  RLNAV_CHECK(mlp.in() == static_cast<int>(env.spec().observation.size()) && mlp.out() == 2);
  onnx::ModelProto m;
  m.set_ir_version(kOnnxIrVersion);
  m.set_producer_name("rlnav");
  m.set_producer_version(git_revision());
  m.set_model_version(1);
  m.set_doc_string("The actor of " + checkpoint + " (" + r.policy + "): observation -> action in [-1, 1]^2");
  auto* op = m.add_opset_import();
  op->set_domain("");
  op->set_version(kOnnxOpset);
  const nlohmann::json meta = policy_metadata(r, checkpoint);
  auto prop = [&](const std::string& k, const std::string& v) {
    auto* p = m.add_metadata_props();
    p->set_key(k);
    p->set_value(v);
  };
  prop("rlnav", meta.dump());
  prop("observation_names", meta["observation"]["names"].dump());
  prop("control_dt_s", nlohmann::json(meta["control_dt_s"]).dump());
  prop("robot", meta["robot"]["name"].get<std::string>());

  onnx::GraphProto* g = m.mutable_graph();
  g->set_name("actor");
  add_io(g->add_input(), "observation", mlp.in(), "the observation, in the order of the metadata's observation names");
  add_io(g->add_output(), "action", mlp.out(), "a0 (v), a1 (omega) in [-1, 1]");
  std::string x = "observation";
  for (int l = 0; l < mlp.num_layers(); ++l) {
    const auto W = mlp.W(l);
    const auto b = mlp.b(l);
    const std::string wn = "W" + std::to_string(l), bn = "b" + std::to_string(l);
    onnx::TensorProto* tw = g->add_initializer();
    tw->set_name(wn);
    tw->set_data_type(onnx::TensorProto::FLOAT);
    tw->add_dims(W.rows());
    tw->add_dims(W.cols());
    for (Eigen::Index i = 0; i < W.rows(); ++i)  // row-major [out, in]
      for (Eigen::Index k = 0; k < W.cols(); ++k) tw->add_float_data(W(i, k));
    onnx::TensorProto* tb = g->add_initializer();
    tb->set_name(bn);
    tb->set_data_type(onnx::TensorProto::FLOAT);
    tb->add_dims(b.size());
    for (Eigen::Index i = 0; i < b.size(); ++i) tb->add_float_data(b(i));
    const agent::Activation act = mlp.activation(l);
    const bool last = l == mlp.num_layers() - 1;
    const std::string z = act == agent::Activation::Linear && last ? "action" : "z" + std::to_string(l);
    onnx::NodeProto* n = g->add_node();
    n->set_op_type("Gemm");
    n->set_name("gemm" + std::to_string(l));
    n->add_input(x);
    n->add_input(wn);
    n->add_input(bn);
    n->add_output(z);
    auto* tb_attr = n->add_attribute();
    tb_attr->set_name("transB");
    tb_attr->set_type(onnx::AttributeProto::INT);
    tb_attr->set_i(1);
    x = z;
    if (act == agent::Activation::Linear) continue;
    const std::string h = last ? "action" : "h" + std::to_string(l);
    onnx::NodeProto* a = g->add_node();
    a->set_op_type(act == agent::Activation::Relu ? "Relu" : "Tanh");
    a->set_name((act == agent::Activation::Relu ? "relu" : "tanh") + std::to_string(l));
    a->add_input(x);
    a->add_output(h);
    x = h;
  }
  RLNAV_CHECK(x == "action");
  try {
    onnx::checker::check_model(m);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rlnav: internal error: the ONNX checker refused the exported model: %s\n", e.what());
    RLNAV_CHECK(false);
  }
  std::string bytes;
  RLNAV_CHECK(m.SerializeToString(&bytes));
  return bytes;
}

nlohmann::json observation_spec(const LoadedRun& r) {
  const RobotEnv& env = robot_env(r, "observation spec");
  const EnvSpec& spec = env.spec();
  const LidarConfig& lidar = *env.scene_info().lidar;
  const StateVectorConfig& sv = r.cfg.robot.state;
  const DiffDriveLimits& L = env.limits();
  const double two_pi = 2 * std::acos(-1.0);
  std::map<std::string, RangeReading> sonar;
  for (const RangeReading& u : env.sensors().ultrasonic()) sonar["us_" + u.frame] = u;
  nlohmann::json items = nlohmann::json::array();
  for (std::size_t i = 0; i < spec.observation.names.size(); ++i) {
    const std::string& n = spec.observation.names[i];
    nlohmann::json e = {{"index", i}, {"name", n}, {"low", spec.observation.low[i]}, {"high", spec.observation.high[i]}};
    if (n.rfind("lidar_s", 0) == 0) {
      const int k = std::stoi(n.substr(7));
      e["source"] = "/scan (sensor_msgs/LaserScan)";
      e["frame"] = lidar.frame;
      e["unit"] = "fraction of range_max";
      e["sector_rad"] = {k * two_pi / sv.lidar_sectors, (k + 1) * two_pi / sv.lidar_sectors};
      e["compute"] = std::string(r.cfg.robot.localization.map
                                     ? "min over the beams whose angle (the mount's yaw error as calibrated on the map + "
                                       "angle_min + i * angle_increment, wrapped to [0, 2 pi)) falls in "
                                     : "min over the beams whose angle (angle_min + i * angle_increment, wrapped to [0, 2 pi)) "
                                       "falls in ") +
                     "sector_rad of min(range / range_max, 1); a beam without a return (inf, NaN or <= 0) counts as "
                     "range_max; " +
                     (sv.blind_from_map
                          ? std::string("a sector without beams (outside the field of view) is the min over rays cast on the "
                                        "known map from the lidar's origin on the pose estimate, one per degree at the middle of "
                                        "each, of min(range / range_max, 1) (env.blind_sectors: map)")
                          : std::string("a sector without beams is 1"));
      e["range_max_m"] = lidar.range_max;
    } else if (n.rfind("lidar_d", 0) == 0) {
      e["source"] = "/scan";
      e["unit"] = "x 20 change of a sector over 0.5 s";
      e["compute"] = "clamp(20 * (lidar_sK now - lidar_sK 5 control periods ago), -1, 1); the first 5 periods of an "
                     "episode compare with its first scan";
    } else if (n.rfind("us_", 0) == 0) {
      const RangeReading& u = sonar.at(n);
      e["source"] = "sensor_msgs/Range (ULTRASOUND) of frame " + u.frame + ", and /scan";
      e["frame"] = u.frame;
      e["unit"] = "fraction of the sonar's max_range";
      e["max_range_m"] = u.max_range;
      e["field_of_view_rad"] = u.field_of_view;
      e["yaw_in_base_rad"] = u.yaw_in_base;
      e["compute"] = "min(sonar range (inf: max_range; < 0: 0), the lidar's returns within the sonar's cone) / max_range, "
                     "clamped to [0, 1]";
    } else if (n == "goal_dist" || n == "goal_bearing_sin" || n == "goal_bearing_cos") {
      e["source"] = r.cfg.robot.localization.map
                        ? "the goal in the map frame and the fused pose (/odom with the IMU's yaw rate, an EKF, corrected each "
                          "control period by /scan matched to the map: AMCL on a robot)"
                        : "the goal in the odom frame and the fused pose (/odom with the IMU's yaw rate, an EKF)";
      e["frame"] = "base_link";
      e["unit"] = n == "goal_dist" ? "fraction of goal_scale" : "1";
      e["goal_scale_m"] = sv.goal_scale;
      e["compute"] = n == "goal_dist" ? "min(hypot(goal - pose) / goal_scale, 1)"
                                      : std::string(n == "goal_bearing_sin" ? "sin" : "cos") +
                                            "(atan2(goal_y - y, goal_x - x) - yaw)";
    } else if (n == "v" || n == "omega") {
      e["source"] = "the fused velocity (EKF of wheel odometry and the IMU's yaw rate)";
      e["frame"] = "base_link";
      e["unit"] = n == "v" ? "fraction of v_max" : "fraction of omega_max";
      e["scale"] = n == "v" ? L.v_max : L.omega_max;
      e["compute"] = n == "v" ? "v / v_max" : "omega / omega_max";
    } else if (n == "prev_v" || n == "prev_omega") {
      e["source"] = "the last command sent (/cmd_vel), after the drive's limits and the filter";
      e["frame"] = "base_link";
      e["unit"] = n == "prev_v" ? "fraction of v_max" : "fraction of omega_max";
      e["scale"] = n == "prev_v" ? L.v_max : L.omega_max;
      e["compute"] = n == "prev_v" ? "v_cmd / v_max" : "omega_cmd / omega_max";
    } else if (n.rfind("route_", 0) == 0) {
      e["source"] = "a global plan on the known map (A* on the map inflated by the footprint radius + 0.05 m) and the fused pose";
      e["frame"] = "base_link";
      e["route_ahead_m"] = r.cfg.robot.route_ahead_m;
      e["unit"] = n == "route_dist" ? "fraction of route_ahead_m + 2 cells" : "1";
      e["compute"] = n == "route_dist" ? "hypot(p - pose) / (route_ahead_m + 2 * cell), p the plan's point route_ahead_m "
                                         "ahead of the pose's nearest point along it"
                                       : std::string(n == "route_sin" ? "sin" : "cos") + "(atan2(p_y - y, p_x - x) - yaw)";
    } else {
      std::fprintf(stderr, "rlnav: internal error: observation element '%s' has no description\n", n.c_str());
      RLNAV_CHECK(false);
    }
    e["clamp"] = "to [low, high]; a non-finite value becomes 0 first";
    items.push_back(std::move(e));
  }
  return {{"format", "rlnav-observation-spec"},
          {"version", 1},
          {"size", spec.observation.names.size()},
          {"control_dt_s", spec.control_dt},
          {"lidar", {{"frame", lidar.frame}, {"beams", lidar.beams}, {"angle_min_rad", lidar.angle_min}, {"fov_rad", lidar.fov},
                     {"range_min_m", lidar.range_min}, {"range_max_m", lidar.range_max}}},
          {"elements", items}};
}

}  // namespace rlnav::exp
