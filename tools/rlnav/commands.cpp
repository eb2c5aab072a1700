#include "tools/rlnav/commands.hpp"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <thread>
#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "core/fs.hpp"
#include "core/text.hpp"
#include "experiments/run/config.hpp"
#include "experiments/run/planner.hpp"
#include "experiments/run/report_json.hpp"
#include "experiments/run/run.hpp"
#include "experiments/run/soak.hpp"
#include "experiments/study/slurm.hpp"
#include "experiments/study/plot_runs.hpp"
#include "experiments/study/summary.hpp"
#include "experiments/study/sweep.hpp"
#if RLNAV_HAVE_RENDER
#include "experiments/media/film.hpp"
#include "experiments/paper/reproduce.hpp"
#endif
#include "sim/env/feasibility.hpp"
#include "sim/env/robot_env.hpp"
#include "sim/gen/barn.hpp"
#include "sim/gen/difficulty.hpp"
#include "sim/gen/generate.hpp"
#include "sim/gen/mix.hpp"
#include "experiments/export/episode_mcap.hpp"
#include "experiments/export/policy_export.hpp"
#include "sim/fusion/pipeline.hpp"
#include "sim/physics/physics_sim.hpp"
#include "sim/plan/any_angle.hpp"
#include "sim/plan/astar.hpp"
#include "sim/robot/footprint.hpp"
#include "sim/robot/robot_model.hpp"
#include "sim/world/npy.hpp"
#include "sim/world/sdf.hpp"
#include "sim/world/world.hpp"
#include "sim/world/yaml_reader.hpp"

