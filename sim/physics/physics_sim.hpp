#pragma once
// The physics tier's mutable state (docs/simulation.md#physics): a Bullet world built from an
// immutable World and RobotModel, rebuilt at every reset so that the same inputs give the same
// trajectory bit for bit. Bullet stays behind this header (double-precision build).
#include <Eigen/Geometry>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "sim/physics/diff_drive.hpp"
#include "sim/physics/obstacle_path.hpp"
#include "sim/robot/robot_model.hpp"
#include "sim/world/world.hpp"

namespace rlnav {

enum class ContactKind { None, Wall, Obstacle };
const char* contact_name(ContactKind k);  // "wall", "obstacle", "none"

struct Contacts {
  bool wall = false, obstacle = false;
  // One kind for reports: an obstacle (the other robot) outranks a wall.
  ContactKind kind() const { return obstacle ? ContactKind::Obstacle : wall ? ContactKind::Wall : ContactKind::None; }
};

struct PhysicsOptions {
  DiffDriveLimits limits;
  // ROBOTIS XL430-W250-T, the Burger's wheel servo: stall torque 1.4 N m at 11.1 V (e-manual).
  double wheel_torque_max = 1.4;  // N m
  double wheel_friction = 1.0;
  // Chassis and ball caster: a ball caster rolls, so it drags little.
  double body_friction = 0.02;
  // At 50 Hz, 20 iterations keep the wheels' slip in turns as small as 6 did at 240 Hz (EKF test
  // route: 0.07 m of drift in 10 m) for a third of the cost (docs/simulation.md#physics).
  int solver_iterations = 20;
  // The servo's velocity loop: an integral term on the wheel-speed error removes the steady lag
  // of Bullet's iterative motor constraint, as the XL430's velocity PI controller does.
  double servo_ki = 20.0;  // 1/s
  // Drive wheels touch the ground as spheres of the wheel radius (one exact contact point) rather
  // than as their URDF cylinders, whose line contact Bullet approximates by jittering points.
  bool sphere_wheels = true;
  double gravity = 9.80665;  // m/s^2, standard gravity
};

// The drive limits and wheel torque of `robot` (docs/simulation.md#drive-limits), on top of `base`:
// the published figures of the robots we know by their URDF name (ROBOTIS e-manual,
// "Specifications": the Burger 0.22 m/s and 2.84 rad/s with XL430-W250-T servos, the Waffle and
// Waffle Pi 0.26 m/s and 1.82 rad/s with XM430-W210-T servos), then the wheel joints' own
// <limit velocity/effort> where the URDF gives them. Any other robot keeps `base`'s (the Burger's).
PhysicsOptions options_for_robot(const RobotModel& robot, PhysicsOptions base = {});
// Where options_for_robot's numbers come from, for `check` and `robot-info`.
std::string drive_limits_source(const RobotModel& robot);


// The robot the physics tier drives in `world`: its `robot:` URDF, or `override_urdf` when given;
// InputError when there is neither.
// `--seconds` of a constant-command drive (rlnav drive, render --cmd) is bounded in work, not only
// in simulated time: a fast physics rate makes each simulated second cost more (docs/formats.md#limits).
inline constexpr long long kMaxDrivePhysicsSteps = 2'000'000;
// InputError naming the option when `seconds` is not finite and positive or needs more physics steps.
void check_drive_seconds(const World& world, double seconds, const std::string& option = "--seconds");

std::shared_ptr<const RobotModel> load_world_robot(const World& world, const std::string& override_urdf,
                                                   const std::vector<std::string>& package_path_opt);

// What an episode changes of the robot's and the world's dynamics (env.randomize,
// docs/environments.md#domain-randomization); the identity by default.
struct EpisodeDynamics {
  double mass_scale = 1.0;            // the base body's mass and inertia (a payload spread over it)
  double friction_scale = 1.0;        // of the drive wheels' friction
  double obstacle_speed_scale = 1.0;  // moving obstacles run their paths this much faster
};

// What one control step changes of the command's way to the wheels (latency, jitter, servo errors).
struct StepActuation {
  int substeps = 0;  // physics steps of this control step; 0: the world's
  // The first `early_substeps` run the earlier command (a command arriving late in the step).
  int early_substeps = 0;
  double early_v = 0, early_omega = 0;
  // Each wheel's servo reaches gain x its target; the software's wheel mixing turns turn_scale x
  // as fast as the drive's geometry says (a wrong wheel separation).
  double gain_left = 1.0, gain_right = 1.0, turn_scale = 1.0;
};

class PhysicsSim {
 public:
  PhysicsSim(std::shared_ptr<const World> world, std::shared_ptr<const RobotModel> robot, PhysicsOptions opt = {});
  ~PhysicsSim();
  PhysicsSim(const PhysicsSim&) = delete;
  PhysicsSim& operator=(const PhysicsSim&) = delete;

  // Rebuilds the Bullet world with the robot at rest at the world's start, or at `pose`.
  void reset();
  void reset(PlanarPose pose);
  // The dynamics the next resets build (mass, friction) and run (obstacle speeds).
  void set_dynamics(const EpisodeDynamics& d);
  // What runs after every physics substep (sensors sampling faster than the control rate). The
  // caller of step() passes it, so nothing is installed in the sim for a second user to replace.
  struct SubstepObserver {
    virtual ~SubstepObserver() = default;
    virtual void after_substep(int index) = 0;  // index within the control step
  };
  // One control step: the command (limited by the diff drive) through the controller for
  // world.substeps physics steps. contacts() then holds what touched the robot during it.
  void step(double v, double omega, SubstepObserver* observer = nullptr, const StepActuation* act = nullptr);
  // Any non-finite state of the robot's body (a diverged solver); checked after each step.
  bool diverged() const;

  const World& world() const { return *world_; }
  const RobotModel& robot() const { return *robot_; }
  const PhysicsOptions& options() const { return opt_; }
  const DiffDrive& drive() const { return drive_; }
  double time() const { return time_; }
  long long steps() const { return steps_; }
  const Contacts& contacts() const { return contacts_; }

  // Ground truth: the root link's planar pose, any link's pose, velocities in the world frame.
  PlanarPose pose() const;
  Eigen::Isometry3d link_pose(const std::string& link) const;
  // Velocities of links on the base body (where sensors mount): of the link frame's origin.
  bool on_base(const std::string& link) const;
  Eigen::Vector3d point_velocity(const std::string& link) const;
  Eigen::Vector3d angular_velocity(const std::string& link) const;
  // Accumulated drive-wheel angles (rad), positive forward; 0 at reset.
  double wheel_angle_left() const;
  double wheel_angle_right() const;
  std::vector<PlanarPose> obstacle_poses() const;
  const std::vector<ObstaclePath>& obstacle_paths() const { return paths_; }

  // Bullet's ray cast against walls, ground and obstacles (never the robot): the hit fraction
  // along from -> to, or nothing. The reference the sensors' fast paths are tested against.
  std::optional<double> ray_cast(const Eigen::Vector3d& from, const Eigen::Vector3d& to) const;
  int num_wall_boxes() const;

 private:
  struct Impl;
  std::shared_ptr<const World> world_;
  std::shared_ptr<const RobotModel> robot_;
  PhysicsOptions opt_;
  DiffDrive drive_;
  std::vector<ObstaclePath> paths_;
  std::unique_ptr<Impl> impl_;
  EpisodeDynamics dyn_;
  double time_ = 0;
  long long steps_ = 0;
  long long substeps_ = 0;  // physics steps since reset
  Contacts contacts_;
};

}  // namespace rlnav
