#include "sim/physics/diff_drive.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"

namespace rlnav {

DiffDrive::DiffDrive(double wheel_radius, double wheel_separation, DiffDriveLimits limits)
    : r_(wheel_radius), sep_(wheel_separation), lim_(limits) {
  RLNAV_CHECK(r_ > 0 && sep_ > 0);
  RLNAV_CHECK(lim_.v_max > 0 && lim_.omega_max > 0 && lim_.a_max > 0 && lim_.alpha_max > 0 && lim_.wheel_speed_max > 0);
}

void DiffDrive::limit(double& v, double& omega) const {
  RLNAV_CHECK(std::isfinite(v) && std::isfinite(omega));
  v = std::clamp(v, -lim_.v_max, lim_.v_max);
  omega = std::clamp(omega, -lim_.omega_max, lim_.omega_max);
  const double fastest = std::abs(v) + std::abs(omega) * sep_ / 2, reach = lim_.wheel_speed_max * r_;
  if (fastest > reach) {
    const double k = reach / fastest;
    v *= k;
    omega *= k;
  }
}

void DiffDrive::command(double v, double omega) {
  limit(v, omega);
  tv_ = v;
  tw_ = omega;
}

WheelSpeeds DiffDrive::step(double dt) {
  RLNAV_CHECK(dt > 0);
  v_ = approach(v_, tv_, lim_.a_max * dt);
  omega_ = approach(omega_, tw_, lim_.alpha_max * dt);
  return wheels_for(v_, omega_);
}

void DiffDrive::reset() { v_ = omega_ = tv_ = tw_ = 0; }

WheelSpeeds DiffDrive::wheels_for(double v, double omega) const {
  return {(v - omega * sep_ / 2) / r_, (v + omega * sep_ / 2) / r_};
}

void DiffDrive::twist_from(WheelSpeeds w, double& v, double& omega) const {
  v = r_ * (w.left + w.right) / 2;
  omega = r_ * (w.right - w.left) / sep_;
}

}  // namespace rlnav