namespace rlnav::cli {

namespace fs = std::filesystem;

// --seed: the whole uint64 range, exactly (a long long option saturated every seed >= 2^63 to one).
static std::uint64_t seed_arg(const std::string& text) {
  std::uint64_t v = 0;
  if (!parse_uint64(text, v)) throw InputError("--seed " + text + ": expected an integer in 0..18446744073709551615");
  return v;
}

static std::string cell_str(CellXY c) { return "(" + std::to_string(c.x) + ", " + std::to_string(c.y) + ")"; }

static void print_map_summary(const GridMap& m) {
  std::printf("  size %dx%d cells, resolution %g m, origin (%g, %g) m\n", m.width, m.height, m.resolution, m.origin_x,
              m.origin_y);
  std::printf("  cells: %zu free, %zu occupied, %zu unknown\n", m.count(Cell::Free), m.count(Cell::Occupied),
              m.count(Cell::Unknown));
}

static const char* joint_type(RobotJoint::Type t) {
  switch (t) {
    case RobotJoint::Type::Fixed: return "fixed";
    case RobotJoint::Type::Continuous: return "continuous";
    case RobotJoint::Type::Revolute: return "revolute";
    case RobotJoint::Type::Prismatic: return "prismatic";
    case RobotJoint::Type::Other: return "other";
  }
  return "?";
}

int robot_info(const RobotInfoArgs& a) {
  RobotLoadOptions opt;
  opt.package_path = a.package_path;
  const RobotModel r = load_robot(a.urdf, opt);
  for (const auto& w : r.warnings) std::fprintf(stderr, "rlnav: warning: %s: %s\n", a.urdf.c_str(), w.c_str());
  if (a.json) {
    nlohmann::json j;
    j["name"] = r.name;
    j["file"] = r.file;
    j["root"] = r.root;
    j["mass"] = r.total_mass();
    j["links"] = nlohmann::json::array();
    for (const auto& l : r.links) {
      const auto& p = r.X_RL.at(l.name).translation();
      j["links"].push_back({{"name", l.name}, {"mass", l.mass}, {"visuals", l.visual.size()},
                            {"collisions", l.collision.size()}, {"origin", {p.x(), p.y(), p.z()}}});
    }
    j["joints"] = nlohmann::json::array();
    for (const auto& jt : r.joints)
      j["joints"].push_back({{"name", jt.name}, {"type", joint_type(jt.type)}, {"parent", jt.parent}, {"child", jt.child},
                             {"axis", {jt.axis.x(), jt.axis.y(), jt.axis.z()}}});
    j["wheel_radius"] = r.wheels ? nlohmann::json(r.wheels->radius) : nlohmann::json(nullptr);
    j["wheel_separation"] = r.wheels ? nlohmann::json(r.wheels->separation) : nlohmann::json(nullptr);
    j["wheel_joints"] = r.wheels ? nlohmann::json({r.wheels->left_joint, r.wheels->right_joint}) : nlohmann::json(nullptr);
    j["sensor_frames"] = nlohmann::json::object();
    for (const auto& f : r.sensor_frames()) {
      const auto& X = r.X_RL.at(f);
      const double yaw = planar_from_3d(X).yaw;
      j["sensor_frames"][f] = {{"xyz", {X.translation().x(), X.translation().y(), X.translation().z()}}, {"yaw", yaw}};
    }
    j["warnings"] = r.warnings;
    std::printf("%s\n", j.dump(2).c_str());
    return 0;
  }
  std::printf("%s: robot '%s', root '%s', %zu links, %zu joints, mass %.4f kg\n", a.urdf.c_str(), r.name.c_str(),
              r.root.c_str(), r.links.size(), r.joints.size(), r.total_mass());
  for (const auto& l : r.links)
    std::printf("  link %-22s mass %.5f kg  %zu visual, %zu collision\n", l.name.c_str(), l.mass, l.visual.size(),
                l.collision.size());
  for (const auto& jt : r.joints)
    std::printf("  joint %-21s %-10s %s -> %s\n", jt.name.c_str(), joint_type(jt.type), jt.parent.c_str(), jt.child.c_str());
  if (r.wheels)
    std::printf("  drive wheels: %s / %s, radius %.4f m, separation %.4f m\n", r.wheels->left_joint.c_str(),
                r.wheels->right_joint.c_str(), r.wheels->radius, r.wheels->separation);
  else
    std::printf("  drive wheels: none found\n");
  if (r.wheels) {
    const PhysicsOptions o = options_for_robot(r);
    const double top = std::min(o.limits.v_max, o.limits.wheel_speed_max * r.wheels->radius);
    const double spin = std::min(o.limits.omega_max, o.limits.wheel_speed_max * r.wheels->radius / (r.wheels->separation / 2));
    std::printf("  drive limits: %.2f m/s, %.2f rad/s, wheels %.2f rad/s and %.1f N m (%s): top speed %.3f m/s, %.2f rad/s in place\n",
                o.limits.v_max, o.limits.omega_max, o.limits.wheel_speed_max, o.wheel_torque_max, drive_limits_source(r).c_str(), top, spin);
  }
  for (const auto& f : r.sensor_frames()) {
    const auto& p = r.X_RL.at(f).translation();
    std::printf("  sensor frame %s at (%.3f, %.3f, %.3f) m\n", f.c_str(), p.x(), p.y(), p.z());
  }
  return 0;
}

int check(const std::vector<std::string>& files, const std::vector<std::string>& package_path) {
  for (const auto& f : files) {
    const std::string ext = fs::path(f).extension().string();
    if (ext == ".urdf") {
      RobotInfoArgs ra;
      ra.urdf = f;
      ra.package_path = package_path;
      robot_info(ra);
      continue;
    }
    if (ext == ".txt") {
      const GridMap m = load_ascii_map(f);
      std::printf("%s: ASCII map\n", f.c_str());
      print_map_summary(m);
      if (m.start) std::printf("  start %s\n", cell_str(*m.start).c_str());
      if (m.goal) std::printf("  goal %s\n", cell_str(*m.goal).c_str());
      continue;
    }
    if (ext != ".yaml" && ext != ".yml")
      throw InputError(f + ": unknown file type '" + ext + "' (expected .txt map, .yaml map/world/run config, .urdf robot)");
    const YAML::Node n = load_yaml_file(f);
    if (!n.IsMap()) throw InputError(f + ": expected a mapping of keys");
    if (n["image"]) {
      const GridMap m = load_ros_map(f);
      std::printf("%s: map_server map\n", f.c_str());
      print_map_summary(m);
    } else if (n["map"]) {
      const auto w = load_world(f);
      std::printf("%s: world (map %s)\n", f.c_str(), w->map_file.c_str());
      print_map_summary(w->map);
      std::printf("  start %s yaw %g, goal %s, max_steps %d\n", cell_str(w->start).c_str(), w->start_yaw,
                  cell_str(w->goal).c_str(), w->max_steps);
      const auto p = astar(w->map, w->start, w->goal);
      if (p) {
        std::printf("  shortest path %.4f cells (%.3f m)\n", p->length, p->length * w->map.resolution);
        const GridMap& m = w->map;
        const double l = AnyAngle(m).shortest_m(m.center_x(w->start.x), m.center_y(w->start.y), m.center_x(w->goal.x),
                                                m.center_y(w->goal.y));
        std::printf("  physics SPL reference %.3f m (a point's shortest path, %.3f m, less the goal radius)\n",
                    to_goal_disk_m(l, w->goal_radius), l);
      } else std::printf("  WARNING: the goal is not reachable from the start\n");
      std::printf("  dynamic obstacles: %zu\n", w->dynamic_obstacles.size());
      const SensorConfig sc = load_sensor_config(f);  // validates the sensors: section
      std::printf("  physics %g Hz, control step %g s; sensor noise %s\n", 1.0 / w->physics_dt, w->control_dt,
                  sc.noise ? "on" : "off");
      if (!w->robot.empty()) {
        // Every validation `sense`, `drive` and the physics tier run: the robot, then the sensors
        // on it (frames the robot must have, the IMU rate against the physics rate).
        const auto r = load_world_robot(*w, "", package_path);
        const PhysicsSim sim(w, r, options_for_robot(*r));
        const SensorSuite sensors(sim, sc, 0);
        std::printf("  robot %s (%s)\n", r->name.c_str(), w->robot.c_str());
        const Feasibility fe = physics_feasibility(*w, *r, sim.options().limits);
        std::printf("  physics time limit %.1f s%s\n", fe.time_limit_s,
                    w->time_limit_s > 0 ? "" : " (no time_limit_s: max_steps x control step)");
        if (fe.body_passes)
          std::printf("  route for the robot's %.3f m width: %.2f m, %.1f s at its top speed of %.3f m/s\n", 2 * fe.half_width_m,
                      fe.route_m, fe.time_needed_s, fe.top_speed);
        for (const auto& m : fe.warnings) std::printf("  WARNING: %s\n", m.c_str());
        if (!fe.impossible.empty())
          throw NoAnswer(f + ": no physics episode can succeed: " + fe.impossible.front());
      }
    } else if (n["agent"]) {
      const auto c = exp::load_run_config(f);
      const auto w = load_world(c.world);
      std::printf("%s: run config\n  agent %s, world %s, seed %llu, %d training episodes\n", f.c_str(),
                  c.agent.type.c_str(), c.world.c_str(), static_cast<unsigned long long>(c.seed), c.train.episodes);
    } else {
      throw InputError(f + ": not a map_server map (no 'image'), world (no 'map') or run config (no 'agent')");
    }
  }
  return 0;
}

std::pair<int, int> parse_int_pair(const std::string& s, const std::string& option) {
  const auto [a, b] = parse_double_pair(s, option);
  if (a != std::floor(a) || b != std::floor(b) || std::abs(a) > 1e9 || std::abs(b) > 1e9)
    throw InputError(option + " '" + s + "': expected two whole numbers X,Y");
  return {static_cast<int>(a), static_cast<int>(b)};
}

std::vector<double> parse_doubles(const std::string& s, const std::string& option, std::size_t n) {
  std::vector<double> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = s.find(',', start);
    const std::string t = s.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    double v = 0;
    std::string why;
    if (!parse_double(t, v, why)) throw InputError(option + " '" + s + "': '" + t + "' is " + why);
    out.push_back(v);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (out.size() != n) throw InputError(option + " '" + s + "': expected " + std::to_string(n) + " comma-separated numbers");
  return out;
}

std::pair<double, double> parse_double_pair(const std::string& s, const std::string& option) {
  const auto comma = s.find(',');
  if (comma == std::string::npos) throw InputError(option + " '" + s + "': expected X,Y");
  auto num = [&](const std::string& t) {
    double v = 0;
    std::string why;
    if (!parse_double(t, v, why)) throw InputError(option + " '" + s + "': '" + t + "' is " + why);
    return v;
  };
  return {num(s.substr(0, comma)), num(s.substr(comma + 1))};
}

int plan(const PlanArgs& a) {
  GridMap m;
  const std::string ext = fs::path(a.map).extension().string();
  if (ext == ".yaml" || ext == ".yml") {
    const YAML::Node n = load_yaml_file(a.map);
    if (!n.IsMap()) throw InputError(a.map + ": expected a mapping of keys (a world or a map_server map)");
    m = n["image"] ? load_map(a.map) : load_world(a.map)->map;
  } else {
    m = load_map(a.map);
  }
  const auto [sx, sy] = parse_int_pair(a.start, "--start");
  const auto [gx, gy] = parse_int_pair(a.goal, "--goal");
  const CellXY s{sx, sy}, g{gx, gy};
  for (auto [c, name] : {std::pair{s, "--start"}, std::pair{g, "--goal"}}) {
    if (!m.in_bounds(c))
      throw InputError(std::string(name) + " " + cell_str(c) + ": outside the " + std::to_string(m.width) + "x" +
                       std::to_string(m.height) + " map " + a.map);
    if (!m.free(c)) throw InputError(std::string(name) + " " + cell_str(c) + ": not a free cell in " + a.map);
  }
  const auto p = astar(m, s, g);
  if (!p) throw NoAnswer("no path from " + cell_str(s) + " to " + cell_str(g) + " in " + a.map);
  if (a.json) {
    nlohmann::json j;
    j["length_cells"] = p->length;
    j["length_m"] = p->length * m.resolution;
    j["path"] = nlohmann::json::array();
    for (CellXY c : p->cells) j["path"].push_back({c.x, c.y});
    std::printf("%s\n", j.dump().c_str());
  } else {
    std::printf("length %.6f cells (%.6f m), %zu cells\n", p->length, p->length * m.resolution, p->cells.size());
    for (CellXY c : p->cells) std::printf("%d,%d\n", c.x, c.y);
  }
  return 0;
}

int sense(const SenseArgs& a) {
  const auto world = load_world(a.world);
  auto robot = load_world_robot(*world, a.robot, a.package_path);
  SensorConfig sc = load_sensor_config(a.world);
  if (a.noise != "on" && a.noise != "off") throw InputError("--noise '" + a.noise + "': expected on or off");
  if (a.noise == "off") sc.noise = false;
  PhysicsSim sim(world, robot, options_for_robot(*robot));
  if (!a.pose.empty()) {
    const auto xyz = parse_doubles(a.pose, "--pose", 3);
    const CellXY c = world->map.cell_at(xyz[0], xyz[1]);
    if (!world->map.free(c)) throw InputError("--pose " + a.pose + ": not in a free cell of " + a.world);
    sim.reset({xyz[0], xyz[1], xyz[2]});
  }
  SensorSuite sensors(sim, sc, seed_arg(a.seed));
  Perception perception(sensors, sim);
  const nlohmann::json j = exp::sensor_reading(sensors, sim.pose(), perception);
  if (a.json) {
    std::printf("%s\n", j.dump().c_str());
    return 0;
  }
  // A short summary; every value is in --json.
  const LaserScan& l = sensors.lidar();
  double nearest = INFINITY, at = 0;
  int returns = 0;
  for (std::size_t i = 0; i < l.ranges.size(); ++i)
    if (std::isfinite(l.ranges[i]) && l.ranges[i] > 0) {
      ++returns;
      if (l.ranges[i] < nearest) nearest = l.ranges[i], at = l.angle_min + static_cast<double>(i) * l.angle_increment;
    }
  const PlanarPose p = sim.pose();
  std::printf("pose: x %.4f m, y %.4f m, yaw %.4f rad (noise %s, seed %s)\n", p.x, p.y, p.yaw, sc.noise ? "on" : "off",
              a.seed.c_str());
  std::printf("lidar: %zu beams, %d returns", l.ranges.size(), returns);
  if (returns > 0) std::printf(", nearest %.3f m at %.1f deg (sensor frame)", nearest, at * 180.0 / M_PI);
  std::printf("\nultrasonic:");
  for (const RangeReading& u : sensors.ultrasonic())
    std::printf(" %s %s", u.frame.c_str(), std::isfinite(u.range) ? (shortest_text(std::round(u.range * 1000) / 1000) + " m").c_str()
                                                              : u.range < 0 ? "too close" : "no echo");
  const ImuReading& m = sensors.imu();
  std::printf("\nimu: angular velocity %.4f %.4f %.4f rad/s, specific force %.3f %.3f %.3f m/s^2\n",
              m.angular_velocity.x(), m.angular_velocity.y(), m.angular_velocity.z(), m.linear_acceleration.x(),
              m.linear_acceleration.y(), m.linear_acceleration.z());
  std::printf("encoders: left %lld, right %lld ticks (%d per revolution)\n", static_cast<long long>(sensors.encoders().left),
              static_cast<long long>(sensors.encoders().right), static_cast<int>(sensors.encoders().ticks_per_rev));
  std::printf("state: %zu values (--json for every value)\n", perception.state().size());
  return 0;
}

int drive(const DriveArgs& a) {
  const auto world = load_world(a.world);
  auto robot = load_world_robot(*world, a.robot, a.package_path);
  const auto [v, omega] = parse_double_pair(a.cmd, "--cmd");
  if (a.seconds != 0) check_drive_seconds(*world, a.seconds);  // 0: place the robot, print its pose
  PhysicsSim sim(world, robot, options_for_robot(*robot));
  const long long n = std::llround(a.seconds / world->control_dt);
  Contacts seen;
  for (long long i = 0; i < n; ++i) {
    sim.step(v, omega);
    seen.wall = seen.wall || sim.contacts().wall;
    seen.obstacle = seen.obstacle || sim.contacts().obstacle;
  }
  const PlanarPose p = sim.pose();
  const ContactKind last = sim.contacts().kind();
  if (a.json) {
    nlohmann::json j;
    j["x"] = p.x;
    j["y"] = p.y;
    j["yaw"] = p.yaw;
    j["contact"] = last == ContactKind::None ? nlohmann::json(nullptr) : nlohmann::json(contact_name(last));
    j["touched_wall"] = seen.wall;
    j["touched_obstacle"] = seen.obstacle;
    j["time"] = sim.time();
    j["steps"] = n;
    j["v"] = sim.drive().v();
    j["omega"] = sim.drive().omega();
    j["wheel_angles"] = {sim.wheel_angle_left(), sim.wheel_angle_right()};
    std::printf("%s\n", j.dump().c_str());
  } else {
    std::printf("after %.3f s (%lld control steps): x %.4f m, y %.4f m, yaw %.4f rad; contact %s "
                "(touched a wall: %s, an obstacle: %s)\n",
                sim.time(), n, p.x, p.y, p.yaw, contact_name(last), seen.wall ? "yes" : "no",
                seen.obstacle ? "yes" : "no");
  }
  return 0;
}

namespace {

volatile std::sig_atomic_t g_stop = 0;

// First SIGINT/SIGTERM: finish the step, checkpoint, exit 128 + signal. A second one: at once.
extern "C" void on_stop_signal(int sig) {
  if (g_stop != 0) ::_exit(128 + sig);
  g_stop = sig;
}

// usr1: also SIGUSR1 (a Slurm array task's time-limit warning).
struct StopSignals {
  explicit StopSignals(bool usr1 = false) : usr1_(usr1) {
    struct sigaction sa {};
    sa.sa_handler = on_stop_signal;
    sigemptyset(&sa.sa_mask);
    ::sigaction(SIGINT, &sa, &old_int);
    ::sigaction(SIGTERM, &sa, &old_term);
    if (usr1_) ::sigaction(SIGUSR1, &sa, &old_usr1);
  }
  ~StopSignals() {
    ::sigaction(SIGINT, &old_int, nullptr);
    ::sigaction(SIGTERM, &old_term, nullptr);
    if (usr1_) ::sigaction(SIGUSR1, &old_usr1, nullptr);
  }
  bool usr1_;
  struct sigaction old_int {}, old_term {}, old_usr1 {};
};

}  // namespace

int run(const RunArgs& a) {
  if (a.config.empty() == a.resume.empty()) throw InputError("run: give a config file or --resume RUN_DIR");
  if (a.allow_config_change && a.resume.empty()) throw InputError("--allow-config-change: only with --resume");
  exp::RunOptions opt;
  opt.quiet = a.quiet;
  opt.stop = &g_stop;
  const StopSignals signals;
  exp::RunResult r;
  if (!a.resume.empty()) {
    exp::ResumeOptions ro;
    ro.overrides = a.sets;
    ro.allow_config_change = a.allow_config_change;
    r = exp::resume_training(a.resume, ro, opt);
    if (r.already_finished) {
      std::printf("run folder: %s\nalready finished (%d episodes): nothing to do\n", r.dir.c_str(), r.episodes_done);
      return 0;
    }
  } else {
    std::vector<std::string> sets = a.sets;
    if (!a.seed.empty()) sets.push_back("seed=" + std::to_string(seed_arg(a.seed)));
    const auto cfg = exp::load_run_config(a.config, sets);
    opt.out_dir = a.out;
    r = exp::run_training(cfg, opt);
  }
  if (r.interrupted) {
    std::fprintf(stderr, "\nrlnav: %s at %s: checkpoint written (%.1f MB in %.3f s); continue with: rlnav run --resume %s\n",
                 r.interrupted == SIGINT ? "interrupted (SIGINT)" : r.interrupted == SIGTERM ? "terminated (SIGTERM)" : "stopped",
                 r.stopped_at.c_str(), static_cast<double>(r.checkpoint_bytes) / 1e6, r.checkpoint_seconds, r.dir.c_str());
    return 128 + r.interrupted;
  }
  const auto& m = r.metrics;
  std::printf("run folder: %s\n", r.dir.c_str());
  // Which policy the checkpoint holds comes first: it is what eval and render use.
  if (r.kept_episode > 0)
    std::printf("checkpoint: the kept policy (train.keep_best) of episode %d, test success %.2f over %d episodes; eval and render use it\n",
                r.kept_episode, r.kept_success, r.test_episodes);
  else
    std::printf("checkpoint: the policy after the last episode\n");
  std::printf("training: final_success %.3f (greedy, %d one-episode evaluations in the last %d episodes)  converged %s at episode %d  "
              "path_ratio %s  cpu %.3fs\n",
              m.final_success, m.final_evaluations, std::min(m.episodes, exp::kFinalWindow), m.converged ? "yes" : "no",
              m.episodes_to_converge, md_number(m.path_ratio, "%.4f").c_str(), r.rows.back().cpu_time_s);
  return 0;
}

int soak(const SoakArgs& a) {
  const exp::RunConfig cfg = exp::load_run_config(a.config, a.sets);
  const exp::SoakResult r = exp::soak(cfg, a.steps, a.episodes, seed_arg(a.seed));
  if (a.json) {
    nlohmann::json j;
    j["steps"] = r.steps;
    j["episodes"] = r.episodes;
    j["rss_start_mb"] = r.rss_start_mb;
    j["rss_warm_mb"] = r.rss_warm_mb;
    j["rss_end_mb"] = r.rss_end_mb;
    j["seconds"] = r.seconds;
    std::printf("%s\n", j.dump().c_str());
  } else {
    std::printf("%lld steps, %lld episodes (%s tier) in %.1f s: resident memory %.1f MiB at start, %.1f after a tenth, "
                "%.1f at the end\n",
                r.steps, r.episodes, to_string(cfg.tier), r.seconds, r.rss_start_mb, r.rss_warm_mb, r.rss_end_mb);
  }
  return 0;
}

static void recordings_to_mcap(const fs::path& dir, int record);

int eval(const EvalArgs& a) {
  const bool planner = !a.planner.empty();
  if (planner == !a.checkpoint.empty())
    throw InputError(planner ? "give a checkpoint or --planner, not both" : "give a checkpoint (RUN_DIR/checkpoint.bin) or --planner NAME");
  if (!planner && !a.config.empty()) throw InputError("--config: only with --planner (a checkpoint is read with its run folder's config)");
  if (a.mcap && a.record <= 0) throw InputError("--mcap: with --record K (the recorded episodes are what it converts)");
  const std::string rec_dir =
      a.record <= 0 ? ""
      : planner     ? (fs::path("eval_recordings") / a.planner).string()
                    : exp::RunDir(fs::path(a.checkpoint).parent_path()).eval_recordings().string();
  const std::uint64_t seed = seed_arg(a.seed);
  Randomization perturb;
  for (const auto& p : a.perturb) apply_perturbation(p, "--perturb", perturb);
  const exp::CheckpointEval e =
      planner ? exp::evaluate_planner(a.planner, a.config, a.worlds, a.episodes, seed, a.random_pairs, rec_dir, a.record, perturb)
              : exp::evaluate_checkpoint(a.checkpoint, a.worlds, a.episodes, seed, a.random_pairs, rec_dir, a.record, perturb);
  const std::string source = planner ? "planner " + a.planner : a.checkpoint;
  if (a.mcap) recordings_to_mcap(rec_dir, a.record);
  if (a.json) {
    std::printf("%s\n", exp::eval_report(source, a.random_pairs, seed, e).dump().c_str());
    return 0;
  }
  if (perturb.any()) std::printf("perturbed: %s\n", randomization_text(perturb).c_str());
  auto line = [&](const char* what, const exp::EvalSummary& s) {
    std::printf("%s%d episodes (%s tier%s): success %.3f [95%% CI %.3f, %.3f], wall %.3f, obstacle %.3f, time limit %.3f, "
                "diverged %.3f\n  SPL %.3f, mean path %s m, mean time to goal %s s (%s x the reference at top speed)\n",
                what, s.episodes, to_string(e.cfg.tier), a.random_pairs ? ", random pairs" : "", s.success_rate, s.success_lo,
                s.success_hi, s.wall_rate, s.obstacle_rate, s.time_limit_rate, s.diverged_rate, s.spl,
                md_number(s.mean_path_m, "%.2f").c_str(), md_number(s.mean_time_to_goal_s, "%.1f").c_str(),
                md_number(s.mean_time_ratio, "%.2f").c_str());
  };
  std::printf("%s: %s\n", source.c_str(), e.policy.c_str());
  if (e.worlds.size() > 1)
    for (const auto& [w, s] : e.worlds) line((fs::path(w).filename().string() + ": ").c_str(), s);
  line(e.worlds.size() > 1 ? "all worlds: " : "", e.pooled);
  std::printf("(%.1f s wall)\n", e.wall_time_s);
  return 0;
}

namespace {
// This binary's path, for the child processes a study runs (argv[0] when /proc is missing).
std::string executable_path(const std::string& argv0) {
  std::error_code ec;
  const auto self = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::absolute(argv0).string() : self.string();
}
}  // namespace

#if RLNAV_HAVE_RENDER
int reproduce(const ReproduceArgs& a, const std::string& self_exe) {
  exp::ReproduceOptions o;
  const bool phys = a.what == "physics";
  o.out = !a.out.empty() ? a.out : phys ? "reproduce/physics" : "reproduce/paper";
  o.seeds = a.seeds;  // 0: the spec's
  o.backend = a.backend;
  o.spec = a.spec;
  o.jobs = a.jobs;
  o.episodes = a.episodes;
  o.eval_episodes = a.eval_episodes;
  o.perturbations = a.perturbations;
  o.only = a.only;
  o.rlnav_exe = executable_path(self_exe);
  o.suites = a.suites;
  o.barn = a.barn;
  if (!a.perturbations.empty() && a.what != "robustness") throw InputError("--perturbations: only for reproduce robustness");
  if ((!a.suites.empty() || !a.barn.empty()) && a.what != "generalization")
    throw InputError(std::string(a.suites.empty() ? "--barn" : "--suites") + ": only for reproduce generalization");
  if (a.what == "generalization") {
    if (a.out.empty()) o.out = "reproduce/generalization";
    return exp::reproduce_generalization(o);
  }
  if (a.what == "robustness") {
    if (a.out.empty()) o.out = "reproduce/robustness";
    return exp::reproduce_robustness(o);
  }
  return phys ? exp::reproduce_physics(o) : exp::reproduce_paper(o);
}

int render(const RenderArgs& a) {
  // The whole text is checked (a long long option reported 2^64 + 1 as 2^63 - 1).
  long long episode = -1;
  if (!a.episode.empty()) {
    std::uint64_t e = 0;
    if (!parse_uint64(a.episode, e) || e > 1000000000ULL)
      throw InputError("--episode " + a.episode + ": expected an integer in 0..1000000000");
    episode = static_cast<long long>(e);
  }
  const bool from_run = !a.run_dir.empty(), from_cmd = !a.cmd.empty(), from_ckpt = !a.checkpoint.empty();
  if (from_run + from_cmd + from_ckpt != 1)
    throw InputError("render: give exactly one of RUN_DIR (with --episode), --cmd (with --world and --seconds) or --checkpoint");
  if (a.out.empty() && a.frames.empty()) throw InputError("render: give --out FILE.mp4, --frames DIR or both");
  check_frame_size(a.width, a.height);  // before any simulation, so a bad size fails at once
  // ffmpeg refuses rates far below one frame a second (1e-300 drew every frame, then failed).
  if (a.fps != 0 && !(a.fps >= 0.1 && a.fps <= 1000)) throw InputError("--fps: must be in [0.1, 1000]");
  if (a.camera != "top" && a.camera != "chase") throw InputError("--camera '" + a.camera + "': expected top or chase");
  // Options of another mode are refused, not ignored.
  if (!from_cmd && !a.robot.empty())
    throw InputError("render: --robot is for --cmd (a run folder's or checkpoint's episode keeps its own robot)");
  if (!from_run && a.eval) throw InputError("render: --eval is for a run folder's recorded episodes");
  if (from_cmd && episode >= 0) throw InputError("render --cmd: --episode is for a run folder");
  // Frames of an earlier render would mix with this one's: refused (files are never deleted).
  if (!a.frames.empty() && fs::is_directory(a.frames)) {
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(a.frames, ec)) {
      const std::string n = e.path().filename().string();
      if (n.rfind("frame_", 0) == 0 && e.path().extension() == ".png")
        throw InputError("--frames " + a.frames + ": already holds frames (" + n +
                         "); choose an empty folder or remove them");
    }
  }
  exp::EpisodeRecord rec;
  // A recording file itself (rlnav eval --record's test_NNNNNN.json, or any episode's): one command.
  const bool from_file = from_run && fs::path(a.run_dir).extension() == ".json" && !input_is_directory(a.run_dir);
  if (from_file) {
    if (episode >= 0 || a.eval) throw InputError("render " + a.run_dir + ": a recording file is one episode (no --episode or --eval)");
    if (a.seconds > 0) throw InputError("render " + a.run_dir + ": --seconds is for --cmd");
    if (!input_exists(a.run_dir)) throw InputError(a.run_dir + ": no such recording");
    rec = exp::load_record(a.run_dir);
    if (!a.world.empty()) {
      if (!input_exists(a.world)) throw InputError("--world " + a.world + ": file not found");
      rec.world = fs::absolute(a.world).lexically_normal().string();
    }
    if (a.lidar && !rec.has_lidar) throw InputError(a.run_dir + ": recorded without lidar");
  } else if (from_run) {
    if (episode < 0) throw InputError("render " + a.run_dir + ": --episode N is required (or give a recording file)");
    if (a.seconds > 0) throw InputError("render " + a.run_dir + ": --seconds is for --cmd");
    const exp::RunDir run(a.run_dir);
    if (!fs::is_directory(a.run_dir)) throw InputError(a.run_dir + ": no such run folder");
    const std::string kind = a.eval ? "eval" : "train";
    const fs::path file = run.recording(kind, episode);
    if (!fs::exists(file)) {
      std::string list;
      for (const auto h : run.recorded(kind)) list += (list.empty() ? "" : ", ") + std::to_string(h);
      throw InputError(a.run_dir + ": episode " + std::to_string(episode) + (a.eval ? " (eval)" : "") +
                       " was not recorded; recorded: " + (list.empty() ? "none (see the run config's record: key)" : list));
    }
    rec = exp::load_record(file.string());
    if (!a.world.empty()) {
      // A run folder copied from elsewhere: the world (and, when it is not at its old path
      // either, the robot) from here.
      if (!input_exists(a.world)) throw InputError("--world " + a.world + ": file not found");
      rec.world = fs::absolute(a.world).lexically_normal().string();
      if (rec.tier == Tier::Physics && !input_exists(rec.robot)) {
        const auto w = load_world(rec.world);
        if (w->robot.empty()) throw InputError("--world " + a.world + ": names no robot, and the recording's " + rec.robot + " is gone");
        rec.robot = w->robot;
      }
    }
    if (a.lidar && !rec.has_lidar)
      throw InputError(file.string() + ": recorded without lidar (set record.lidar: true in the run config)");
  } else if (from_cmd) {
    if (a.world.empty()) throw InputError("render --cmd: --world is required");
    if (a.seconds <= 0) throw InputError("render --cmd: --seconds T (> 0) is required");
    const auto [v, omega] = parse_double_pair(a.cmd, "--cmd");
    rec = exp::drive_episode(a.world, a.robot, a.package_path, v, omega, a.seconds, a.lidar);
  } else {
    if (episode >= 0 || a.seconds > 0) throw InputError("render --checkpoint: --episode and --seconds do not apply");
    rec = exp::greedy_episode(a.checkpoint, a.world, a.lidar);
  }
  exp::FilmOptions fo;
  fo.render.width = a.width;
  fo.render.height = a.height;
  fo.render.camera = a.camera == "chase" ? CameraKind::Chase : CameraKind::Top;
  fo.mp4 = a.out;
  fo.frames_dir = a.frames;
  fo.fps = a.fps;
  fo.overlay = !a.no_overlay;
  fo.package_path = a.package_path;
  const auto r = exp::film(rec, fo);
  const bool policy = rec.kind == "policy" || rec.kind == "kept policy";
  std::printf("%s%s%s: %d frames %dx%d at %g fps (%s %s %s%d, %d steps, outcome %s) in %.2f s; %s\n", a.out.c_str(),
              !a.out.empty() && !a.frames.empty() ? " and " : "", a.frames.c_str(), r.frames, a.width, a.height,
              a.fps > 0 ? a.fps : rec.fps, to_string(rec.tier), rec.kind.c_str(), policy ? "of episode " : "", rec.episode, rec.steps(),
              rec.outcome.empty() ? "-" : rec.outcome.c_str(), r.seconds, r.gl.c_str());
  return 0;
}
#else
int reproduce(const ReproduceArgs&, const std::string&) {
  throw InputError("reproduce: this rlnav was built without rendering (-DRLNAV_RENDER=OFF); its reports film episodes");
}
int render(const RenderArgs&) { throw InputError("render: this rlnav was built without rendering (-DRLNAV_RENDER=OFF)"); }
#endif

