#include "sim/fusion/state_vector.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "core/error.hpp"

namespace rlnav {

std::vector<std::string> state_names(const StateVectorConfig& c, const std::vector<std::string>& sonar_frames) {
  std::vector<std::string> n;
  if (c.lidar)
    for (int k = 0; k < c.lidar_sectors; ++k) {
      char b[32];
      std::snprintf(b, sizeof b, "lidar_s%02d", k);
      n.push_back(b);
    }
  if (c.ultrasonic)
    for (const auto& f : sonar_frames) n.push_back("us_" + f);
  if (c.goal) n.insert(n.end(), {"goal_dist", "goal_bearing_sin", "goal_bearing_cos"});
  if (c.velocity) n.insert(n.end(), {"v", "omega"});
  if (c.prev_action) n.insert(n.end(), {"prev_v", "prev_omega"});
  return n;
}

static double clamp01(double x) { return std::clamp(x, 0.0, 1.0); }

void build_state(const StateVectorConfig& c, const StateInputs& in, std::vector<double>& out) {
  out.clear();
  const double two_pi = 2 * std::numbers::pi;
  // Sector k covers robot-frame angles [k, k+1) * 2 pi / K from +x (CCW); no return counts as far.
  auto beam_angle = [&](std::size_t i) { return in.scan_yaw + in.scan->angle_min + static_cast<double>(i) * in.scan->angle_increment; };
  auto beam_range = [&](std::size_t i) {
    const double r = in.scan->ranges[i];
    return (std::isfinite(r) && r > 0) ? r : in.scan->range_max;
  };
  if (c.lidar) {
    RLNAV_CHECK(in.scan && c.lidar_sectors > 0);
    std::vector<double> sec(static_cast<std::size_t>(c.lidar_sectors), 1.0);
    std::vector<bool> seen(sec.size(), false);
    for (std::size_t i = 0; i < in.scan->ranges.size(); ++i) {
      double a = std::fmod(beam_angle(i), two_pi);
      if (a < 0) a += two_pi;
      const auto k = std::min<std::size_t>(sec.size() - 1, static_cast<std::size_t>(a / two_pi * c.lidar_sectors));
      sec[k] = std::min(sec[k], clamp01(beam_range(i) / in.scan->range_max));
      seen[k] = true;
    }
    if (c.blind_from_map) {
      RLNAV_CHECK(in.map_rays);
      const double cy = std::cos(in.pose.yaw), sy = std::sin(in.pose.yaw);
      const double ox = in.pose.x + cy * in.lidar_x - sy * in.lidar_y, oy = in.pose.y + sy * in.lidar_x + cy * in.lidar_y;
      const double width = two_pi / c.lidar_sectors;
      // One ray per degree, at the middle of each step, as the LDS-01's beams would sample it.
      const int rays = std::max(1, static_cast<int>(std::ceil(width / (std::numbers::pi / 180) - 1e-9)));
      for (std::size_t k = 0; k < sec.size(); ++k) {
        if (seen[k]) continue;
        for (int j = 0; j < rays; ++j) {
          const double a = in.pose.yaw + (static_cast<double>(k) + (j + 0.5) / rays) * width;
          const double r = in.map_rays->cast(ox, oy, a, in.scan->range_max, {});
          if (std::isfinite(r)) sec[k] = std::min(sec[k], clamp01(r / in.scan->range_max));
        }
      }
    }
    out.insert(out.end(), sec.begin(), sec.end());
  }
  if (c.ultrasonic) {
    RLNAV_CHECK(in.sonar);
    for (const RangeReading& s : *in.sonar) {
      double r = std::isfinite(s.range) ? s.range : (s.range < 0 ? 0.0 : s.max_range);
      // The lidar's beams inside this sonar's cone (mounting yaw is in the robot frame).
      if (in.scan)
        for (std::size_t i = 0; i < in.scan->ranges.size(); ++i) {
          double d = std::fmod(beam_angle(i) - s.yaw_in_base, two_pi);  // wrapped to [-pi, pi] below
          if (d > std::numbers::pi) d -= two_pi;
          if (d < -std::numbers::pi) d += two_pi;
          if (std::abs(d) <= s.field_of_view / 2 && std::isfinite(in.scan->ranges[i]) && in.scan->ranges[i] > 0)
            r = std::min(r, in.scan->ranges[i]);
        }
      out.push_back(clamp01(r / s.max_range));
    }
  }
  if (c.goal) {
    const double dx = in.goal_x - in.pose.x, dy = in.goal_y - in.pose.y;
    const double b = std::atan2(dy, dx) - in.pose.yaw;
    out.push_back(clamp01(std::hypot(dx, dy) / c.goal_scale));
    out.push_back(std::sin(b));
    out.push_back(std::cos(b));
  }
  if (c.velocity) {
    out.push_back(in.v / in.v_max);
    out.push_back(in.omega / in.omega_max);
  }
  if (c.prev_action) {
    out.push_back(in.prev_v / in.v_max);
    out.push_back(in.prev_omega / in.omega_max);
  }
}

}  // namespace rlnav
