#pragma once
// The paper's a priori knowledge (a) on the physics tier: an illegal-action filter. It predicts
// the short arc a command would drive from the robot's own pose estimate and rejects commands
// whose arc would bring the footprint onto a wall of the known map or onto an obstacle point of
// the current lidar scan (never ground truth the robot could not sense). A rejected command is
// replaced by the nearest safe one on a lattice of the action box.
//
// Horizon: 0.4 s = one control period (0.1 s: the command holds that long before the next
// decision) + the time to brake from top speed (0.21 m/s at 1.1 m/s^2: 0.19 s) + 0.1 s for the
// pose estimate's error. The arc follows the drive's acceleration limits from the current velocity.
#include <vector>

#include "sim/physics/diff_drive.hpp"
#include "sim/physics/obstacle_path.hpp"
#include "sim/world/grid_map.hpp"

namespace rlnav {

struct SafetyConfig {
  double horizon_s = 0.4;
  double dt = 0.05;                  // arc sampling
  double radius_m = 0.12;            // footprint circle about the base frame (for the map's walls)
  // The footprint's rectangle in the base frame (for scan points: exact under rotation, where a
  // square chassis sweeps its corners).
  double x_min = -0.12, x_max = 0.12, y_min = -0.12, y_max = 0.12;
  double margin_m = 0.05;           // covers the pose estimate's drift over a long episode (a few cm)
  double obstacle_speed = 0.11;      // m/s: unmapped points may move this fast towards the arc
  // Unmapped points grow as if they had moved for this long already when the arc starts: room to
  // get out of the way of an obstacle that keeps coming (0: only over the arc itself).
  double lead_s = 0.0;
  // s: the actuation delay the filter assumes (a command reaches the wheels this long after it is
  // sent): each arc starts where the commands already sent leave the robot (set_pending).
  double delay_s = 0.0;
};

// A command sent but not yet at the wheels, and how long it will still drive them (s).
struct PendingCommand {
  double v = 0, omega = 0, duration_s = 0;
};

// The action box [-1, 1]^2 and commands: v = v_max (a0 + 1) / 2 (forward only) or v_max a0 (with
// reverse), omega = omega_max a1; command_to_box is the inverse, clipped to the box.
void box_to_command(const std::vector<float>& a, bool reverse, const DiffDriveLimits& L, double& v, double& omega);
std::vector<float> command_to_box(double v, double omega, bool reverse, const DiffDriveLimits& L);

// Which lattice nearest_safe searches.
struct LatticeOptions {
  bool reverse_box = false;  // the action box drives backwards too (env.reverse)
  bool reverse = false;      // replacements may reverse though the box does not (prior.filter_reverse)
};

class SafetyFilter {
 public:
  SafetyFilter(const GridMap& map, SafetyConfig c, DiffDriveLimits lim);
  const SafetyConfig& config() const { return c_; }
  // The points of a scan (world frame, x0, y0, x1, ...): those on known walls, and the rest,
  // which may move at obstacle_speed.
  void set_points(std::vector<double> still, std::vector<double> moving = {});
  // The commands the wheels will still drive before the one being chosen (oldest first; with
  // SafetyConfig::delay_s): every arc below is checked from the pose and velocity they lead to
  // (latency compensation, as a delay-aware MPC predicts its first state). Empty: from the pose.
  void set_pending(std::vector<PendingCommand> pending);
  // Whether the arc from `pose` at velocity (v0, w0) towards command (v, w) stays clear.
  bool safe(const PlanarPose& pose, double v0, double w0, double v, double w) const;
  // The arc's least clearance beyond the required one (m): >= 0 exactly when safe. With
  // stop_early, returns at the first violation (any negative value).
  double score(const PlanarPose& pose, double v0, double w0, double v, double w, bool stop_early = false) const;
  // The nearest safe command to (v, omega) on a 9 x 17 lattice of the action box (ties: lattice
  // order), a change of speed counting 4 times a change of turn; with o.reverse, 17 x 17 commands
  // from -v_max to v_max. Nothing safe: the command that keeps the most room. Replaces v, omega.
  void nearest_safe(const PlanarPose& pose, const DiffDrive& drive, const LatticeOptions& o, double& v, double& omega) const;
  // Distance to the nearest known wall within `reach` (reach when none), and to the nearest point.
  double wall_distance(double x, double y, double reach) const;
  // Distance from the footprint rectangle at (x, y, yaw) to the nearest point.
  double point_distance(double x, double y, double yaw) const;
  std::size_t num_points() const { return (still_.size() + moving_.size()) / 2; }

 private:
  // What every arc from one pose shares, computed once for the up to 289 candidates of a step:
  // the clearances already given up, and the points near enough to matter (the rest are more than
  // 5 cm beyond any requirement from every point an arc can reach, so culling them changes no
  // decision and no negative score).
  struct Base {
    bool valid = false;
    double x = 0, y = 0, yaw = 0, v0 = 0, w0 = 0;  // the key: the pose and velocity asked about
    PlanarPose start;                               // where the pending commands leave the robot
    double sv = 0, sw = 0;                          // and its velocity there
    double rw = 0, rp = 0, rm0 = 0;
    std::vector<double> still, moving;
  };
  const Base& base(const PlanarPose& pose, double v0, double w0) const;

  const GridMap& map_;
  SafetyConfig c_;
  DiffDriveLimits lim_;
  std::vector<double> still_, moving_;
  std::vector<PendingCommand> pending_;
  mutable Base base_;
};

}  // namespace rlnav
