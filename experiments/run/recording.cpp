#include "experiments/run/recording.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "core/fs.hpp"
#include "experiments/run/results.hpp"
#include "sim/env/checked_env.hpp"
#include "sim/env/robot_env.hpp"

namespace rlnav::exp {

namespace fs = std::filesystem;

namespace {

constexpr int kFormatVersion = 3;  // 2: world and robot relative to the recording's folder; 3: physics extras

double round_to(double v, double q) { return std::round(v / q) * q; }
nlohmann::json pose_json(const PlanarPose& p) { return {round_to(p.x, 1e-4), round_to(p.y, 1e-4), round_to(p.yaw, 1e-4)}; }
// Ranges per step to 1 mm, null for no return (+inf).
nlohmann::json ranges_json(const std::vector<std::vector<float>>& steps) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& v : steps) {
    nlohmann::json s = nlohmann::json::array();
    for (float f : v) s.push_back(std::isfinite(f) ? nlohmann::json(round_to(f, 1e-3)) : nlohmann::json(nullptr));
    out.push_back(std::move(s));
  }
  return out;
}

}  // namespace

double EpisodeRecord::total_return() const {
  double s = 0;
  for (double r : rewards) s += r;
  return s;
}

void save_record(const std::string& file, const EpisodeRecord& r) {
  RLNAV_CHECK(r.robot_poses.size() == r.rewards.size() + 1 && r.obstacles.size() == r.robot_poses.size());
  RLNAV_CHECK(r.actions.size() == r.rewards.size());
  nlohmann::json j;
  j["format"] = "rlnav-episode";
  j["version"] = kFormatVersion;
  j["tier"] = to_string(r.tier);
  j["kind"] = r.kind;
  // Relative where a copied run folder keeps finding them (portable_path); absolute beside them.
  const fs::path dir = fs::absolute(fs::path(file)).parent_path();
  std::string world = r.world;
  if (r.generated) {
    const World& w = *r.generated;
    const fs::path wd = dir / "worlds", stem = fs::path(w.file).stem();
    fs::create_directories(wd);
    write_file_atomic(wd / (stem.string() + ".txt"), ascii_map(w.map));
    write_file_atomic(wd / (stem.string() + ".yaml"),
                      world_yaml_text(w, stem.string() + ".txt", w.robot.empty() ? "" : portable_path(w.robot, wd)));
    world = (wd / (stem.string() + ".yaml")).lexically_normal().string();
  }
  j["world"] = portable_path(world, dir);
  j["world_absolute"] = world;
  j["robot"] = r.robot.empty() ? "" : portable_path(r.robot, dir);
  j["robot_absolute"] = r.robot;
  j["episode"] = r.episode;
  j["fps"] = r.fps;
  j["steps"] = r.steps();
  j["outcome"] = r.outcome;
  j["return"] = round_to(r.total_return(), 1e-6);
  auto& rp = j["robot_poses"] = nlohmann::json::array();
  for (const auto& p : r.robot_poses) rp.push_back(pose_json(p));
  auto& ob = j["obstacles"] = nlohmann::json::array();
  for (const auto& step : r.obstacles) {
    nlohmann::json s = nlohmann::json::array();
    for (const auto& p : step) s.push_back(pose_json(p));
    ob.push_back(std::move(s));
  }
  auto& ac = j["actions"] = nlohmann::json::array();
  for (const auto& a : r.actions) {
    nlohmann::json s = nlohmann::json::array();
    for (double v : a) s.push_back(round_to(v, 1e-6));
    ac.push_back(std::move(s));
  }
  auto& rw = j["rewards"] = nlohmann::json::array();
  for (double v : r.rewards) rw.push_back(round_to(v, 1e-6));
  if (!r.ekf_poses.empty()) {
    RLNAV_CHECK(r.ekf_poses.size() == r.robot_poses.size() && r.proposed.size() == r.actions.size() &&
                r.filtered.size() == r.actions.size() && r.sonar.size() == r.robot_poses.size());
    nlohmann::json x;
    auto& ep = x["ekf_poses"] = nlohmann::json::array();
    for (const auto& p : r.ekf_poses) ep.push_back(pose_json(p));
    auto& pr = x["proposed"] = nlohmann::json::array();
    for (const auto& a : r.proposed) pr.push_back({round_to(a[0], 1e-6), round_to(a[1], 1e-6)});
    x["filtered"] = r.filtered;
    x["sonar_frames"] = r.sonar_frames;
    x["sonar"] = ranges_json(r.sonar);
    auto& ro = x["route"] = nlohmann::json::array();
    for (const auto& p : r.route) ro.push_back(pose_json(p));
    x["goal"] = pose_json(r.goal);
    j["physics"] = std::move(x);
  }
  if (r.has_lidar) {
    RLNAV_CHECK(r.ranges.size() == r.robot_poses.size());
    nlohmann::json l;
    l["offset"] = {r.lidar_offset.x(), r.lidar_offset.y(), r.lidar_offset.z()};
    l["yaw"] = r.lidar_yaw;
    l["angle_min"] = r.angle_min;
    l["angle_increment"] = r.angle_increment;
    l["range_max"] = r.range_max;
    l["ranges"] = ranges_json(r.ranges);
    j["lidar"] = std::move(l);
  }
  write_file_atomic(file, j.dump() + "\n");
}