int sweep(const SweepArgs& a, const std::string& self_exe) {
  if (a.spec.empty()) throw InputError("sweep: give a sweep spec (YAML), or the status / summarize subcommand");
  exp::SweepOptions o;
  o.backend = a.backend;
  if (a.backend == "slurm") {
    o.slurm = exp::load_sweep_spec(a.spec).slurm;
    if (!a.time.empty()) o.slurm.time = a.time;
    if (!a.mem.empty()) o.slurm.mem = a.mem;
    if (!a.partition.empty()) o.slurm.partition = a.partition;
    if (!a.account.empty()) o.slurm.account = a.account;
    if (!a.qos.empty()) o.slurm.qos = a.qos;
    if (a.cpus_per_task > 0) o.slurm.cpus_per_task = a.cpus_per_task;
    if (a.pack > 0) o.slurm.pack = a.pack;
    o.slurm_set = true;
  }
  o.out = a.out;
  o.jobs = a.jobs;
  o.dry_run = a.dry_run;
  o.resume = a.resume;
  o.retry_failed = a.retry_failed;
  o.rlnav_exe = executable_path(self_exe);
  return exp::run_sweep(a.spec, o);
}

int sweep_status(const SweepArgs& a) { return exp::sweep_status(a.dir); }

int sweep_run_task(const SweepArgs& a) {
  const StopSignals signals(true);
  return exp::run_sweep_task(a.dir, a.tasks, a.index, &g_stop);
}

