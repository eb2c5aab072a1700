#include "sim/robot/robot_model.hpp"

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <mutex>
#include <optional>
#include <utility>

#include "core/error.hpp"
#include "core/fs.hpp"
#include "sim/robot/urdf_text.hpp"

namespace rlnav {

namespace fs = std::filesystem;

namespace {

// Collects urdfdom's console_bridge messages so a failure reports them with our file name.
class CaptureLog : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) lines += (lines.empty() ? "" : "; ") + text;
  }
  std::string lines;
};

std::mutex parse_mutex;  // console_bridge's handler is global

Eigen::Isometry3d to_iso(const urdf::Pose& p) {
  double x, y, z, w;
  p.rotation.getQuaternion(x, y, z, w);
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::Quaterniond(w, x, y, z).normalized().toRotationMatrix();
  t.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  return t;
}

bool finite_pose(const urdf::Pose& p) {
  double x, y, z, w;
  p.rotation.getQuaternion(x, y, z, w);
  return std::isfinite(p.position.x) && std::isfinite(p.position.y) && std::isfinite(p.position.z) &&
         std::isfinite(x) && std::isfinite(y) && std::isfinite(z) && std::isfinite(w);
}

}  // namespace

std::vector<std::string> package_path(const std::vector<std::string>& from_options) {
  std::vector<std::string> p = from_options;
  if (const char* env = std::getenv("RLNAV_PACKAGE_PATH")) {
    std::string s = env;
    std::size_t start = 0;
    for (;;) {
      const auto c = s.find(':', start);
      const std::string part = s.substr(start, c - start);
      if (!part.empty()) p.push_back(part);
      if (c == std::string::npos) break;
      start = c + 1;
    }
  }
  return p;
}

double RobotModel::total_mass() const {
  double m = 0;
  for (const auto& l : links) m += l.mass;
  return m;
}

const RobotLink* RobotModel::link(const std::string& n) const {
  for (const auto& l : links)
    if (l.name == n) return &l;
  return nullptr;
}

std::vector<std::string> RobotModel::sensor_frames() const {
  std::vector<std::string> out;
  for (const auto& j : joints) {
    if (j.type != RobotJoint::Type::Fixed) continue;
    const RobotLink* l = link(j.child);
    if (!l) continue;
    const std::string& n = l->name;
    const bool named = n.find("scan") != std::string::npos || n.find("imu") != std::string::npos ||
                       n.find("sonar") != std::string::npos || n.find("ultrasonic") != std::string::npos ||
                       n.find("camera") != std::string::npos || n.find("lidar") != std::string::npos;
    if (named) out.push_back(n);
  }
  return out;
}