EpisodeRecord load_record(const std::string& file) {
  const std::string text = read_text_file(file);
  const nlohmann::json j = parse_json_input(text, file, "a recording");
  auto need = [&](const char* key) -> const nlohmann::json& {
    if (!j.is_object() || !j.contains(key)) throw InputError(file + ": recording lacks key '" + std::string(key) + "'");
    return j.at(key);
  };
  EpisodeRecord r;
  try {
    if (need("format") != "rlnav-episode") throw InputError(file + ": key 'format': not an rlnav episode recording");
    const auto& version = need("version");
    if (!version.is_number_integer() || version.get<int>() < 1 || version.get<int>() > kFormatVersion)
      throw InputError(file + ": key 'version': recording format " + version.dump() + ", this rlnav reads 1 to " +
                       std::to_string(kFormatVersion));
    if (!parse_tier(need("tier").get<std::string>(), r.tier)) throw InputError(file + ": key 'tier': expected grid or physics");
    r.kind = need("kind").get<std::string>();
    const fs::path dir = fs::absolute(fs::path(file)).parent_path();
    auto path = [&](const char* key, const char* abs_key) {
      const std::string stored = need(key).get<std::string>();
      if (stored.empty()) return stored;
      const std::string fb = version == 1 ? "" : need(abs_key).get<std::string>();
      return resolve_portable(stored, dir, fb);
    };
    r.world = path("world", "world_absolute");
    r.robot = path("robot", "robot_absolute");
    r.episode = need("episode").get<int>();
    r.fps = need("fps").get<double>();
    if (!(r.fps > 0)) throw InputError(file + ": key 'fps': must be positive");
    r.outcome = need("outcome").get<std::string>();
    auto pose = [&](const nlohmann::json& p) {
      if (!p.is_array() || p.size() != 3) throw InputError(file + ": a pose is not [x, y, yaw]");
      return PlanarPose{p[0].get<double>(), p[1].get<double>(), p[2].get<double>()};
    };
    for (const auto& p : need("robot_poses")) r.robot_poses.push_back(pose(p));
    for (const auto& s : need("obstacles")) {
      std::vector<PlanarPose> v;
      for (const auto& p : s) v.push_back(pose(p));
      r.obstacles.push_back(std::move(v));
    }
    for (const auto& a : need("actions")) r.actions.push_back(a.get<std::vector<double>>());
    for (const auto& v : need("rewards")) r.rewards.push_back(v.get<double>());
    if (j.contains("lidar")) {
      const auto& l = j["lidar"];
      r.has_lidar = true;
      const auto off = l.at("offset").get<std::vector<double>>();
      if (off.size() != 3) throw InputError(file + ": key 'lidar.offset': expected [x, y, z]");
      r.lidar_offset = {off[0], off[1], off[2]};
      r.lidar_yaw = l.at("yaw").get<double>();
      r.angle_min = l.at("angle_min").get<double>();
      r.angle_increment = l.at("angle_increment").get<double>();
      r.range_max = l.at("range_max").get<double>();
      for (const auto& s : l.at("ranges")) {
        std::vector<float> v;
        for (const auto& x : s) v.push_back(x.is_null() ? INFINITY : x.get<float>());
        r.ranges.push_back(std::move(v));
      }
    }
    if (j.contains("physics")) {
      const auto& x = j.at("physics");
      for (const auto& p : x.at("ekf_poses")) r.ekf_poses.push_back(pose(p));
      for (const auto& a : x.at("proposed")) r.proposed.push_back(a.get<std::vector<double>>());
      for (const auto& f : x.at("filtered")) r.filtered.push_back(f.get<bool>());
      r.sonar_frames = x.at("sonar_frames").get<std::vector<std::string>>();
      for (const auto& s : x.at("sonar")) {
        std::vector<float> v;
        for (const auto& f : s) v.push_back(f.is_null() ? INFINITY : f.get<float>());
        if (v.size() != r.sonar_frames.size()) throw InputError(file + ": key 'physics.sonar': a reading per sonar frame");
        r.sonar.push_back(std::move(v));
      }
      for (const auto& p : x.at("route")) r.route.push_back(pose(p));
      r.goal = pose(x.at("goal"));
      for (const auto& a : r.proposed)
        if (a.size() != 2) throw InputError(file + ": key 'physics.proposed': a command is [v, omega]");
      if (r.ekf_poses.size() != r.robot_poses.size() || r.sonar.size() != r.robot_poses.size() ||
          r.proposed.size() + 1 != r.robot_poses.size() || r.filtered.size() + 1 != r.robot_poses.size())
        throw InputError(file + ": key 'physics': ekf_poses and sonar need steps + 1 entries, proposed and filtered steps");
    }
  } catch (const nlohmann::json::exception& e) {
    throw InputError(file + ": malformed recording (" + e.what() + ")");
  }
  if (r.robot_poses.empty()) throw InputError(file + ": key 'robot_poses': empty");
  if (r.rewards.size() + 1 != r.robot_poses.size() || r.actions.size() != r.rewards.size() ||
      r.obstacles.size() != r.robot_poses.size() || (r.has_lidar && r.ranges.size() != r.robot_poses.size()))
    throw InputError(file + ": robot_poses, obstacles and lidar need steps + 1 entries, actions and rewards steps");
  return r;
}

