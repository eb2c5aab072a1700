#include "sim/physics/physics_sim.hpp"

#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointMotor.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <BulletCollision/NarrowPhaseCollision/btRaycastCallback.h>
#include <btBulletDynamicsCommon.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/error.hpp"
#include "sim/physics/robot_bodies.hpp"
#include "sim/physics/wall_boxes.hpp"

static_assert(sizeof(btScalar) == sizeof(double), "rlnav uses Bullet's double-precision build (BT_USE_DOUBLE_PRECISION)");

namespace rlnav {

namespace {

enum Tag : int { kGround = 1, kWall = 2, kObstacle = 3, kRobot = 4 };

btVector3 bt(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
Eigen::Vector3d eig(const btVector3& v) { return {v.x(), v.y(), v.z()}; }
btTransform bt(const Eigen::Isometry3d& X) {
  const Eigen::Matrix3d& R = X.linear();
  btMatrix3x3 m(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1), R(2, 2));
  return btTransform(m, bt(Eigen::Vector3d(X.translation())));
}
Eigen::Isometry3d eig(const btTransform& T) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  const btMatrix3x3& m = T.getBasis();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) X.linear()(r, c) = m[r][c];
  X.translation() = eig(T.getOrigin());
  return X;
}
Eigen::Isometry3d planar(PlanarPose p, double z = 0) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(p.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X.translation() = Eigen::Vector3d(p.x, p.y, z);
  return X;
}


std::unique_ptr<btCollisionShape> make_shape(const Geometry& g) {
  switch (g.type) {
    case Geometry::Type::Box: return std::make_unique<btBoxShape>(bt(Eigen::Vector3d(g.size / 2)));
    case Geometry::Type::Cylinder: return std::make_unique<btCylinderShapeZ>(btVector3(g.radius, g.radius, g.length / 2));
    case Geometry::Type::Sphere: return std::make_unique<btSphereShape>(g.radius);
    case Geometry::Type::Mesh: {
      RLNAV_CHECK(g.mesh != nullptr);  // the loader fails on a missing collision mesh
      auto hull = std::make_unique<btConvexHullShape>();
      for (const Eigen::Vector3f& v : g.mesh->vertices) hull->addPoint(btVector3(v.x(), v.y(), v.z()), false);
      hull->recalcLocalAabb();
      hull->optimizeConvexHull();
      hull->setMargin(0.001);  // the default 0.04 m would inflate a 0.14 m robot
      return hull;
    }
  }
  RLNAV_CHECK(false);
  return nullptr;
}

struct NotRobotRay : btCollisionWorld::ClosestRayResultCallback {
  using ClosestRayResultCallback::ClosestRayResultCallback;
  bool needsCollision(btBroadphaseProxy* proxy) const override {
    const auto* o = static_cast<const btCollisionObject*>(proxy->m_clientObject);
    return o->getUserIndex() != kRobot && ClosestRayResultCallback::needsCollision(proxy);
  }
};

}  // namespace

const char* contact_name(ContactKind k) {
  switch (k) {
    case ContactKind::Wall: return "wall";
    case ContactKind::Obstacle: return "obstacle";
    case ContactKind::None: break;
  }
  return "none";
}

struct PhysicsSim::Impl {
  // Immutable after construction: shapes of the world and of the robot's bodies.
  RobotBodies bodies;
  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  btStaticPlaneShape* ground_shape = nullptr;
  std::vector<std::pair<btBoxShape*, btTransform>> walls;
  std::vector<btCollisionShape*> body_shapes;
  std::vector<btCylinderShapeZ*> obstacle_shapes;
  std::vector<bool> is_wheel;  // per body
  int left_joint = -1, right_joint = -1;  // indices into bodies.joints
  double left_sign = 1, right_sign = 1;   // hinge velocity per forward wheel speed

  // Rebuilt at every reset.
  std::unique_ptr<btDefaultCollisionConfiguration> config;
  std::unique_ptr<btCollisionDispatcher> dispatcher;
  std::unique_ptr<btDbvtBroadphase> broadphase;
  std::unique_ptr<btMultiBodyConstraintSolver> solver;
  std::unique_ptr<btMultiBodyDynamicsWorld> dyn;
  std::vector<std::unique_ptr<btMotionState>> motion;
  std::vector<std::unique_ptr<btRigidBody>> statics, obstacles;
  // The robot: one Featherstone multibody (exact joints), body b is multibody link b - 1.
  std::unique_ptr<btMultiBody> mb;
  std::vector<std::unique_ptr<btMultiBodyLinkCollider>> colliders;  // per body
  std::unique_ptr<btMultiBodyJointMotor> left_motor, right_motor;
  double left_err = 0, right_err = 0;  // integrated wheel-speed errors (rad)