RobotModel load_robot(const std::string& file, const RobotLoadOptions& opt) {
  const std::string text = read_text_file(file);
  require_utf8(text, file);
  const std::string xml = expand_xacro_leftovers(text, file);
  const std::map<std::string, int> declared = urdf_link_elements(xml, file);  // and the depth bounded
  urdf::ModelInterfaceSharedPtr m;
  CaptureLog cap;
  {
    std::lock_guard<std::mutex> lock(parse_mutex);
    console_bridge::useOutputHandler(&cap);
    m = urdf::parseURDF(xml);
    console_bridge::restorePreviousOutputHandler();
    if (!m) throw InputError(file + ": invalid URDF" + (cap.lines.empty() ? "" : ": " + cap.lines));
  }
  RobotModel r;
  r.name = m->getName();
  r.file = file;
  r.root = m->getRoot()->name;
  const auto packages = package_path(opt.package_path);
  const fs::path dir = fs::path(file).parent_path();

  auto resolve = [&](const std::string& uri, const std::string& where) -> std::string {
    if (uri.rfind("package://", 0) == 0) {
      const std::string rest = uri.substr(10);
      const auto slash = rest.find('/');
      const std::string pkg = rest.substr(0, slash);
      const std::string tail = slash == std::string::npos ? "" : rest.substr(slash + 1);
      for (const auto& p : packages)
        if (input_is_directory(fs::path(p) / pkg)) return (fs::path(p) / pkg / tail).string();
      throw InputError(file + ": " + where + ": package '" + pkg + "' not found on the package path (" +
                       std::to_string(packages.size()) + " folders; use --package-path or RLNAV_PACKAGE_PATH)");
    }
    if (uri.rfind("file://", 0) == 0) return uri.substr(7);
    return fs::path(uri).is_absolute() ? uri : (dir / uri).string();
  };

  auto geometry = [&](const urdf::GeometrySharedPtr& g, const std::string& where, bool visual) {
    Geometry out;
    if (!g) throw InputError(file + ": " + where + ": missing geometry");
    auto positive = [&](double v, const char* what) {
      if (!(std::isfinite(v) && v > 0))
        throw InputError(file + ": " + where + ": " + what + " must be a positive finite number, got " + std::to_string(v));
    };
    switch (g->type) {
      case urdf::Geometry::BOX: {
        const auto& b = static_cast<const urdf::Box&>(*g);
        positive(b.dim.x, "box size x");
        positive(b.dim.y, "box size y");
        positive(b.dim.z, "box size z");
        out.type = Geometry::Type::Box;
        out.size = {b.dim.x, b.dim.y, b.dim.z};
        break;
      }
      case urdf::Geometry::CYLINDER: {
        const auto& c = static_cast<const urdf::Cylinder&>(*g);
        positive(c.radius, "cylinder radius");
        positive(c.length, "cylinder length");
        out.type = Geometry::Type::Cylinder;
        out.radius = c.radius;
        out.length = c.length;
        break;
      }
      case urdf::Geometry::SPHERE: {
        const auto& s = static_cast<const urdf::Sphere&>(*g);
        positive(s.radius, "sphere radius");
        out.type = Geometry::Type::Sphere;
        out.radius = s.radius;
        break;
      }
      case urdf::Geometry::MESH: {
        const auto& me = static_cast<const urdf::Mesh&>(*g);
        positive(me.scale.x, "mesh scale x");
        positive(me.scale.y, "mesh scale y");
        positive(me.scale.z, "mesh scale z");
        out.type = Geometry::Type::Mesh;
        out.size = {me.scale.x, me.scale.y, me.scale.z};
        out.mesh_file = resolve(me.filename, where);
        if (opt.load_meshes) {
          try {
            out.mesh = std::make_shared<TriMesh>(load_mesh(out.mesh_file, out.size.cast<float>()));
          } catch (const InputError& e) {
            if (!visual) throw InputError(file + ": " + where + ": collision mesh: " + e.what());
            r.warnings.push_back(where + ": visual mesh unavailable (" + e.what() + "); drawing its collision shapes");
          }
        }
        break;
      }
    }
    return out;
  };

  std::vector<urdf::LinkSharedPtr> links;
  m->getLinks(links);
  // getLinks is name-ordered; keep that order (deterministic) but put the root first.
  std::stable_partition(links.begin(), links.end(), [&](const auto& l) { return l->name == r.root; });
  for (const auto& l : links) {
    RobotLink L;
    L.name = l->name;
    const std::string lw = "link '" + l->name + "'";
    // urdfdom skips a <collision> or <visual> whose geometry it cannot read (box size="nan 1 1"):
    // the robot would lose its chassis without a word.
    for (const auto& [kind, got] : {std::pair<std::string, std::size_t>{"collision", l->collision_array.size()},
                                    std::pair<std::string, std::size_t>{"visual", l->visual_array.size()}}) {
      const auto it = declared.find(l->name + "/" + kind);
      const std::size_t want = it == declared.end() ? 0 : static_cast<std::size_t>(it->second);
      if (got != want)
        throw InputError(file + ": " + lw + ": " + std::to_string(want) + " <" + kind + "> element(s), of which urdfdom read " +
                         std::to_string(got) + (cap.lines.empty() ? " (check their <geometry> and <origin>)" : ": " + cap.lines));
    }
    if (l->inertial) {
      const auto& in = *l->inertial;
      if (!(std::isfinite(in.mass) && in.mass > 0))
        throw InputError(file + ": " + lw + ": mass must be positive and finite, got " + std::to_string(in.mass));
      if (!finite_pose(in.origin)) throw InputError(file + ": " + lw + ": inertial origin is not finite");
      Eigen::Matrix3d I;
      I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
      if (!I.allFinite()) throw InputError(file + ": " + lw + ": inertia is not finite");
      const Eigen::Isometry3d X = to_iso(in.origin);
      L.mass = in.mass;
      L.com = X.translation();
      L.inertia = X.linear() * I * X.linear().transpose();
      const Eigen::Vector3d p = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(I).eigenvalues();
      const double tol = 1e-12 + 1e-9 * p.cwiseAbs().maxCoeff();
      const std::string moments = " (principal moments " + std::to_string(p[0]) + ", " + std::to_string(p[1]) +
                                  ", " + std::to_string(p[2]) + ")";
      if (p.minCoeff() <= 0) throw InputError(file + ": " + lw + ": inertia is not positive definite" + moments);
      if (p[0] + p[1] < p[2] - tol || p[0] + p[2] < p[1] - tol || p[1] + p[2] < p[0] - tol)
        throw InputError(file + ": " + lw + ": inertia violates the triangle inequality" + moments);
    }
    for (std::size_t i = 0; i < l->visual_array.size(); ++i) {
      const auto& v = l->visual_array[i];
      if (!finite_pose(v->origin)) throw InputError(file + ": " + lw + ": visual origin is not finite");
      Shape s;
      s.X_LG = to_iso(v->origin);
      s.geometry = geometry(v->geometry, lw + " visual " + std::to_string(i), true);
      if (v->material) s.rgba = {v->material->color.r, v->material->color.g, v->material->color.b, v->material->color.a};
      L.visual.push_back(std::move(s));
    }
    for (std::size_t i = 0; i < l->collision_array.size(); ++i) {
      const auto& c = l->collision_array[i];
      if (!finite_pose(c->origin)) throw InputError(file + ": " + lw + ": collision origin is not finite");
      Shape s;
      s.X_LG = to_iso(c->origin);
      s.geometry = geometry(c->geometry, lw + " collision " + std::to_string(i), false);
      L.collision.push_back(std::move(s));
    }
    r.links.push_back(std::move(L));
  }
  // Joints, parents before children (breadth-first from the root).
  std::vector<urdf::LinkConstSharedPtr> queue{m->getRoot()};
  r.X_RL[r.root] = Eigen::Isometry3d::Identity();
  for (std::size_t qi = 0; qi < queue.size(); ++qi) {
    const auto& l = queue[qi];
    for (const auto& j : l->child_joints) {
      RobotJoint J;
      J.name = j->name;
      J.parent = j->parent_link_name;
      J.child = j->child_link_name;
      const std::string jw = "joint '" + j->name + "'";
      if (!finite_pose(j->parent_to_joint_origin_transform)) throw InputError(file + ": " + jw + ": origin is not finite");
      J.X_PJ = to_iso(j->parent_to_joint_origin_transform);
      switch (j->type) {
        case urdf::Joint::FIXED: J.type = RobotJoint::Type::Fixed; break;
        case urdf::Joint::CONTINUOUS: J.type = RobotJoint::Type::Continuous; break;
        case urdf::Joint::REVOLUTE: J.type = RobotJoint::Type::Revolute; break;
        case urdf::Joint::PRISMATIC: J.type = RobotJoint::Type::Prismatic; break;
        default: J.type = RobotJoint::Type::Other; break;
      }
      // urdfdom gives floating and planar joints a zero axis: say what is wrong, not that.
      if (j->type == urdf::Joint::FLOATING || j->type == urdf::Joint::PLANAR)
        throw InputError(file + ": " + jw + ": type '" + (j->type == urdf::Joint::FLOATING ? "floating" : "planar") +
                         "' is not supported (joints must be fixed, continuous, revolute or prismatic; the base's own "
                         "motion is the simulator's)");
      if (J.type != RobotJoint::Type::Fixed) {
        const Eigen::Vector3d a(j->axis.x, j->axis.y, j->axis.z);
        if (!a.allFinite() || a.norm() < 1e-9) throw InputError(file + ": " + jw + ": axis must be a non-zero finite vector");
        J.axis = a.normalized();
        if (j->limits) {
          if (!(std::isfinite(j->limits->velocity) && j->limits->velocity >= 0 && std::isfinite(j->limits->effort) &&
                j->limits->effort >= 0))
            throw InputError(file + ": " + jw + ": <limit> velocity and effort must be finite and >= 0");
          J.velocity_limit = j->limits->velocity;
          J.effort_limit = j->limits->effort;
        }
        const RobotLink* child = r.link(J.child);
        if (child && child->mass <= 0)
          throw InputError(file + ": " + jw + ": moves link '" + J.child + "', which has no <inertial> (mass)");
      }
      r.X_RL[J.child] = r.X_RL[J.parent] * J.X_PJ;
      r.joints.push_back(J);
    }
    for (const auto& c : l->child_links) queue.push_back(c);
  }
  if (r.total_mass() <= 0) throw InputError(file + ": the robot has no link with mass");

  // Drive wheels: two continuous joints about the base's y axis whose links carry a collision
  // cylinder, one on each side.
  const RobotJoint* left = nullptr;
  const RobotJoint* right = nullptr;
  for (const auto& j : r.joints) {
    if (j.type != RobotJoint::Type::Continuous) continue;
    const RobotLink* l = r.link(j.child);
    if (!l || l->collision.empty() || l->collision[0].geometry.type != Geometry::Type::Cylinder) continue;
    const Eigen::Vector3d axis_R = r.X_RL[j.child].linear() * j.axis;
    if (std::abs(std::abs(axis_R.y()) - 1.0) > 1e-2) continue;
    const double y = r.X_RL[j.child].translation().y();
    if (y > 0 && !left) left = &j;
    if (y < 0 && !right) right = &j;
  }
  if (left && right) {
    DriveWheels w;
    w.left_joint = left->name;
    w.right_joint = right->name;
    w.radius = r.link(left->child)->collision[0].geometry.radius;
    w.separation = (r.X_RL[left->child].translation() - r.X_RL[right->child].translation()).norm();
    r.wheels = w;
  }
  return r;
}

}  // namespace rlnav
