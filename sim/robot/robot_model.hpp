#pragma once
// Robot descriptions from URDF (urdfdom), validated beyond what urdfdom checks, with meshes
// through assimp and package:// URIs resolved on a package path (docs/simulation.md#robots).
#include <Eigen/Geometry>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "sim/robot/mesh.hpp"

namespace rlnav {

struct Geometry {
  enum class Type { Box, Cylinder, Sphere, Mesh } type = Type::Box;
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  // box edge lengths, or a mesh's scale
  double radius = 0.0;                             // cylinder (along z), sphere
  double length = 0.0;                             // cylinder
  std::string mesh_file;                           // resolved path
  std::shared_ptr<const TriMesh> mesh;             // scaled; null when a visual mesh is missing
};

struct Shape {
  Eigen::Isometry3d X_LG = Eigen::Isometry3d::Identity();  // geometry pose in its link's frame
  Geometry geometry;
  Eigen::Vector4f rgba{0.6f, 0.6f, 0.6f, 1.0f};
};

struct RobotLink {
  std::string name;
  double mass = 0.0;                                   // 0: massless (no <inertial>)
  Eigen::Vector3d com = Eigen::Vector3d::Zero();       // in the link frame
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();   // about the COM, link-frame axes
  std::vector<Shape> visual, collision;
};

struct RobotJoint {
  enum class Type { Fixed, Continuous, Revolute, Prismatic, Other } type = Type::Fixed;
  std::string name, parent, child;
  Eigen::Isometry3d X_PJ = Eigen::Isometry3d::Identity();  // joint (= child) frame in the parent link
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();         // unit, in the joint frame
  double velocity_limit = 0;  // <limit velocity> (rad/s for a wheel), 0 when the URDF gives none
  double effort_limit = 0;    // <limit effort> (N m), 0 when none
};

struct DriveWheels {
  std::string left_joint, right_joint;  // left: +y of the base frame
  double radius = 0.0;                  // metres, from the wheel's collision cylinder
  double separation = 0.0;              // metres between the wheel centres
};

struct RobotModel {
  std::string name;
  std::string file;
  std::vector<RobotLink> links;    // in URDF order
  std::vector<RobotJoint> joints;
  std::string root;
  std::map<std::string, Eigen::Isometry3d> X_RL;  // every link frame in the root frame, joints at zero
  std::vector<std::string> warnings;               // e.g. missing visual meshes
  std::optional<DriveWheels> wheels;

  double total_mass() const;
  const RobotLink* link(const std::string& name) const;
  // Links without mass that hang off fixed joints: the frames sensors mount on.
  std::vector<std::string> sensor_frames() const;
};

struct RobotLoadOptions {
  std::vector<std::string> package_path;  // folders that contain packages; RLNAV_PACKAGE_PATH is appended
  bool load_meshes = true;
};

RobotModel load_robot(const std::string& urdf_file, const RobotLoadOptions& opt = {});

// The package path from options and the RLNAV_PACKAGE_PATH environment variable (colon-separated).
std::vector<std::string> package_path(const std::vector<std::string>& from_options);

}  // namespace rlnav
