#include "experiments/media/film.hpp"

#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "core/error.hpp"
#include "core/fs.hpp"
#include "sim/physics/physics_sim.hpp"
#include "sim/render/video.hpp"

namespace rlnav::exp {

namespace fs = std::filesystem;

FilmResult film(const EpisodeRecord& r, const FilmOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  if (o.mp4.empty() && o.frames_dir.empty() && o.last_png.empty())
    throw InputError("nothing to write: give an MP4 file, a frames folder or both");
  if (r.world.empty()) throw InputError("the recording names no world (key 'world' is empty); give --world");
  if (!input_exists(r.world)) throw InputError("the recording's world " + r.world + " is not there any more; give --world");
  const auto world = load_world(r.world);
  std::shared_ptr<const RobotModel> robot;
  if (r.tier == Tier::Physics) {
    if (r.robot.empty()) throw InputError("a physics recording without a robot URDF");
    RobotLoadOptions ro;
    ro.package_path = package_path(o.package_path);
    robot = std::make_shared<const RobotModel>(load_robot(r.robot, ro));
  }
  for (const auto& obs : r.obstacles)
    if (obs.size() != world->dynamic_obstacles.size())
      throw InputError("the recording has " + std::to_string(obs.size()) + " obstacles, its world " + r.world + " " +
                       std::to_string(world->dynamic_obstacles.size()));
  // The renderer checks the size; ffmpeg is started before any frame is drawn, so a missing
  // one fails at once.
  Renderer renderer(world, robot, o.render);
  // Every output checked before the first frame is drawn: a bad path costs no rendering.
  if (!o.last_png.empty()) require_writable_output(o.last_png, ".png");
  if (!o.frames_dir.empty()) {
    std::error_code ec;
    fs::create_directories(o.frames_dir, ec);
    if (ec) throw InputError(o.frames_dir + ": cannot create (" + ec.message() + ")");
    if (::access(o.frames_dir.c_str(), W_OK | X_OK) != 0)
      throw InputError(o.frames_dir + ": the frames folder is not writable (" + std::strerror(errno) + ")");
  }
  std::unique_ptr<Mp4Writer> video;
  if (!o.mp4.empty()) video = std::make_unique<Mp4Writer>(o.mp4, o.render.width, o.render.height, o.fps > 0 ? o.fps : r.fps);
  FilmResult res;
  res.gl = renderer.gl_description();
  const auto frames = to_frames(r, o.overlay);
  for (const Frame& f : frames) {
    const Image& img = renderer.render(f);
    if (!o.last_png.empty() && &f == &frames.back()) write_png(o.last_png, img);
    if (video) video->write(img);
    if (!o.frames_dir.empty()) {
      char name[32];
      std::snprintf(name, sizeof name, "frame_%06d.png", res.frames);
      write_png((fs::path(o.frames_dir) / name).string(), img);
    }
    ++res.frames;
  }
  if (video) video->close();
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

EpisodeRecord drive_episode(const std::string& world_file, const std::string& urdf,
                            const std::vector<std::string>& package_path_opt, double v, double omega, double seconds,
                            bool lidar) {
  const auto world = load_world(world_file);
  const auto robot = load_world_robot(*world, urdf, package_path_opt);
  if (!std::isfinite(v) || !std::isfinite(omega)) throw InputError("--cmd: V and OMEGA must be finite");
  check_drive_seconds(*world, seconds);
  PhysicsSim sim(world, robot, options_for_robot(*robot));
  EpisodeRecord r;
  r.tier = Tier::Physics;
  r.kind = "drive";
  r.world = fs::absolute(world_file).lexically_normal().string();
  r.robot = fs::absolute(robot->file).lexically_normal().string();
  r.fps = 1.0 / world->control_dt;
  std::optional<Raycaster2D> rc;
  LidarConfig lc;
  if (lidar) {
    lc = load_sensor_config(world_file).lidar;
    if (!robot->link(lc.frame)) throw InputError(world_file + ": sensors.lidar.frame '" + lc.frame + "' is not a link of " + robot->file);
    rc.emplace(world->map);
    r.has_lidar = true;
    const Eigen::Isometry3d X = robot->X_RL.at(lc.frame);
    r.lidar_offset = X.translation();
    r.lidar_yaw = planar_from_3d(X).yaw;
    r.angle_min = lc.angle_min;
    r.angle_increment = lc.fov / lc.beams;
    r.range_max = lc.range_max;
  }
  auto sample = [&] {
    r.robot_poses.push_back(sim.pose());
    r.obstacles.push_back(sim.obstacle_poses());
    if (rc) {
      std::vector<Circle> circles;
      for (std::size_t i = 0; i < world->dynamic_obstacles.size(); ++i)
        circles.push_back({r.obstacles.back()[i].x, r.obstacles.back()[i].y, world->dynamic_obstacles[i].radius});
      const LaserScan s = scan_lidar(*rc, lc, sim.link_pose(lc.frame), circles, nullptr);
      r.ranges.emplace_back(s.ranges.begin(), s.ranges.end());
    }
  };
  sample();
  const long long n = std::max<long long>(1, std::llround(seconds / world->control_dt));
  for (long long i = 0; i < n; ++i) {
    sim.step(v, omega);
    r.actions.push_back({v, omega});
    r.rewards.push_back(0.0);
    sample();
  }
  const ContactKind k = sim.contacts().kind();
  r.outcome = k == ContactKind::Wall ? "wall" : k == ContactKind::Obstacle ? "obstacle" : "";
  return r;
}

}  // namespace rlnav::exp