int plot(const std::vector<std::string>& runs, const std::string& out) {
  const std::string csv = exp::plot_runs(runs, out);
  std::printf("%s: learning curves of %zu run%s (the numbers in %s)\n", out.c_str(), runs.size(), runs.size() == 1 ? "" : "s",
              csv.c_str());
  return 0;
}

// The header of worlds.csv; a folder's file is merged with what is written into it.
static const char* kWorldsCsvHeader =
    "file,kind,seed,width,height,cell_m,start_x,start_y,goal_x,goal_y,route_m,spl_reference_m,moving,time_limit_s,"
    "closest_wall_m,visibility_m,dispersion,characteristic_dimension_m,tortuosity,attempts,params";

// One world's row: `d` its difficulty, `spl_reference_m` the shortest way to its goal disk.
static std::string worlds_csv_row(const std::string& file, const std::string& kind, std::uint64_t seed, const GridMap& m,
                                  double route_m, double spl_reference_m, std::size_t moving, double time_limit_s,
                                  const Difficulty& d, int attempts, const std::string& params) {
  std::ostringstream row;
  row << file << "," << kind << "," << seed << "," << m.width << "," << m.height << "," << csv_number(m.resolution) << ","
      << m.start->x << "," << m.start->y << "," << m.goal->x << "," << m.goal->y << "," << csv_number(route_m, "%.4f") << ","
      << csv_number(spl_reference_m, "%.4f") << "," << moving << "," << csv_number(time_limit_s) << ","
      << csv_number(d.closest_wall_m, "%.4f") << "," << csv_number(d.visibility_m, "%.4f") << "," << csv_number(d.dispersion, "%.4f")
      << "," << csv_number(d.characteristic_dimension_m, "%.4f") << "," << csv_number(d.tortuosity, "%.4f") << "," << attempts
      << "," << params;
  return row.str();
}

