#pragma once
// Localization on the known map (docs/environments.md#localization-on-the-map): the lidar scan
// matched to the map's walls by Gauss-Newton on a signed distance field, as a pose measurement
// for the EKF. Odometry alone drifts without bound under a wheel radius error or a gyro bias; a
// real TurtleBot localizes on its map (AMCL) for the same reason.
#include <Eigen/Core>
#include <vector>

#include "sim/physics/obstacle_path.hpp"
#include "sim/world/grid_map.hpp"

namespace rlnav {

struct LaserScan;

// Signed distance (m) to the map's blocked cells (occupied or unknown, as the walls are built):
// positive in free space, negative inside walls, on a vertex grid `subdiv` times finer than the
// cells and bilinear between vertices. Exact at the vertices: the nearest point of a union of
// closed cell squares to a vertex of a grid that contains the squares' corners is itself a vertex,
// so two Euclidean distance transforms give it (Felzenszwalb and Huttenlocher, "Distance
// Transforms of Sampled Functions", Theory of Computing 8, 2012).
class MapDistance {
 public:
  MapDistance() = default;
  explicit MapDistance(const GridMap& map, int subdiv = 0);  // 0: as fine as the map's size allows
  // false outside the map; else d and its gradient at (x, y).
  bool at(double x, double y, double& d, double& gx, double& gy) const;
  int subdiv() const { return s_; }
  // The most vertices a field may have (MapDistance throws InputError beyond: a map too large to
  // localize on).
  static constexpr long long kMaxVertices = 40'000'000;

 private:
  double ox_ = 0, oy_ = 0, h_ = 1;
  int nx_ = 0, ny_ = 0, s_ = 1;
  std::vector<float> d_;  // ny_ rows of nx_ vertices
};

struct LocalizationConfig {
  bool map = false;              // off: odometry and gyro alone (every shipped result but the randomized)
  int max_points = 120;          // beams used per scan (evenly strided)
  double max_range_m = 3.5;      // returns beyond are not used (the LDS-01's rated range)
  double gate_m = 0.2;           // a return this far from every wall is not a wall (the moving obstacle)
  double huber_m = 0.03;         // residuals beyond are down-weighted
  double sigma_m = 0.05;         // per return, for the fix's covariance (map and beam errors are correlated)
  int min_points = 20;           // fewer inliers: no fix this step
  // Odometry's error growth between fixes, for the EKF (what a fix may correct): per metre driven
  // and per radian turned, and a gyro bias's yaw drift.
  double drift_per_m = 0.05, drift_per_rad = 0.05, yaw_drift_rad_s = 0.003;
  // The lidar's mounting yaw error estimated from the fixes and taken out of the beams
  // (MountYawCalibrator); off only to show what it does.
  bool calibrate_mount_yaw = true;
};

struct PoseFix {
  bool valid = false;
  PlanarPose pose;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Identity();  // x, y, yaw
  int inliers = 0;
};

// The pose that puts the scan's returns on the map's walls, starting from `guess` (the EKF's
// prediction) and held near it where the scan leaves a direction open (a corridor's axis: there
// the covariance is large and the EKF keeps its own estimate).
class ScanMatcher {
 public:
  ScanMatcher(const GridMap& map, LocalizationConfig c, PlanarPose lidar_in_base);
  // mount_yaw: added to the URDF's lidar yaw (the mount's calibration, MountYawCalibrator).
  PoseFix match(const LaserScan& scan, const PlanarPose& guess, double mount_yaw = 0) const;
  const LocalizationConfig& config() const { return c_; }
  const MapDistance& field() const { return field_; }

 private:
  LocalizationConfig c_;
  PlanarPose mount_;
  MapDistance field_;
};

}  // namespace rlnav
