#include "sim/physics/obstacle_path.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/error.hpp"

namespace rlnav {

Eigen::Isometry3d planar_to_3d(const PlanarPose& p) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(p.x, p.y, 0);
  X.linear() = Eigen::AngleAxisd(p.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return X;
}

double wrap_angle(double a) { return std::remainder(a, 2 * std::numbers::pi); }

PlanarPose planar_from_3d(const Eigen::Isometry3d& X) {
  return {X.translation().x(), X.translation().y(), std::atan2(X.linear()(1, 0), X.linear()(0, 0))};
}

ObstaclePath::ObstaclePath(const DynamicObstacleSpec& spec, const GridMap& map, double speed)
    : speed_(speed), loop_(spec.loop) {
  RLNAV_CHECK(!spec.waypoints.empty() && speed >= 0);
  for (CellXY c : spec.waypoints) {
    xs_.push_back(map.center_x(c.x));
    ys_.push_back(map.center_y(c.y));
  }
  if (loop_ && xs_.size() > 1) {
    xs_.push_back(xs_.front());
    ys_.push_back(ys_.front());
  }
  s_.push_back(0);
  for (std::size_t i = 1; i < xs_.size(); ++i) s_.push_back(s_.back() + std::hypot(xs_[i] - xs_[i - 1], ys_[i] - ys_[i - 1]));
  total_ = s_.back();
}

PlanarPose ObstaclePath::at(double t) const {
  if (xs_.size() == 1 || total_ <= 0) return {xs_[0], ys_[0], 0.0};
  double s = speed_ * std::max(t, 0.0);
  s = loop_ ? std::fmod(s, total_) : std::min(s, total_);
  // Segment i spans [s_[i], s_[i+1]]; the last one holds s == total.
  std::size_t i = static_cast<std::size_t>(std::upper_bound(s_.begin(), s_.end(), s) - s_.begin());
  i = std::clamp<std::size_t>(i, 1, s_.size() - 1) - 1;
  while (i + 1 < s_.size() - 1 && s_[i + 1] - s_[i] <= 0) ++i;  // skip repeated waypoints
  const double len = s_[i + 1] - s_[i];
  const double f = len > 0 ? (s - s_[i]) / len : 0.0;
  const double dx = xs_[i + 1] - xs_[i], dy = ys_[i + 1] - ys_[i];
  return {xs_[i] + f * dx, ys_[i] + f * dy, len > 0 ? std::atan2(dy, dx) : 0.0};
}

}  // namespace rlnav
