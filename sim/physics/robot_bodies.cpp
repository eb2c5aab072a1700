#include "sim/physics/robot_bodies.hpp"

#include <Eigen/Eigenvalues>

#include "core/error.hpp"

namespace rlnav {

RobotBodies merge_fixed_links(const RobotModel& robot) {
  RobotBodies out;
  // Group root of every link: itself when it is the model root or hangs off a moving joint,
  // else its parent's group root (joints come parents first).
  std::map<std::string, std::string> group;
  group[robot.root] = robot.root;
  for (const RobotJoint& j : robot.joints)
    group[j.child] = j.type == RobotJoint::Type::Fixed ? group.at(j.parent) : j.child;

  std::vector<std::string> roots{robot.root};
  for (const RobotJoint& j : robot.joints)
    if (j.type != RobotJoint::Type::Fixed) roots.push_back(j.child);
  for (std::size_t i = 0; i < roots.size(); ++i) out.body_of[roots[i]] = static_cast<int>(i);
  out.bodies.resize(roots.size());

  auto link_in_group = [&](const std::string& l) {
    const std::string& g = group.at(l);
    return Eigen::Isometry3d(robot.X_RL.at(g).inverse() * robot.X_RL.at(l));
  };

  for (std::size_t b = 0; b < roots.size(); ++b) {
    RigidBodySpec& B = out.bodies[b];
    B.name = roots[b];
    // Mass and centre of mass in the group frame.
    Eigen::Vector3d mc = Eigen::Vector3d::Zero();
    for (const RobotLink& L : robot.links) {
      if (group.at(L.name) != B.name) continue;
      if (L.name == B.name) B.links.insert(B.links.begin(), L.name);
      else B.links.push_back(L.name);
      out.body_of[L.name] = static_cast<int>(b);
      out.X_GL[L.name] = link_in_group(L.name);
      if (L.mass <= 0) continue;
      B.mass += L.mass;
      mc += L.mass * (out.X_GL[L.name] * L.com);
    }
    if (B.mass <= 0)
      throw InputError(robot.file + ": link '" + B.name + "' and the links fixed to it have no mass, but it moves");
    const Eigen::Vector3d com = mc / B.mass;
    // Inertia about the combined COM (parallel-axis theorem), then its principal axes.
    Eigen::Matrix3d I = Eigen::Matrix3d::Zero();
    for (const RobotLink& L : robot.links) {
      if (group.at(L.name) != B.name || L.mass <= 0) continue;
      const Eigen::Matrix3d R = out.X_GL[L.name].linear();
      const Eigen::Vector3d d = out.X_GL[L.name] * L.com - com;
      I += R * L.inertia * R.transpose() + L.mass * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
    }
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(I);
    RLNAV_CHECK(es.info() == Eigen::Success);
    Eigen::Matrix3d axes = es.eigenvectors();
    // Near-isotropic inertia has arbitrary eigenvectors; keep the link axes when they already
    // diagonalise it, so body frames stay readable.
    if ((I - Eigen::Matrix3d(I.diagonal().asDiagonal())).norm() <= 1e-12 * I.norm()) axes.setIdentity();
    if (axes.determinant() < 0) axes.col(2) = -axes.col(2);
    B.X_LB = Eigen::Isometry3d::Identity();
    B.X_LB.linear() = axes;
    B.X_LB.translation() = com;
    B.principal_inertia = (axes.transpose() * I * axes).diagonal();
    const Eigen::Isometry3d X_BL0 = B.X_LB.inverse();
    for (const RobotLink& L : robot.links) {
      if (group.at(L.name) != B.name) continue;
      for (const Shape& s : L.collision) B.colliders.push_back({X_BL0 * out.X_GL[L.name] * s.X_LG, s.geometry, L.name});
    }
  }

  for (const RobotJoint& j : robot.joints) {
    if (j.type == RobotJoint::Type::Fixed) continue;
    if (j.type != RobotJoint::Type::Continuous && j.type != RobotJoint::Type::Revolute)
      throw InputError(robot.file + ": joint '" + j.name +
                       "': the physics tier simulates fixed, continuous and revolute joints only");
    BodyJointSpec J;
    J.name = j.name;
    J.type = j.type;
    J.parent = out.body_of.at(j.parent);
    J.child = out.body_of.at(j.child);
    const RigidBodySpec& P = out.bodies[J.parent];
    const RigidBodySpec& C = out.bodies[J.child];
    // Joint frame in the parent's group frame, then in each body frame; the child's joint frame
    // is its group frame.
    J.X_PJ = P.X_LB.inverse() * out.X_GL.at(j.parent) * j.X_PJ;
    J.X_CJ = C.X_LB.inverse();
    J.axis = j.axis;
    out.joints.push_back(J);
  }
  return out;
}

}  // namespace rlnav
