#include "experiments/export/episode_mcap.hpp"

#include <cmath>
#include <optional>
#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "experiments/export/mcap.hpp"
#include "sim/robot/footprint.hpp"
#include "sim/robot/robot_model.hpp"
#include "sim/sensors/raycast.hpp"
#include "sim/sensors/sensors.hpp"
#include "sim/world/world.hpp"

namespace rlnav::exp {

namespace {

using nlohmann::json;

std::string base64(const std::string& in) {
  static const char* a = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string o;
  o.reserve((in.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < in.size(); i += 3) {
    const std::uint32_t b0 = static_cast<unsigned char>(in[i]);
    const std::uint32_t b1 = i + 1 < in.size() ? static_cast<unsigned char>(in[i + 1]) : 0;
    const std::uint32_t b2 = i + 2 < in.size() ? static_cast<unsigned char>(in[i + 2]) : 0;
    const std::uint32_t v = (b0 << 16) | (b1 << 8) | b2;
    o += a[(v >> 18) & 63];
    o += a[(v >> 12) & 63];
    o += i + 1 < in.size() ? a[(v >> 6) & 63] : '=';
    o += i + 2 < in.size() ? a[v & 63] : '=';
  }
  return o;
}

json stamp(std::uint64_t ns) { return {{"sec", ns / 1000000000ull}, {"nsec", ns % 1000000000ull}}; }
json vec3(double x, double y, double z) { return {{"x", x}, {"y", y}, {"z", z}}; }
json quat_yaw(double yaw) { return {{"x", 0.0}, {"y", 0.0}, {"z", std::sin(yaw / 2)}, {"w", std::cos(yaw / 2)}}; }
json pose(double x, double y, double z, double yaw) { return {{"position", vec3(x, y, z)}, {"orientation", quat_yaw(yaw)}}; }
json color(double r, double g, double b, double a) { return {{"r", r}, {"g", g}, {"b", b}, {"a", a}}; }

json transform(std::uint64_t t, const std::string& parent, const std::string& child, double x, double y, double z, double yaw) {
  return {{"timestamp", stamp(t)}, {"parent_frame_id", parent}, {"child_frame_id", child},
          {"translation", vec3(x, y, z)}, {"rotation", quat_yaw(yaw)}};
}

json entity(std::uint64_t t, const std::string& frame, const std::string& id) {
  return {{"timestamp", stamp(t)}, {"frame_id", frame}, {"id", id}, {"lifetime", stamp(0)}, {"frame_locked", false},
          {"metadata", json::array()}, {"arrows", json::array()}, {"cubes", json::array()}, {"spheres", json::array()},
          {"cylinders", json::array()}, {"lines", json::array()}, {"triangles", json::array()}, {"texts", json::array()},
          {"models", json::array()}};
}

// Our own JSON Schemas: enough for Foxglove to know the type by its name and to decode the bytes
// fields (contentEncoding base64); the messages themselves are checked against Foxglove's published
// schemas in the tests.
std::string foxglove_schema(const std::string& name) {
  json s = {{"title", name}, {"type", "object"}};
  if (name == "foxglove.Grid") s["properties"]["data"] = {{"type", "string"}, {"contentEncoding", "base64"}};
  return s.dump();
}

const char* kSonarSchema = R"j({"title":"rlnav.SonarRanges","type":"object","required":["timestamp","frames","ranges"],)j"
                           R"j("properties":{"timestamp":{"type":"object"},"frames":{"type":"array","items":{"type":"string"}},)j"
                           R"j("ranges":{"type":"array","items":{"type":["number","null"]},"description":"metres; null: nothing in the cone"}}})j";
const char* kCommandSchema =
    R"j({"title":"rlnav.Command","type":"object","required":["timestamp","proposed","executed","filtered"],)j"
    R"j("properties":{"timestamp":{"type":"object"},)j"
    R"j("proposed":{"type":"object","required":["v","omega"],"properties":{"v":{"type":"number"},"omega":{"type":"number"}},)j"
    R"j("description":"the policy's command before the drive's limits and the filter (m/s, rad/s)"},)j"
    R"j("executed":{"type":"object","required":["v","omega"],"properties":{"v":{"type":"number"},"omega":{"type":"number"}}},)j"
    R"j("filtered":{"type":"boolean"}}})j";
const char* kRewardSchema = R"j({"title":"rlnav.Reward","type":"object","required":["timestamp","reward","return"],)j"
                            R"j("properties":{"timestamp":{"type":"object"},"reward":{"type":"number"},"return":{"type":"number"}}})j";

}  // namespace

std::string episode_mcap(const EpisodeRecord& r, const std::string& source) {
  if (r.tier != Tier::Physics) throw InputError(source + ": a grid-tier recording; MCAP export is for physics episodes");
  const auto world = load_world(r.world);
  const GridMap& m = world->map;
  RobotLoadOptions lo;
  lo.load_meshes = false;
  const RobotModel robot = load_robot(r.robot.empty() ? world->robot : r.robot, lo);
  double bx0, bx1, by0, by1;
  footprint_box(robot, bx0, bx1, by0, by1);
  // The lidar: as recorded, else the world's, mounted where the robot's URDF puts it.
  LidarConfig lidar = load_sensor_config(r.world).lidar;
  Eigen::Vector3d mount = Eigen::Vector3d::Zero();
  if (robot.X_RL.count(lidar.frame)) mount = robot.X_RL.at(lidar.frame).translation();
  double mount_yaw = 0;
  if (robot.X_RL.count(lidar.frame)) {
    const auto& R = robot.X_RL.at(lidar.frame).linear();
    mount_yaw = std::atan2(R(1, 0), R(0, 0));
  }
  if (r.has_lidar) {
    mount = r.lidar_offset;
    mount_yaw = r.lidar_yaw;
  }
  std::optional<Raycaster2D> caster;  // only to cast scans the recording lacks
  if (!r.has_lidar) caster.emplace(m);
  const double dt = 1.0 / r.fps;
  auto t_of = [&](std::size_t k) { return static_cast<std::uint64_t>(std::llround(static_cast<double>(k) * dt * 1e9)); };

  McapWriter w("", "rlnav");
  auto fox = [&](const std::string& name) { return w.add_schema(name, "jsonschema", foxglove_schema(name)); };
  const std::uint16_t s_grid = fox("foxglove.Grid"), s_tf = fox("foxglove.FrameTransform"), s_scan = fox("foxglove.LaserScan"),
                      s_scene = fox("foxglove.SceneUpdate"), s_poses = fox("foxglove.PosesInFrame"), s_log = fox("foxglove.Log");
  const std::uint16_t s_sonar = w.add_schema("rlnav.SonarRanges", "jsonschema", kSonarSchema),
                      s_cmd = w.add_schema("rlnav.Command", "jsonschema", kCommandSchema),
                      s_rew = w.add_schema("rlnav.Reward", "jsonschema", kRewardSchema);
  const std::uint16_t c_map = w.add_channel("/map", s_grid, "json"), c_tf = w.add_channel("/tf", s_tf, "json"),
                      c_scan = w.add_channel("/scan", s_scan, "json"), c_scene = w.add_channel("/scene", s_scene, "json"),
                      c_route = w.add_channel("/route", s_poses, "json"), c_path = w.add_channel("/path", s_poses, "json"),
                      c_path_ekf = w.add_channel("/path_ekf", s_poses, "json"), c_log = w.add_channel("/outcome", s_log, "json"),
                      c_sonar = w.add_channel("/sonar", s_sonar, "json"), c_cmd = w.add_channel("/command", s_cmd, "json"),
                      c_rew = w.add_channel("/reward", s_rew, "json");
  auto put = [&](std::uint16_t ch, std::uint64_t t, const json& j) { w.add_message(ch, t, t, j.dump()); };

  // The map: one byte per cell, 100 blocked, 0 free, rows from the origin up.
  {
    std::string cells(static_cast<std::size_t>(m.width) * static_cast<std::size_t>(m.height), '\0');
    for (int y = 0; y < m.height; ++y)
      for (int x = 0; x < m.width; ++x) cells[static_cast<std::size_t>(y) * m.width + x] = m.free(x, y) ? 0 : 100;
    put(c_map, 0, {{"timestamp", stamp(0)}, {"frame_id", "map"}, {"pose", pose(m.origin_x, m.origin_y, 0, 0)},
                   {"column_count", m.width}, {"cell_size", {{"x", m.resolution}, {"y", m.resolution}}},
                   {"row_stride", m.width}, {"cell_stride", 1},
                   {"fields", json::array({{{"name", "occupancy"}, {"offset", 0}, {"type", 1}}})}, {"data", base64(cells)}});
  }
  json route = {{"timestamp", stamp(0)}, {"frame_id", "map"}, {"poses", json::array()}};
  for (const auto& p : r.route) route["poses"].push_back(pose(p.x, p.y, 0, p.yaw));
  put(c_route, 0, route);

  const bool ekf = !r.ekf_poses.empty();
  double ret = 0;
  json path = {{"frame_id", "map"}, {"poses", json::array()}}, path_ekf = {{"frame_id", "odom"}, {"poses", json::array()}};
  for (std::size_t k = 0; k < r.robot_poses.size(); ++k) {
    const std::uint64_t t = t_of(k);
    const PlanarPose& g = r.robot_poses[k];
    const PlanarPose e = ekf ? r.ekf_poses[k] : g;
    // map -> odom (the EKF's frame is the map's at reset: identity), odom -> base_link (the estimate),
    // map -> base_link_true (ground truth), and the lidar on each.
    put(c_tf, t, transform(t, "map", "odom", 0, 0, 0, 0));
    put(c_tf, t, transform(t, "odom", "base_link", e.x, e.y, 0, e.yaw));
    put(c_tf, t, transform(t, "map", "base_link_true", g.x, g.y, 0, g.yaw));
    put(c_tf, t, transform(t, "base_link", "base_scan", mount.x(), mount.y(), mount.z(), mount_yaw));
    put(c_tf, t, transform(t, "base_link_true", "base_scan_true", mount.x(), mount.y(), mount.z(), mount_yaw));
    // The scan, noise-free from the true pose (as recorded, or cast now): in base_scan_true.
    std::vector<float> ranges;
    double a0 = lidar.angle_min, inc = lidar.fov / lidar.beams;
    if (r.has_lidar) {
      ranges = r.ranges[k];
      a0 = r.angle_min;
      inc = r.angle_increment;
    } else {
      std::vector<Circle> circles;
      for (std::size_t o = 0; o < r.obstacles[k].size() && o < world->dynamic_obstacles.size(); ++o)
        circles.push_back({r.obstacles[k][o].x, r.obstacles[k][o].y, world->dynamic_obstacles[o].radius});
      Eigen::Isometry3d X_RS = Eigen::Isometry3d::Identity();
      X_RS.translation() = mount;
      X_RS.linear() = Eigen::AngleAxisd(mount_yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
      const LaserScan s = scan_lidar(*caster, lidar, planar_to_3d(g) * X_RS, circles, nullptr);
      ranges.assign(s.ranges.begin(), s.ranges.end());
    }
    json rs = json::array();
    for (float v : ranges) rs.push_back(std::isfinite(v) ? static_cast<double>(v) : 0.0);  // no return: 0, as the LDS driver
    put(c_scan, t, {{"timestamp", stamp(t)}, {"frame_id", "base_scan_true"}, {"pose", pose(0, 0, 0, 0)}, {"start_angle", a0},
                    {"end_angle", a0 + inc * static_cast<double>(ranges.empty() ? 0 : ranges.size() - 1)}, {"ranges", rs},
                    {"intensities", json::array()}});
    // The robot's footprint (true pose, and the estimate as a ghost), the moving obstacles, the goal.
    json scene = {{"deletions", json::array()}, {"entities", json::array()}};
    json body = entity(t, "base_link_true", "robot");
    body["cubes"].push_back({{"pose", pose((bx0 + bx1) / 2, (by0 + by1) / 2, 0.08, 0)}, {"size", vec3(bx1 - bx0, by1 - by0, 0.16)},
                             {"color", color(0.2, 0.4, 0.9, 0.9)}});
    scene["entities"].push_back(body);
    json ghost = entity(t, "base_link", "robot_estimate");
    ghost["cubes"].push_back({{"pose", pose((bx0 + bx1) / 2, (by0 + by1) / 2, 0.08, 0)}, {"size", vec3(bx1 - bx0, by1 - by0, 0.16)},
                              {"color", color(0.9, 0.6, 0.1, 0.35)}});
    scene["entities"].push_back(ghost);
    json obstacles = entity(t, "map", "moving_obstacles");
    for (std::size_t o = 0; o < r.obstacles[k].size() && o < world->dynamic_obstacles.size(); ++o) {
      const auto& d = world->dynamic_obstacles[o];
      obstacles["cylinders"].push_back({{"pose", pose(r.obstacles[k][o].x, r.obstacles[k][o].y, d.height / 2, 0)},
                                        {"size", vec3(2 * d.radius, 2 * d.radius, d.height)}, {"bottom_scale", 1.0},
                                        {"top_scale", 1.0}, {"color", color(0.9, 0.2, 0.2, 0.9)}});
    }
    scene["entities"].push_back(obstacles);
    json goal = entity(t, "map", "goal");
    goal["cylinders"].push_back({{"pose", pose(r.goal.x, r.goal.y, 0.005, 0)},
                                 {"size", vec3(2 * world->goal_radius, 2 * world->goal_radius, 0.01)}, {"bottom_scale", 1.0},
                                 {"top_scale", 1.0}, {"color", color(0.1, 0.8, 0.2, 0.5)}});
    scene["entities"].push_back(goal);
    put(c_scene, t, scene);
    if (!r.sonar.empty()) {
      json so = json::array();
      for (float v : r.sonar[k]) so.push_back(std::isfinite(v) ? json(static_cast<double>(v)) : json(nullptr));
      put(c_sonar, t, {{"timestamp", stamp(t)}, {"frames", r.sonar_frames}, {"ranges", so}});
    }
    path["poses"].push_back(pose(g.x, g.y, 0, g.yaw));
    path_ekf["poses"].push_back(pose(e.x, e.y, 0, e.yaw));
    const bool last = k + 1 == r.robot_poses.size();
    if (k % 10 == 0 || last) {  // the driven path so far, ten times a second of simulated time at 0.1 s steps
      path["timestamp"] = path_ekf["timestamp"] = stamp(t);
      put(c_path, t, path);
      put(c_path_ekf, t, path_ekf);
    }
    if (k >= 1) {  // step k - 1's command and reward, at the time it ended
      const auto& ex = r.actions[k - 1];
      const std::vector<double> pr = k - 1 < r.proposed.size() ? r.proposed[k - 1] : ex;
      put(c_cmd, t, {{"timestamp", stamp(t)}, {"proposed", {{"v", pr[0]}, {"omega", pr[1]}}},
                     {"executed", {{"v", ex[0]}, {"omega", ex[1]}}},
                     {"filtered", k - 1 < r.filtered.size() ? static_cast<bool>(r.filtered[k - 1]) : false}});
      ret += r.rewards[k - 1];
      put(c_rew, t, {{"timestamp", stamp(t)}, {"reward", r.rewards[k - 1]}, {"return", ret}});
    }
    if (last)
      put(c_log, t, {{"timestamp", stamp(t)}, {"level", 2},
                     {"message", "episode " + std::to_string(r.episode) + " (" + r.kind + "): " +
                                     (r.outcome.empty() ? std::string("running") : r.outcome) + " after " +
                                     std::to_string(r.steps()) + " steps, return " + std::to_string(ret)},
                     {"name", "rlnav"}, {"file", source}, {"line", 0}});
  }
  return w.finish();
}

}  // namespace rlnav::exp