int worlds_kinds() {
  for (const std::string& k : generator_kinds()) {
    std::printf("%s\n", k.c_str());
    for (const GenParam& p : generator_params(k))
      std::printf("  %-16s %-8s in [%s, %s]%s  %s\n", p.name.c_str(), csv_number(p.value).c_str(), csv_number(p.lo).c_str(),
                  csv_number(p.hi).c_str(), p.integer ? ", whole" : "", p.doc.c_str());
  }
  return 0;
}

int worlds_generate(const WorldsGenerateArgs& a) {
  GenRequest r;
  r.kind = a.kind;
  generator_params(a.kind);  // names an unknown kind first
  {
    const auto x = a.size.find('x');
    std::uint64_t w = 0, h = 0;
    if (x == std::string::npos || !parse_uint64(a.size.substr(0, x), w) || !parse_uint64(a.size.substr(x + 1), h) ||
        w > 100000 || h > 100000)
      throw InputError("--size '" + a.size + "': expected WxH in whole cells, for example 30x30");
    r.width = static_cast<int>(w);
    r.height = static_cast<int>(h);
  }
  std::string why;
  if (!parse_double(a.cell, r.cell_m, why)) throw InputError("--cell '" + a.cell + "': " + why);
  for (const std::string& kv : a.params) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos || eq == 0) throw InputError("'" + kv + "': expected key=value (rlnav worlds kinds lists the keys)");
    double v = 0;
    if (!parse_double(kv.substr(eq + 1), v, why)) throw InputError("'" + kv + "': the value is " + why);
    if (!r.set.emplace(kv.substr(0, eq), v).second) throw InputError("'" + kv + "': " + kv.substr(0, eq) + " is given twice");
  }
  const std::uint64_t seed = seed_arg(a.seed);
  // Seeds from 2^63 on are training's (kMixSeedBit): a generated evaluation set never holds a world a run trained on.
  if (seed >= kMixSeedBit || static_cast<std::uint64_t>(a.count - 1) > kMixSeedBit - 1 - seed)
    throw InputError("--seed " + a.seed + " --count " + std::to_string(a.count) +
                     ": seeds must stay below 2^63 (those above are runs' generated training worlds, docs/worlds.md#training-on-generated-worlds)");
  const std::string robot_file = a.robot.empty() ? data_file("robots/turtlebot3_burger/turtlebot3_burger.urdf") : a.robot;
  const RobotModel robot = load_robot(robot_file);
  const DiffDriveLimits limits = options_for_robot(robot).limits;
  r.inflate_m = footprint_radius(robot) + kPlanClearanceM;
  r.top_speed_mps = limits.v_max;
  validate(r);

  const fs::path out(a.out);
  fs::create_directories(out);
  const fs::path abs_out = fs::absolute(out).lexically_normal();
  const std::string robot_ref = fs::absolute(robot_file).lexically_normal().lexically_relative(abs_out).string();
  // Rows already in the folder's worlds.csv stay, but for the files written now.
  std::vector<std::string> rows;
  const fs::path csv = out / "worlds.csv";
  std::error_code ec;
  if (fs::exists(csv, ec)) {
    std::istringstream in(read_text_file(csv));
    std::string line;
    std::getline(in, line);
    if (line != kWorldsCsvHeader) throw InputError(csv.string() + ": not a worlds.csv of this version (its header differs)");
    while (std::getline(in, line))
      if (!line.empty()) rows.push_back(line);
  }
  for (int i = 0; i < a.count; ++i) {
    const std::uint64_t s = seed + static_cast<std::uint64_t>(i);
    const GeneratedWorld g = generate_world(r, s);
    const std::string stem = r.kind + "_" + std::to_string(s);
    const std::string yaml = world_yaml(g, r, s, stem + ".txt", robot_ref);
    const std::pair<std::string, std::string> files[] = {{stem + ".txt", ascii_map(g.map)}, {stem + ".yaml", yaml}};
    for (const auto& [name, text] : files)  // both checked before either is written
      if (fs::exists(out / name, ec) && read_text_file(out / name) != text)
        throw InputError((out / name).string() + ": exists with other content (other parameters?); choose another --out or remove it");
    for (const auto& [name, text] : files) write_file_atomic(out / name, text);
    // The world as every command will read it: what `rlnav check` validates, and solvable.
    const auto w = load_world((out / (stem + ".yaml")).string());
    const Feasibility fe = physics_feasibility(*w, robot, limits);
    RLNAV_CHECK(fe.impossible.empty());
    const Difficulty d = difficulty(g.map, g.route);  // the route runs from the start cell to the goal cell
    std::string params;
    for (const auto& [k, v] : g.params) params += (params.empty() ? "" : " ") + k + "=" + csv_number(v);
    const std::string file = stem + ".yaml,";
    rows.erase(std::remove_if(rows.begin(), rows.end(), [&](const std::string& x) { return x.rfind(file, 0) == 0; }), rows.end());
    rows.push_back(worlds_csv_row(stem + ".yaml", r.kind, s, g.map, g.route_m, to_goal_disk_m(d.shortest_path_m, w->goal_radius),
                                  g.moving.size(), g.time_limit_s, d, g.attempts, params));
    std::printf("%s: route %.2f m, %zu moving, time limit %g s, tortuosity %.2f, closest wall %.2f m\n",
                (out / (stem + ".yaml")).string().c_str(), g.route_m, g.moving.size(), g.time_limit_s, d.tortuosity,
                d.closest_wall_m);
  }
  std::string text = std::string(kWorldsCsvHeader) + "\n";
  for (const auto& row : rows) text += row + "\n";
  write_file_atomic(csv, text);
  std::printf("%s: %zu worlds\n", csv.string().c_str(), rows.size());
  return 0;
}

