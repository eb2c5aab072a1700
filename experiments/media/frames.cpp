#include "experiments/media/frames.hpp"

#include <cstdio>
#include <memory>
#include <string>

namespace rlnav::exp {

std::vector<Frame> to_frames(const EpisodeRecord& r, bool overlay) {
  std::vector<Frame> frames;
  frames.reserve(r.robot_poses.size());
  auto trail = std::make_shared<std::vector<Eigen::Vector2d>>();
  trail->reserve(r.robot_poses.size());
  for (const auto& p : r.robot_poses) trail->emplace_back(p.x, p.y);
  double ret = 0;
  for (std::size_t i = 0; i < r.robot_poses.size(); ++i) {
    if (i > 0) ret += r.rewards[i - 1];
    Frame f;
    f.robot = r.robot_poses[i];
    f.obstacles = r.obstacles[i];
    f.shared_trail = trail;
    f.trail_count = i + 1;
    if (r.has_lidar) {
      f.has_lidar = true;
      const Eigen::Isometry3d X = planar_to_3d(f.robot);
      f.lidar.origin = X * r.lidar_offset;
      f.lidar.yaw = f.robot.yaw + r.lidar_yaw;
      f.lidar.angle_min = r.angle_min;
      f.lidar.angle_increment = r.angle_increment;
      f.lidar.ranges = r.ranges[i];
    }
    if (overlay) {
      const bool last = i + 1 == r.robot_poses.size();
      const std::string tail = last && !r.outcome.empty() ? "  " + r.outcome : "";
      char b[160];
      if (r.kind == "drive") {
        const std::vector<double>& a = r.actions.empty() ? std::vector<double>{0, 0} : r.actions[i == 0 ? 0 : i - 1];
        std::snprintf(b, sizeof b, "DRIVE  T %.1f S  CMD %.2f M/S %.2f RAD/S%s", static_cast<double>(i) / r.fps, a[0],
                      a.size() > 1 ? a[1] : 0.0, tail.c_str());
      } else {
        // A checkpoint's greedy film is named by the episode whose policy it drives.
        const bool policy = r.kind == "policy" || r.kind == "kept policy";
        std::snprintf(b, sizeof b, "%s %s%d  STEP %zu/%d  RETURN %.2f%s", r.kind.c_str(), policy ? "OF EPISODE " : "", r.episode,
                      i, r.steps(), ret, tail.c_str());
      }
      f.text = b;
    }
    frames.push_back(std::move(f));
  }
  return frames;
}

}  // namespace rlnav::exp
