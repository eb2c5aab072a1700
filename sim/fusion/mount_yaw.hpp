#pragma once
// The lidar's mounting yaw error, calibrated online from the map fixes
// (docs/environments.md#localization-on-the-map). The matcher assumes the URDF's mount, so a lidar
// turned by d makes every fix's yaw the base's heading plus d, and the EKF believes it. A
// differential drive moves along its heading (no sideways slip), so over a stretch of forward
// driving the chord from one fix's position to a later one points along the base's path-averaged
// heading: that heading, from the odometry's turning, against the fixes' yaw, is d.
#include "sim/physics/obstacle_path.hpp"

namespace rlnav {

struct MountYawConfig {
  double min_chord_m = 0.3;    // a stretch's least length: the fixes' millimetres of noise make 0.3 m worth ~0.5 degree
  double max_turn_rad = 0.3;   // turning within a stretch (its chord's error grows with the cube of the turn)
  double min_speed = 0.02;     // m/s: slower, or backwards, ends a stretch
  double max_error_rad = 0.35; // samples beyond are wrong matches (20 degrees)
};

class MountYawCalibrator {
 public:
  explicit MountYawCalibrator(MountYawConfig c = {});
  void reset();
  // One control step: the odometry's forward distance ds (m) and turn dyaw (rad) over it, then the
  // step's fix if one was taken (matched with the mount turned by estimate()).
  void step(double ds, double dyaw, double dt, const PlanarPose* fix);
  // rad: the mount's yaw error, the mean of the stretches' samples (0 before the first).
  double estimate() const { return n_ ? sum_ / n_ : 0.0; }
  int samples() const { return n_; }

 private:
  MountYawConfig c_;
  // The stretch since its first fix: that fix, the odometry's heading change since (phi), the
  // integrals of ds and phi ds, its total turning, and the fixes' yaw against the odometry's.
  bool open_ = false;
  PlanarPose first_;
  double phi_ = 0, length_ = 0, phi_ds_ = 0, turn_ = 0, offset_sum_ = 0;
  int fixes_ = 0;
  double sum_ = 0;
  int n_ = 0;

  void start(const PlanarPose& fix);
};

}  // namespace rlnav