int import_barn(const ImportBarnArgs& a) {
  const auto t0 = std::chrono::steady_clock::now();
  const fs::path src(a.src);
  if (!input_is_directory(src / "worlds") || !input_is_directory(src / "path_files"))
    throw InputError(a.src + ": not a BARN folder (it needs worlds/world_N.world and path_files/path_N.npy)");
  const BarnLayout layout = a.layout == "field" ? BarnLayout::Field : BarnLayout::Arena;
  double time_factor = 0;
  std::string why;
  if (!parse_double(a.time_factor, time_factor, why) || !(time_factor >= 1.2 && time_factor <= 20))
    throw InputError("--time-factor '" + a.time_factor + "': must be a number in [1.2, 20] (the time limit over the route's time at top speed)");
  const std::string robot_file = a.robot.empty() ? data_file("robots/turtlebot3_burger/turtlebot3_burger.urdf") : a.robot;
  const RobotModel robot = load_robot(robot_file);
  const DiffDriveLimits limits = options_for_robot(robot).limits;
  const double inflate_m = footprint_radius(robot) + kPlanClearanceM;

  const fs::path out(a.out);
  fs::create_directories(out / "maps");
  fs::create_directories(out / "splits");
  const fs::path abs_out = fs::absolute(out).lexically_normal();
  const std::string robot_ref = fs::absolute(robot_file).lexically_normal().lexically_relative(abs_out).string();
  // Worlds are independent: imported on every core, their rows and errors taken in index order.
  struct Done {
    std::string row, error;
    int filled = 0;
    double path_m = 0;
  };
  std::vector<Done> done(kBarnWorlds);
  auto one = [&](int i) {
    const std::string n = std::to_string(i);
    const std::string sdf_file = (src / "worlds" / ("world_" + n + ".world")).string();
    const std::string npy_file = (src / "path_files" / ("path_" + n + ".npy")).string();
    const BarnWorld b = barn_world(load_sdf_world(sdf_file), sdf_file, load_npy(npy_file), npy_file, layout, inflate_m,
                                   limits.v_max, time_factor);
    const std::string stem = "world_" + n;
    write_file_atomic(out / "maps" / (stem + ".pgm"), pgm_image(b.map));
    write_file_atomic(out / "maps" / (stem + ".yaml"), map_server_yaml(b.map, stem + ".pgm"));
    write_file_atomic(out / (stem + ".yaml"), barn_world_yaml(b, i, layout, "maps/" + stem + ".yaml", robot_ref));
    // The world as every command reads it, and solvable for the robot.
    const auto w = load_world((out / (stem + ".yaml")).string());
    RLNAV_CHECK(w->map.cells == b.map.cells && w->start == *b.map.start && w->goal == *b.map.goal);
    const Feasibility fe = physics_feasibility(*w, robot, limits);
    if (!fe.impossible.empty()) throw InputError(sdf_file + ": " + fe.impossible.front());
    // BARN's metrics on its field along its path; the SPL reference on the world itself.
    const Difficulty field = difficulty(b.field, b.field_path);
    const Difficulty own = difficulty(b.map, b.route);
    Done& d = done[static_cast<std::size_t>(i)];
    d.filled = b.filled;
    d.path_m = b.barn_path_m;
    d.row = worlds_csv_row(stem + ".yaml", "barn", static_cast<std::uint64_t>(i), b.map, b.route_m,
                           to_goal_disk_m(own.shortest_path_m, w->goal_radius), 0, b.time_limit_s, field, 0,
                           "layout=" + a.layout + " barn_path_m=" + csv_number(b.barn_path_m, "%.4f") +
                               " filled=" + std::to_string(b.filled));
  };
  std::atomic<int> next{0};
  auto worker = [&] {
    for (int i; (i = next++) < kBarnWorlds;) {
      try {
        one(i);
      } catch (const std::exception& e) {
        done[static_cast<std::size_t>(i)].error = e.what();
        next = kBarnWorlds;  // the first error by index is reported; the rest need not run
      }
    }
  };
  {
    std::vector<std::jthread> pool;
    for (unsigned k = 1; k < std::max(1u, std::thread::hardware_concurrency()); ++k) pool.emplace_back(worker);
    worker();
  }
  std::string csv = std::string(kWorldsCsvHeader) + "\n";
  int filled_worlds = 0, filled_cells = 0;
  double path_sum = 0;
  for (const Done& d : done) {
    if (!d.error.empty()) throw InputError(d.error);
    filled_worlds += d.filled > 0;
    filled_cells += d.filled;
    path_sum += d.path_m;
    csv += d.row + "\n";
  }
  write_file_atomic(out / "worlds.csv", csv);
  for (const auto& [name, ids] : barn_splits()) {
    std::string text;
    for (int i : ids) text += "../world_" + std::to_string(i) + ".yaml\n";
    write_file_atomic(out / "splits" / (name + ".txt"), text);
  }
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("%s: %d BARN worlds (%s layout) for %s in %.1f s; %d cells the BARN writer left out filled in %d worlds; "
              "BARN's path %.2f m on average\n%s: challenge_50, ros_jackal_test_50, ros_jackal_train_250\n",
              out.string().c_str(), kBarnWorlds, a.layout.c_str(), robot_file.c_str(), secs, filled_cells, filled_worlds,
              path_sum / kBarnWorlds, (out / "splits").string().c_str());
  return 0;
}