  btCollisionShape* keep(std::unique_ptr<btCollisionShape> s) {
    shapes.push_back(std::move(s));
    return shapes.back().get();
  }

  void clear() {
    if (dyn) {
      for (auto* m : {left_motor.get(), right_motor.get()})
        if (m) dyn->removeMultiBodyConstraint(m);
      if (mb) dyn->removeMultiBody(mb.get());
      for (auto& c : colliders) dyn->removeCollisionObject(c.get());
      for (auto* v : {&obstacles, &statics})
        for (auto& b : *v) dyn->removeRigidBody(b.get());
    }
    left_motor.reset();
    right_motor.reset();
    colliders.clear();
    mb.reset();
    obstacles.clear();
    statics.clear();
    motion.clear();
    dyn.reset();
    solver.reset();
    broadphase.reset();
    dispatcher.reset();
    config.reset();
  }
  ~Impl() { clear(); }

  btRigidBody* add_static(btCollisionShape* shape, const btTransform& X, int tag, double friction) {
    btRigidBody::btRigidBodyConstructionInfo info(0.0, nullptr, shape);
    info.m_startWorldTransform = X;
    info.m_friction = friction;
    statics.push_back(std::make_unique<btRigidBody>(info));
    btRigidBody* b = statics.back().get();
    b->setUserIndex(tag);
    dyn->addRigidBody(b);
    return b;
  }
};

void check_drive_seconds(const World& world, double seconds, const std::string& option) {
  if (!std::isfinite(seconds) || seconds <= 0) throw InputError(option + ": must be a positive number of seconds");
  const double steps = seconds / world.physics_dt;
  if (steps > static_cast<double>(kMaxDrivePhysicsSteps))
    throw InputError(option + " " + std::to_string(seconds) + ": " + std::to_string(static_cast<long long>(steps)) +
                     " physics steps at the world's " + std::to_string(static_cast<long long>(std::llround(1.0 / world.physics_dt))) +
                     " Hz; the limit is " + std::to_string(kMaxDrivePhysicsSteps) + " (" + world.file + ")");
}

namespace {

struct PublishedDrive {
  const char* name;
  double v_max, omega_max, servo_rpm, servo_stall_nm;
};
// ROBOTIS e-manual, TurtleBot3 "Specifications" and the Dynamixel pages: XL430-W250-T 61 rev/min
// no-load at 12.0 V, stall 1.4 N m at 11.1 V; XM430-W210-T 77 rev/min at 12.0 V, stall 3.0 N m at 12.0 V.
constexpr PublishedDrive kPublished[] = {
    {"turtlebot3_burger", 0.22, 2.84, 61.0, 1.4},
    {"turtlebot3_waffle", 0.26, 1.82, 77.0, 3.0},
    {"turtlebot3_waffle_pi", 0.26, 1.82, 77.0, 3.0},
};

const PublishedDrive* published(const RobotModel& r) {
  for (const auto& p : kPublished)
    if (r.name == p.name) return &p;
  return nullptr;
}

const RobotJoint* wheel_joint(const RobotModel& r) {
  if (!r.wheels) return nullptr;
  for (const auto& j : r.joints)
    if (j.name == r.wheels->left_joint) return &j;
  return nullptr;
}

}  // namespace

PhysicsOptions options_for_robot(const RobotModel& robot, PhysicsOptions o) {
  if (const PublishedDrive* p = published(robot)) {
    o.limits.v_max = p->v_max;
    o.limits.omega_max = p->omega_max;
    o.limits.wheel_speed_max = p->servo_rpm * 2 * std::numbers::pi / 60;
    o.wheel_torque_max = p->servo_stall_nm;
  }
  if (const RobotJoint* j = wheel_joint(robot)) {
    if (j->velocity_limit > 0) o.limits.wheel_speed_max = j->velocity_limit;
    if (j->effort_limit > 0) o.wheel_torque_max = j->effort_limit;
  }
  return o;
}