Recorder::Recorder(bool lidar, const LidarConfig& grid_lidar) : lidar_(lidar), grid_lidar_(grid_lidar) {}

namespace {
const RobotEnv* robot_env_of(const Env& env) {
  if (const auto* c = dynamic_cast<const CheckedEnv*>(&env)) return dynamic_cast<const RobotEnv*>(&c->inner());
  return dynamic_cast<const RobotEnv*>(&env);
}
}  // namespace

void Recorder::sample(const Env& env) {
  env.scene(scene_);
  rec_.robot_poses.push_back(scene_.robot);
  rec_.obstacles.push_back(scene_.obstacles);
  if (const RobotEnv* r = robot_env_of(env)) {
    rec_.ekf_poses.push_back(r->perception().ekf().pose());
    std::vector<float> so;
    for (const RangeReading& u : r->sensors().ultrasonic()) so.push_back(static_cast<float>(u.range));
    rec_.sonar.push_back(std::move(so));
  }
  if (raycaster_) {
    std::vector<Circle> circles;
    for (std::size_t i = 0; i < scene_.obstacles.size(); ++i)
      circles.push_back({scene_.obstacles[i].x, scene_.obstacles[i].y, radii_[i]});
    const LaserScan s = scan_lidar(*raycaster_, lidar_cfg_, planar_to_3d(scene_.robot) * X_RS_, circles, nullptr);
    rec_.ranges.emplace_back(s.ranges.begin(), s.ranges.end());
  }
}

void Recorder::begin(const Env& env, int episode, const std::string& kind) {
  const EnvSpec& spec = env.spec();
  const SceneInfo& info = env.scene_info();
  const World& w = *info.world;
  rec_ = EpisodeRecord{};
  rec_.tier = spec.tier;
  rec_.world = w.generated.empty() ? fs::absolute(w.file).lexically_normal().string() : w.file;
  if (!w.generated.empty()) rec_.generated = info.world;
  if (info.robot) rec_.robot = fs::absolute(info.robot->file).lexically_normal().string();
  // Grid episodes play at 5 steps a second (one cell a frame is easy to follow); physics in real time.
  rec_.fps = spec.tier == Tier::Grid ? 5.0 : 1.0 / spec.control_dt;
  radii_.clear();
  for (const auto& d : w.dynamic_obstacles) radii_.push_back(d.radius);
  if (lidar_) {
    if (world_ != info.world) {
      raycaster_.emplace(w.map);
      world_ = info.world;
    }
    const RobotEnv* r = robot_env_of(env);
    // What the robot really had this episode (another lidar model, turned on its mount).
    lidar_cfg_ = r ? r->true_lidar() : info.lidar ? *info.lidar : grid_lidar_;
    X_RS_ = r ? r->true_lidar_mount() : info.lidar_mount;
    rec_.has_lidar = true;
    rec_.lidar_offset = X_RS_.translation();
    rec_.lidar_yaw = planar_from_3d(X_RS_).yaw;
    rec_.angle_min = lidar_cfg_.angle_min;
    rec_.angle_increment = lidar_cfg_.fov / lidar_cfg_.beams;
    rec_.range_max = lidar_cfg_.range_max;
  }
  rec_.kind = kind;
  rec_.episode = episode;
  if (const RobotEnv* r = robot_env_of(env)) {
    for (const RangeReading& u : r->sensors().ultrasonic()) rec_.sonar_frames.push_back(u.frame);
    rec_.route = r->route();
    rec_.goal = r->goal();
  }
  sample(env);
}

void Recorder::step(const Env& env, const TimeStep& ts, const EnvAction* proposed) {
  rec_.actions.emplace_back(ts.info.executed.begin(), ts.info.executed.end());
  if (const RobotEnv* r = robot_env_of(env)) {
    double v = 0, omega = 0;
    if (proposed && proposed->value.size() == 2) r->command_of(proposed->value, v, omega);
    rec_.proposed.push_back({v, omega});
    rec_.filtered.push_back(ts.info.filtered);
  }
  rec_.rewards.push_back(ts.reward);
  sample(env);
  if (ts.terminated || ts.truncated) rec_.outcome = to_string(ts.info.outcome);
}

}  // namespace rlnav::exp