int sweep_summarize(const SweepArgs& a) {
  std::error_code ec;
  if (!fs::exists(fs::path(a.dir) / "manifest.json", ec)) throw InputError(a.dir + ": not a sweep folder (no manifest.json)");
  exp::summarize_sweep(a.dir);
  std::printf("%s/trials.csv, summary.csv, summary.md rewritten\n", a.dir.c_str());
  return 0;
}

// The recordings this evaluation wrote (the first `record` episodes, in dir or, for several
// worlds, in one folder per world) as MCAP beside them.
static void recordings_to_mcap(const fs::path& dir, int record) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return;
  std::vector<fs::path> dirs{dir};
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_directory()) dirs.push_back(e.path());
  for (const fs::path& d : dirs)
    for (int i = 0; i < record; ++i) {
      const fs::path f = d / exp::RunDir::test_recording_name(i);
      if (!fs::exists(f, ec)) continue;
      const exp::EpisodeRecord r = exp::load_record(f.string());
      if (r.tier != Tier::Physics) continue;
      fs::path out = f;
      out.replace_extension(".mcap");
      write_file_atomic(out, exp::episode_mcap(r, f.string()));
    }
}

int export_policy(const ExportArgs& a) {
  if (a.onnx.empty() && a.spec.empty() && a.mcap.empty())
    throw InputError("export: nothing to write: give --onnx FILE, --observation-spec FILE or --mcap FILE");
  if (!a.mcap.empty()) {
    if (!a.onnx.empty() || !a.spec.empty())
      throw InputError("export: --mcap takes an episode; --onnx and --observation-spec a checkpoint: one at a time");
    std::string file = a.source;
    if (input_is_directory(a.source)) {
      if (a.episode < 0) throw InputError("export " + a.source + ": a run folder needs --episode N (or give a recording .json)");
      file = exp::RunDir(a.source).recording(a.eval ? "eval" : "train", a.episode).string();
      if (!input_exists(file))
        throw InputError("export " + a.source + ": episode " + std::to_string(a.episode) + (a.eval ? "'s evaluation" : "") +
                         " was not recorded (" + file + "; record: {every: N} in the run's config)");
    } else if (a.episode >= 0 || a.eval) {
      throw InputError("export " + a.source + ": --episode and --eval are for a run folder");
    } else if (!input_exists(file)) {
      throw InputError(file + ": no such recording");
    }
    const exp::EpisodeRecord r = exp::load_record(file);
    write_file_atomic(a.mcap, exp::episode_mcap(r, file));
    std::printf("%s: %s episode %d, %d steps (%s)\n", a.mcap.c_str(), r.kind.c_str(), r.episode, r.steps(),
                r.outcome.empty() ? "running" : r.outcome.c_str());
    return 0;
  }
  if (a.episode >= 0 || a.eval) throw InputError("export: --episode and --eval are for --mcap");
  const exp::LoadedRun r = exp::load_checkpoint(a.source);
  if (!a.onnx.empty()) {
    write_file_atomic(a.onnx, exp::onnx_model(r, a.source));
    std::printf("%s: the actor of %s (%s), ONNX IR %d, opset %d\n", a.onnx.c_str(), a.source.c_str(), r.policy.c_str(),
                exp::kOnnxIrVersion, exp::kOnnxOpset);
  }
  if (!a.spec.empty()) {
    write_file_atomic(a.spec, exp::observation_spec(r).dump(2) + "\n");
    std::printf("%s: the observation's %d elements\n", a.spec.c_str(), r.env->spec().observation.size());
  }
  return 0;
}

}  // namespace rlnav::cli
