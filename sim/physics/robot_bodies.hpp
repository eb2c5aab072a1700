#pragma once
// Rigid bodies of a robot: links joined by fixed joints merged into one body (massless links
// become frames of their body, no phantom masses), each body's mass properties combined about its
// centre of mass in principal axes, as a rigid-body engine wants them. Pure Eigen: tested
// without Bullet.
#include <Eigen/Geometry>
#include <map>
#include <string>
#include <vector>

#include "sim/robot/robot_model.hpp"

namespace rlnav {

struct RigidBodySpec {
  std::string name;                 // the body's root link
  std::vector<std::string> links;   // merged links, root first
  double mass = 0.0;
  // Body frame: the centre of mass with principal axes, in the root link's frame.
  Eigen::Isometry3d X_LB = Eigen::Isometry3d::Identity();
  Eigen::Vector3d principal_inertia = Eigen::Vector3d::Zero();  // about X_LB's axes
  struct Collider {
    Eigen::Isometry3d X_BG;  // geometry pose in the body frame
    Geometry geometry;
    std::string link;
  };
  std::vector<Collider> colliders;
};

struct BodyJointSpec {
  std::string name;
  RobotJoint::Type type = RobotJoint::Type::Continuous;
  int parent = 0, child = 0;               // indices into RobotBodies::bodies
  Eigen::Isometry3d X_PJ, X_CJ;            // the joint frame in each body's frame
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  // unit, in the joint frame
};

struct RobotBodies {
  std::vector<RigidBodySpec> bodies;  // bodies[0] holds the root link
  std::vector<BodyJointSpec> joints;  // the moving joints
  std::map<std::string, int> body_of;  // link -> body index
  // Each link's frame in its body's root-link frame.
  std::map<std::string, Eigen::Isometry3d> X_GL;
};

// InputError when a merged body has no mass, or a moving joint is of a type the physics tier does
// not simulate (prismatic, planar, floating).
RobotBodies merge_fixed_links(const RobotModel& robot);

}  // namespace rlnav
