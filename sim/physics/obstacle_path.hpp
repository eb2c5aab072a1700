#pragma once
// Physics-tier motion of a dynamic obstacle: along the polyline through its waypoints' cell
// centres at a constant speed, closing the loop or stopping at the last waypoint. A pure
// function of time, so a reset world replays it exactly.
#include <Eigen/Geometry>
#include <vector>

#include "sim/world/world.hpp"

namespace rlnav {

struct PlanarPose {
  double x = 0, y = 0, yaw = 0;
};
// The pose in 3D: on the ground plane, yawed about +z.
Eigen::Isometry3d planar_to_3d(const PlanarPose& p);
// Angle wrapped to [-pi, pi].
double wrap_angle(double a);
// A 3D pose seen from above (a sensor's mount in the robot frame, say): x, y and the yaw of its x axis.
PlanarPose planar_from_3d(const Eigen::Isometry3d& X);

class ObstaclePath {
 public:
  ObstaclePath(const DynamicObstacleSpec& spec, const GridMap& map, double speed);
  PlanarPose at(double t) const;  // heading along the current segment
  double speed() const { return speed_; }
  double length() const { return total_; }

 private:
  std::vector<double> xs_, ys_, s_;  // vertices and cumulative arc length
  double total_ = 0, speed_ = 0;
  bool loop_ = true;
};

}  // namespace rlnav
