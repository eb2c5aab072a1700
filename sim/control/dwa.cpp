#include "sim/control/dwa.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "core/error.hpp"
#include "sim/control/pure_pursuit.hpp"

namespace rlnav {

Dwa::Dwa(DwaConfig c, DiffDriveLimits lim, FootprintBox box, double control_dt) : c_(c), lim_(lim), box_(box), dt_(control_dt) {
  RLNAV_CHECK(c_.horizon_s > 0 && c_.step_s > 0 && c_.v_samples >= 1 && c_.omega_samples >= 1 && box_.x_min < box_.x_max &&
              box_.y_min < box_.y_max && dt_ > 0);
}

void Dwa::reset() {
  v_ = omega_ = 0;
  route_i_ = 0;
}

namespace {

// How near the returns come at pose (x, y, th): to the footprint's rectangle (0 inside it), and
// to the lidar's blind disc (negative inside it); the smaller of the two.
double clearance(const std::vector<Eigen::Vector2d>& pts, double x, double y, double th, const FootprintBox& b) {
  const double c = std::cos(th), s = std::sin(th);
  double best = std::numeric_limits<double>::infinity(), blind = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector2d& p : pts) {
    const double dx = p.x() - x, dy = p.y() - y;
    const double u = c * dx + s * dy, w = -s * dx + c * dy;  // the point in the footprint's frame
    const double ou = std::max({b.x_min - u, 0.0, u - b.x_max}), ow = std::max({b.y_min - w, 0.0, w - b.y_max});
    best = std::min(best, ou * ou + ow * ow);
    blind = std::min(blind, (u - b.lidar_x) * (u - b.lidar_x) + (w - b.lidar_y) * (w - b.lidar_y));
  }
  return std::min(std::sqrt(best), std::sqrt(blind) - b.lidar_blind_m);
}

// The distance from (x, y) to the polyline through pts (one point: to it).
double to_polyline(const std::vector<Eigen::Vector2d>& pts, double x, double y) {
  const Eigen::Vector2d q(x, y);
  double best = pts.empty() ? 0 : (pts[0] - q).norm();
  for (std::size_t i = 1; i < pts.size(); ++i) {
    const Eigen::Vector2d a = pts[i - 1], d = pts[i] - a;
    const double L2 = d.squaredNorm();
    const double u = L2 > 0 ? std::clamp((q - a).dot(d) / L2, 0.0, 1.0) : 0.0;
    best = std::min(best, (a + u * d - q).norm());
  }
  return best;
}

// n evenly spread values across [lo, hi] (one, the middle, when the window is a point).
double sample(double lo, double hi, int n, int i) {
  return n == 1 ? 0.5 * (lo + hi) : i == n - 1 ? hi : lo + (hi - lo) * i / (n - 1);
}

}  // namespace

DwaCommand Dwa::command(const PlanarPose& pose, const std::vector<Eigen::Vector2d>& points, const std::vector<PlanarPose>& route) {
  // The target: the plan's point a lookahead beyond its nearest point ahead; all in the robot frame.
  const PlanarPose t = route_target(pose, route, route_i_, c_.search, c_.lookahead_m);
  const double cy = std::cos(pose.yaw), sy = std::sin(pose.yaw);
  const double tx = cy * (t.x - pose.x) + sy * (t.y - pose.y), ty = -sy * (t.x - pose.x) + cy * (t.y - pose.y);
  path_.clear();
  for (std::size_t i = route_i_ == 0 ? 0 : route_i_ - 1; i < std::min(route.size(), route_i_ + c_.search); ++i)
    path_.emplace_back(cy * (route[i].x - pose.x) + sy * (route[i].y - pose.y), -sy * (route[i].x - pose.x) + cy * (route[i].y - pose.y));

  // Returns that a rollout can reach.
  near_.clear();
  std::vector<Eigen::Vector2d>& near = near_;
  const double reach2 = c_.point_range_m * c_.point_range_m;
  for (const Eigen::Vector2d& p : points)
    if (p.squaredNorm() <= reach2) near.push_back(p);
  const double clear_now = clearance(near, 0, 0, 0, box_);
  // An arc may not come closer than the margin; already closer, it may come 1 cm closer still (so
  // that one grazing a wall can turn away), never into contact.
  const double floor_m = std::max(0.0, std::min(c_.margin_m, clear_now - c_.graze_m));

  // The window: what one control step of acceleration reaches from the last command.
  const double v_lo = std::max(0.0, v_ - lim_.a_max * dt_), v_hi = std::min(lim_.v_max, v_ + lim_.a_max * dt_);
  const double w_lo = std::max(-lim_.omega_max, omega_ - lim_.alpha_max * dt_),
               w_hi = std::min(lim_.omega_max, omega_ + lim_.alpha_max * dt_);
  const int steps = std::max(1, static_cast<int>(std::lround(c_.horizon_s / c_.step_s)));
  const double t_dist = std::hypot(tx, ty), reach = lim_.v_max * steps * c_.step_s;
  DwaCommand out;
  out.found = false;
  out.score = -std::numeric_limits<double>::infinity();
  for (int i = 0; i < c_.v_samples; ++i) {
    const double v = sample(v_lo, v_hi, c_.v_samples, i);
    for (int j = 0; j < c_.omega_samples; ++j) {
      const double w = sample(w_lo, w_hi, c_.omega_samples, j);
      double x = 0, y = 0, th = 0, clear = clear_now;
      bool ok = true;
      for (int k = 0; k < steps && ok; ++k) {
        const double mid = th + 0.5 * w * c_.step_s;  // the arc's chord, second order
        x += v * c_.step_s * std::cos(mid);
        y += v * c_.step_s * std::sin(mid);
        th += w * c_.step_s;
        const double cl = clearance(near, x, y, th, box_);
        if (cl < floor_m) ok = false;
        clear = std::min(clear, cl);
      }
      if (!ok) continue;
      const double heading = 1 - std::abs(wrap_angle(std::atan2(ty - y, tx - x) - th)) / std::numbers::pi;
      const double progress = (t_dist - std::hypot(tx - x, ty - y)) / reach;
      const double off = std::min(to_polyline(path_, x, y), c_.path_cap_m);
      const double score = c_.heading_weight * heading + c_.progress_weight * progress +
                           c_.path_weight * (1 - off / c_.path_cap_m) +
                           c_.clearance_weight * std::clamp(clear, 0.0, c_.clearance_cap_m) / c_.clearance_cap_m +
                           c_.speed_weight * v / lim_.v_max;
      if (score > out.score) out = {v, w, true, score};
    }
  }
  if (!out.found) {
    // Every arc touches a return: brake and turn towards the route.
    out.v = v_lo;
    const double a = std::atan2(ty, tx);
    out.omega = std::clamp(3.0 * a, w_lo, w_hi);
    out.score = 0;
  }
  v_ = out.v;
  omega_ = out.omega;
  return out;
}

}  // namespace rlnav