std::string drive_limits_source(const RobotModel& robot) {
  const RobotJoint* j = wheel_joint(robot);
  const bool urdf = j && (j->velocity_limit > 0 || j->effort_limit > 0);
  std::string s = published(robot) ? "published figures of " + robot.name : "the Burger's figures (no published figures for '" + robot.name + "')";
  return urdf ? s + ", the wheel joints' <limit> from the URDF" : s;
}

std::shared_ptr<const RobotModel> load_world_robot(const World& world, const std::string& override_urdf,
                                                   const std::vector<std::string>& package_path_opt) {
  const std::string urdf = override_urdf.empty() ? world.robot : override_urdf;
  if (urdf.empty()) throw InputError(world.file + ": robot: missing (the URDF the physics tier drives); or pass --robot");
  RobotLoadOptions ro;
  ro.package_path = package_path(package_path_opt);
  return std::make_shared<const RobotModel>(load_robot(urdf, ro));
}

PhysicsSim::PhysicsSim(std::shared_ptr<const World> world, std::shared_ptr<const RobotModel> robot, PhysicsOptions opt)
    : world_(std::move(world)),
      robot_(std::move(robot)),
      opt_(opt),
      drive_(robot_->wheels ? robot_->wheels->radius : 1.0, robot_->wheels ? robot_->wheels->separation : 1.0, opt.limits),
      impl_(std::make_unique<Impl>()) {
  RLNAV_CHECK(world_ && robot_);
  if (!robot_->wheels)
    throw InputError(robot_->file + ": no drive wheels found (two continuous joints about the base's y axis, "
                     "their links with a collision cylinder, one on each side)");
  RLNAV_CHECK(world_->substeps >= 1 && world_->physics_dt > 0);
  RLNAV_CHECK(opt_.wheel_torque_max > 0 && opt_.solver_iterations > 0);
  Impl& I = *impl_;
  I.bodies = merge_fixed_links(*robot_);

  auto ground = std::make_unique<btStaticPlaneShape>(btVector3(0, 0, 1), 0.0);
  I.ground_shape = ground.get();
  I.keep(std::move(ground));
  const GridMap& m = world_->map;
  // One static body per merged rectangle: the broadphase culls them, where one compound of all
  // walls would be tested against the robot at every step.
  for (const CellRect& r : merge_blocked_cells(m)) {
    const double hx = r.width * m.resolution / 2, hy = r.height * m.resolution / 2, hz = world_->wall_height / 2;
    auto* box = static_cast<btBoxShape*>(I.keep(std::make_unique<btBoxShape>(btVector3(hx, hy, hz))));
    box->setMargin(0.001);  // sharp corners: lidar rays must meet the cells' true edges
    btTransform X;
    X.setIdentity();
    X.setOrigin(btVector3(m.origin_x + r.x * m.resolution + hx, m.origin_y + r.y * m.resolution + hy, hz));
    I.walls.push_back({box, X});
  }

  std::vector<bool>& is_wheel = I.is_wheel;
  is_wheel.assign(I.bodies.bodies.size(), false);
  for (const BodyJointSpec& J : I.bodies.joints)
    if (J.name == robot_->wheels->left_joint || J.name == robot_->wheels->right_joint) is_wheel[J.child] = true;
  for (std::size_t b = 0; b < I.bodies.bodies.size(); ++b) {
    const RigidBodySpec& B = I.bodies.bodies[b];
    RLNAV_CHECK(!B.colliders.empty());
    auto c = std::make_unique<btCompoundShape>(true);
    btCollisionShape* only = nullptr;
    for (const auto& col : B.colliders) {
      Geometry g = col.geometry;
      if (opt_.sphere_wheels && is_wheel[b] && g.type == Geometry::Type::Cylinder) g.type = Geometry::Type::Sphere;
      only = I.keep(make_shape(g));
      c->addChildShape(bt(col.X_BG), only);
    }
    // A centred sphere needs no compound (a wheel): one collision algorithm less per step.
    const bool bare = B.colliders.size() == 1 && B.colliders[0].X_BG.translation().norm() < 1e-12 &&
                      only->getShapeType() == SPHERE_SHAPE_PROXYTYPE;
    I.body_shapes.push_back(bare ? only : c.get());
    I.keep(std::move(c));
  }
  for (std::size_t j = 0; j < I.bodies.joints.size(); ++j) {
    const BodyJointSpec& J = I.bodies.joints[j];
    const RigidBodySpec& P = I.bodies.bodies[J.parent];
    // Axis in the root frame: forward wheel rotation is about +y (REP-103, x forward).
    const Eigen::Vector3d axis_R =
        (robot_->X_RL.at(P.name) * P.X_LB * J.X_PJ).linear() * J.axis;
    const double sign = axis_R.y() >= 0 ? 1.0 : -1.0;
    if (J.name == robot_->wheels->left_joint) I.left_joint = static_cast<int>(j), I.left_sign = sign;
    if (J.name == robot_->wheels->right_joint) I.right_joint = static_cast<int>(j), I.right_sign = sign;
  }
  RLNAV_CHECK(I.left_joint >= 0 && I.right_joint >= 0);

  for (const DynamicObstacleSpec& d : world_->dynamic_obstacles) {
    paths_.emplace_back(d, m, d.speed_ratio * opt_.limits.v_max);
    auto cyl = std::make_unique<btCylinderShapeZ>(btVector3(d.radius, d.radius, d.height / 2));
    I.obstacle_shapes.push_back(cyl.get());
    I.keep(std::move(cyl));
  }
  reset();
}

