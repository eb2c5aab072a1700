#pragma once
// A robot's footprint on the ground plane, from its collision shapes (docs/simulation.md#robots):
// what routes and the safety filter keep off the walls.
#include "sim/robot/robot_model.hpp"

namespace rlnav {

// The footprint: the radius of the circle about the base frame that holds every
// collision shape's horizontal extent.
double footprint_radius(const RobotModel& robot);
// Its horizontal bounding rectangle in the base frame.
void footprint_box(const RobotModel& robot, double& x_min, double& x_max, double& y_min, double& y_max);

}  // namespace rlnav
