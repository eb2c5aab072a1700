#include "sim/fusion/mount_yaw.hpp"

#include <cmath>

#include "core/error.hpp"

namespace rlnav {

MountYawCalibrator::MountYawCalibrator(MountYawConfig c) : c_(c) {
  RLNAV_CHECK(c_.min_chord_m > 0 && c_.max_turn_rad > 0 && c_.max_error_rad > 0);
}

void MountYawCalibrator::reset() {
  open_ = false;
  sum_ = 0;
  n_ = 0;
}

void MountYawCalibrator::start(const PlanarPose& fix) {
  open_ = true;
  first_ = fix;
  phi_ = length_ = phi_ds_ = turn_ = offset_sum_ = 0;
  fixes_ = 1;
}

void MountYawCalibrator::step(double ds, double dyaw, double dt, const PlanarPose* fix) {
  RLNAV_CHECK(std::isfinite(ds) && std::isfinite(dyaw) && dt > 0);
  if (ds <= c_.min_speed * dt) {
    open_ = false;
    return;
  }
  if (open_) {
    phi_ds_ += (phi_ + dyaw / 2) * ds;
    phi_ += dyaw;
    length_ += ds;
    turn_ += std::abs(dyaw);
    if (turn_ > c_.max_turn_rad) open_ = false;
  }
  if (!fix) return;
  // The yaw as the URDF's mount would have matched it: the heading plus the whole error.
  PlanarPose raw = *fix;
  raw.yaw = wrap_angle(raw.yaw + estimate());
  if (!open_) return start(raw);
  // The fixes' yaw less the odometry's heading, relative to the first fix's (constant but for noise).
  offset_sum_ += wrap_angle(raw.yaw - first_.yaw - phi_);
  ++fixes_;
  const double chord = std::hypot(raw.x - first_.x, raw.y - first_.y);
  if (chord < c_.min_chord_m) return;
  // The fixes' yaw at the path-averaged heading, against the chord's direction (equal to third order in the turn).
  const double yaw_mean = first_.yaw + offset_sum_ / fixes_ + phi_ds_ / length_;
  const double e = wrap_angle(yaw_mean - std::atan2(raw.y - first_.y, raw.x - first_.x));
  if (std::abs(e) <= c_.max_error_rad) {
    sum_ += e;
    ++n_;
  }
  start(raw);
}

}  // namespace rlnav