PhysicsSim::~PhysicsSim() = default;

void PhysicsSim::reset() {
  reset({world_->map.center_x(world_->start.x), world_->map.center_y(world_->start.y), world_->start_yaw});
}

void PhysicsSim::reset(PlanarPose start) {
  RLNAV_CHECK(std::isfinite(start.x) && std::isfinite(start.y) && std::isfinite(start.yaw));
  Impl& I = *impl_;
  I.clear();
  I.config = std::make_unique<btDefaultCollisionConfiguration>();
  I.dispatcher = std::make_unique<btCollisionDispatcher>(I.config.get());
  I.broadphase = std::make_unique<btDbvtBroadphase>();
  I.solver = std::make_unique<btMultiBodyConstraintSolver>();
  I.dyn = std::make_unique<btMultiBodyDynamicsWorld>(I.dispatcher.get(), I.broadphase.get(), I.solver.get(), I.config.get());
  I.dyn->setGravity(btVector3(0, 0, -opt_.gravity));
  I.dyn->getSolverInfo().m_numIterations = opt_.solver_iterations;

  btTransform id;
  id.setIdentity();
  I.add_static(I.ground_shape, id, kGround, 1.0);
  for (const auto& [box, X] : I.walls) I.add_static(box, X, kWall, 0.5);

  const Eigen::Isometry3d X_WR = planar(start);
  const auto& bodies = I.bodies.bodies;
  const RigidBodySpec& base = bodies[0];
  I.mb = std::make_unique<btMultiBody>(static_cast<int>(bodies.size()) - 1, base.mass * dyn_.mass_scale,
                                       bt(Eigen::Vector3d(base.principal_inertia * dyn_.mass_scale)), false, false);
  I.mb->setBaseWorldTransform(bt(Eigen::Isometry3d(X_WR * robot_->X_RL.at(base.name) * base.X_LB)));
  I.mb->setLinearDamping(0);
  I.mb->setAngularDamping(0);
  I.mb->setHasSelfCollision(false);
  for (const BodyJointSpec& J : I.bodies.joints) {
    // Body indices follow the joints breadth-first, so a parent precedes its child.
    RLNAV_CHECK(J.child >= 1 && J.parent < J.child);
    const RigidBodySpec& C = bodies[J.child];
    const Eigen::Quaterniond q_CP(J.X_CJ.linear() * J.X_PJ.linear().transpose());
    I.mb->setupRevolute(J.child - 1, C.mass, bt(C.principal_inertia), J.parent - 1,
                        btQuaternion(q_CP.x(), q_CP.y(), q_CP.z(), q_CP.w()),
                        bt(Eigen::Vector3d(J.X_CJ.linear() * J.axis)), bt(Eigen::Vector3d(J.X_PJ.translation())),
                        bt(Eigen::Vector3d(-J.X_CJ.translation())), true);
  }
  I.mb->finalizeMultiDof();
  I.dyn->addMultiBody(I.mb.get());
  btAlignedObjectArray<btQuaternion> scratch_q;
  btAlignedObjectArray<btVector3> scratch_m;
  I.mb->forwardKinematics(scratch_q, scratch_m);
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    const int link = static_cast<int>(b) - 1;
    I.colliders.push_back(std::make_unique<btMultiBodyLinkCollider>(I.mb.get(), link));
    btMultiBodyLinkCollider* c = I.colliders.back().get();
    c->setCollisionShape(I.body_shapes[b]);
    c->setWorldTransform(link < 0 ? I.mb->getBaseWorldTransform() : I.mb->getLink(link).m_cachedWorldTransform);
    c->setFriction(I.is_wheel[b] ? opt_.wheel_friction * dyn_.friction_scale : opt_.body_friction);
    c->setUserIndex(kRobot);
    c->setActivationState(DISABLE_DEACTIVATION);
    I.dyn->addCollisionObject(c, btBroadphaseProxy::DefaultFilter, btBroadphaseProxy::AllFilter);
    if (link < 0) I.mb->setBaseCollider(c);
    else I.mb->getLink(link).m_collider = c;
  }
  const double impulse = opt_.wheel_torque_max * world_->physics_dt;
  I.left_motor = std::make_unique<btMultiBodyJointMotor>(I.mb.get(), I.bodies.joints[I.left_joint].child - 1, 0.0, impulse);
  I.right_motor = std::make_unique<btMultiBodyJointMotor>(I.mb.get(), I.bodies.joints[I.right_joint].child - 1, 0.0, impulse);
  I.dyn->addMultiBodyConstraint(I.left_motor.get());
  I.dyn->addMultiBodyConstraint(I.right_motor.get());

  for (std::size_t o = 0; o < paths_.size(); ++o) {
    const PlanarPose p = paths_[o].at(0.0);  // the same at any speed
    I.motion.push_back(std::make_unique<btDefaultMotionState>(bt(planar(p, world_->dynamic_obstacles[o].height / 2))));
    btRigidBody::btRigidBodyConstructionInfo info(0.0, I.motion.back().get(), I.obstacle_shapes[o]);
    I.obstacles.push_back(std::make_unique<btRigidBody>(info));
    btRigidBody* b = I.obstacles.back().get();
    b->setCollisionFlags(b->getCollisionFlags() | btCollisionObject::CF_KINEMATIC_OBJECT);
    b->setActivationState(DISABLE_DEACTIVATION);
    b->setUserIndex(kObstacle);
    I.dyn->addRigidBody(b);
  }
  I.left_err = I.right_err = 0;
  drive_.reset();
  time_ = 0;
  steps_ = 0;
  substeps_ = 0;
  contacts_ = {};
}

