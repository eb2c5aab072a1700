#include "sim/robot/footprint.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"

namespace rlnav {

// Every collision shape's extreme points in the base frame: box corners, the corners of a
// cylinder's or sphere's bounding box (conservative), mesh vertices.
namespace {
std::vector<Eigen::Vector3d> collision_points(const RobotModel& robot) {
  std::vector<Eigen::Vector3d> pts;
  for (const RobotLink& l : robot.links) {
    const auto it = robot.X_RL.find(l.name);
    if (it == robot.X_RL.end()) continue;
    for (const Shape& s : l.collision) {
      const Eigen::Isometry3d X = it->second * s.X_LG;
      const Geometry& g = s.geometry;
      if (g.type == Geometry::Type::Mesh) {
        if (g.mesh)
          for (const Eigen::Vector3f& v : g.mesh->vertices) pts.push_back(X * v.cast<double>());
        continue;
      }
      const Eigen::Vector3d h = g.type == Geometry::Type::Box        ? Eigen::Vector3d(g.size / 2)
                                : g.type == Geometry::Type::Cylinder ? Eigen::Vector3d(g.radius, g.radius, g.length / 2)
                                                                     : Eigen::Vector3d::Constant(g.radius);
      for (int k = 0; k < 8; ++k) pts.push_back(X * Eigen::Vector3d(k & 1 ? h.x() : -h.x(), k & 2 ? h.y() : -h.y(), k & 4 ? h.z() : -h.z()));
    }
  }
  RLNAV_CHECK(!pts.empty());
  return pts;
}
}  // namespace

void footprint_box(const RobotModel& robot, double& x_min, double& x_max, double& y_min, double& y_max) {
  x_min = y_min = 1e9;
  x_max = y_max = -1e9;
  for (const Eigen::Vector3d& p : collision_points(robot)) {
    x_min = std::min(x_min, p.x()), x_max = std::max(x_max, p.x());
    y_min = std::min(y_min, p.y()), y_max = std::max(y_max, p.y());
  }
}

double footprint_radius(const RobotModel& robot) {
  double r = 0;
  for (const Eigen::Vector3d& p : collision_points(robot)) r = std::max(r, std::hypot(p.x(), p.y()));
  return r;
}

}  // namespace rlnav
