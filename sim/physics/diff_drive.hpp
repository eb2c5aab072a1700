#pragma once
// The differential-drive controller: (v, omega) commands to wheel speeds, with the Burger's
// limits. Pure kinematics, shared by the physics tier and its tests.
#include <algorithm>

namespace rlnav {

struct DiffDriveLimits {
  // TurtleBot3 Burger (ROBOTIS e-manual, "Specifications"): 0.22 m/s, 2.84 rad/s.
  double v_max = 0.22;      // m/s
  double omega_max = 2.84;  // rad/s
  // Acceleration limits are not published; these let the Burger reach top speed in 0.2 s.
  double a_max = 1.1;       // m/s^2
  double alpha_max = 14.2;  // rad/s^2
  // Each wheel's servo, ROBOTIS XL430-W250-T: no-load speed 61 rev/min at 12.0 V (57 at the
  // nominal 11.1 V; a charged 3-cell battery gives 12.6 V), e-manual "Specifications". So
  // |v| + |omega| * separation / 2 <= wheel_speed_max * radius: a diamond of (v, omega), cut
  // by the box above. With the Burger's 0.033 m wheels: 0.211 m/s straight, 2.63 rad/s in place.
  double wheel_speed_max = 61.0 * 2 * 3.14159265358979323846 / 60;  // rad/s
};

// x moved towards target by at most max_step (a rate limit over one step).
inline double approach(double x, double target, double max_step) {
  return x + std::clamp(target - x, -max_step, max_step);
}

struct WheelSpeeds {
  double left = 0.0, right = 0.0;  // rad/s, positive drives forward
};

class DiffDrive {
 public:
  DiffDrive(double wheel_radius, double wheel_separation, DiffDriveLimits limits = {});

  // Sets the target: clamped to the box, then, when a wheel would exceed its servo's speed,
  // scaled down along the same turning radius (v / omega kept) onto the diamond's edge.
  void command(double v, double omega);
  // The target command() would set for (v, omega).
  void limit(double& v, double& omega) const;
  // Moves the current (v, omega) towards the target within the acceleration limits over dt
  // and returns the wheel speeds for it.
  WheelSpeeds step(double dt);
  void reset();

  double v() const { return v_; }
  double omega() const { return omega_; }
  double target_v() const { return tv_; }
  double target_omega() const { return tw_; }
  WheelSpeeds wheels_for(double v, double omega) const;
  // Body twist from wheel speeds (the inverse of wheels_for).
  void twist_from(WheelSpeeds w, double& v, double& omega) const;

 private:
  double r_, sep_;
  DiffDriveLimits lim_;
  double v_ = 0, omega_ = 0, tv_ = 0, tw_ = 0;
};

}  // namespace rlnav