void PhysicsSim::set_dynamics(const EpisodeDynamics& d) {
  RLNAV_CHECK(d.mass_scale > 0 && d.friction_scale > 0 && d.obstacle_speed_scale >= 0);
  dyn_ = d;
}

void PhysicsSim::step(double v, double omega, SubstepObserver* observer, const StepActuation* act) {
  Impl& I = *impl_;
  const StepActuation none;
  const StepActuation& A = act ? *act : none;
  RLNAV_CHECK(A.substeps >= 0 && A.early_substeps >= 0);
  const int n_sub = A.substeps > 0 ? A.substeps : world_->substeps;
  drive_.command(A.early_substeps > 0 ? A.early_v : v, A.early_substeps > 0 ? A.early_omega : omega);
  contacts_ = {};
  const double dt = world_->physics_dt;
  for (int s = 0; s < n_sub; ++s) {
    if (s == A.early_substeps && s > 0) drive_.command(v, omega);
    WheelSpeeds w = drive_.step(dt);
    if (act) {
      const double mean = (w.left + w.right) / 2, half = (w.right - w.left) / 2 * A.turn_scale;
      w.left = (mean - half) * A.gain_left;
      w.right = (mean + half) * A.gain_right;
    }
    const int ll = I.bodies.joints[I.left_joint].child - 1, rl = I.bodies.joints[I.right_joint].child - 1;
    I.left_err += (I.left_sign * w.left - I.mb->getJointVel(ll)) * dt;
    I.right_err += (I.right_sign * w.right - I.mb->getJointVel(rl)) * dt;
    I.left_motor->setVelocityTarget(I.left_sign * w.left + opt_.servo_ki * I.left_err);
    I.right_motor->setVelocityTarget(I.right_sign * w.right + opt_.servo_ki * I.right_err);
    // Kinematic bodies: Bullet derives their velocity from the motion state's new pose.
    const double t_next = static_cast<double>(substeps_ + 1) * dt;
    for (std::size_t o = 0; o < paths_.size(); ++o) {
      const PlanarPose p = paths_[o].at(t_next * dyn_.obstacle_speed_scale);
      I.obstacles[o]->getMotionState()->setWorldTransform(bt(planar(p, world_->dynamic_obstacles[o].height / 2)));
    }
    I.dyn->stepSimulation(dt, 0, dt);
    const int n = I.dispatcher->getNumManifolds();
    for (int k = 0; k < n; ++k) {
      const btPersistentManifold* pm = I.dispatcher->getManifoldByIndexInternal(k);
      int ta = pm->getBody0()->getUserIndex(), tb = pm->getBody1()->getUserIndex();
      if (ta == kRobot) std::swap(ta, tb);
      if (tb != kRobot || (ta != kWall && ta != kObstacle)) continue;
      for (int c = 0; c < pm->getNumContacts(); ++c)
        if (pm->getContactPoint(c).getDistance() <= 1e-3) (ta == kWall ? contacts_.wall : contacts_.obstacle) = true;
    }
    ++substeps_;
    time_ = t_next;
    if (observer) observer->after_substep(s);
  }
  ++steps_;
}

bool PhysicsSim::diverged() const {
  const btMultiBody& mb = *impl_->mb;
  auto bad = [](const btVector3& v) { return !std::isfinite(v.x()) || !std::isfinite(v.y()) || !std::isfinite(v.z()); };
  if (bad(mb.getBaseWorldTransform().getOrigin()) || bad(mb.getBaseVel()) || bad(mb.getBaseOmega())) return true;
  const btQuaternion q = mb.getWorldToBaseRot();
  if (!std::isfinite(q.x()) || !std::isfinite(q.y()) || !std::isfinite(q.z()) || !std::isfinite(q.w())) return true;
  for (int j = 0; j < mb.getNumLinks(); ++j)
    if (!std::isfinite(mb.getJointPos(j)) || !std::isfinite(mb.getJointVel(j))) return true;
  return false;
}

PlanarPose PhysicsSim::pose() const {
  const Eigen::Isometry3d X = link_pose(robot_->root);
  const Eigen::Vector3d xa = X.linear().col(0);
  return {X.translation().x(), X.translation().y(), std::atan2(xa.y(), xa.x())};
}

Eigen::Isometry3d PhysicsSim::link_pose(const std::string& link) const {
  const auto it = impl_->bodies.body_of.find(link);
  RLNAV_CHECK(it != impl_->bodies.body_of.end());
  const RigidBodySpec& B = impl_->bodies.bodies[it->second];
  return eig(impl_->colliders[it->second]->getWorldTransform()) * B.X_LB.inverse() * impl_->bodies.X_GL.at(link);
}

bool PhysicsSim::on_base(const std::string& link) const {
  const auto it = impl_->bodies.body_of.find(link);
  return it != impl_->bodies.body_of.end() && it->second == 0;
}

Eigen::Vector3d PhysicsSim::point_velocity(const std::string& link) const {
  RLNAV_CHECK(on_base(link));
  const btMultiBody& mb = *impl_->mb;
  const Eigen::Vector3d r = link_pose(link).translation() - eig(mb.getBaseWorldTransform().getOrigin());
  return eig(mb.getBaseVel()) + eig(mb.getBaseOmega()).cross(r);
}

Eigen::Vector3d PhysicsSim::angular_velocity(const std::string& link) const {
  RLNAV_CHECK(on_base(link));
  return eig(impl_->mb->getBaseOmega());
}

double PhysicsSim::wheel_angle_left() const {
  return impl_->left_sign * impl_->mb->getJointPos(impl_->bodies.joints[impl_->left_joint].child - 1);
}
double PhysicsSim::wheel_angle_right() const {
  return impl_->right_sign * impl_->mb->getJointPos(impl_->bodies.joints[impl_->right_joint].child - 1);
}

std::vector<PlanarPose> PhysicsSim::obstacle_poses() const {
  std::vector<PlanarPose> out;
  for (const ObstaclePath& p : paths_) out.push_back(p.at(time_ * dyn_.obstacle_speed_scale));
  return out;
}

std::optional<double> PhysicsSim::ray_cast(const Eigen::Vector3d& from, const Eigen::Vector3d& to) const {
  NotRobotRay cb(bt(from), bt(to));
  // GJK convex cast: the default sub-simplex cast is centimetres off at box corners.
  cb.m_flags = btTriangleRaycastCallback::kF_UseGjkConvexCastRaytest;
  impl_->dyn->rayTest(bt(from), bt(to), cb);
  if (!cb.hasHit()) return std::nullopt;
  return cb.m_closestHitFraction;
}

int PhysicsSim::num_wall_boxes() const { return static_cast<int>(impl_->walls.size()); }

}  // namespace rlnav
