#pragma once
// The immutable description of a world (docs/formats.md#world-files): loaded and validated once,
// then shared read-only by every environment built on it.
#include <memory>
#include <string>
#include <vector>

#include "sim/world/grid_map.hpp"

namespace rlnav {

struct DynamicObstacleSpec {
  double radius = 0.1;             // metres (physics tier)
  double speed_ratio = 0.5;        // fraction of the planning robot's top speed; grid: cells per step
  double height = 0.2;             // metres (physics tier): about a Burger's height, so a lidar sees it
  std::vector<CellXY> waypoints;   // cells
  bool loop = true;                // true: back to the first waypoint after the last; false: stop at the last
};

struct World {
  std::string file;                // the world file
  std::string map_file;            // resolved map path
  GridMap map;
  double wall_height = 0.5;        // metres
  CellXY start;
  double start_yaw = 0.0;          // rad, CCW from +x
  CellXY goal;
  double goal_radius = 0.2;        // metres
  int max_steps = 400;             // grid-tier episode limit (steps) -> truncated
  double time_limit_s = 0;         // physics-tier episode limit (simulated s) -> truncated; 0: max_steps * control_dt
  std::string robot;               // resolved URDF path, empty when none
  // Physics tier: fixed physics step and control step, the latter a whole number of the former.
  // 50 Hz with 20 solver iterations: the Burger drives as at 240 Hz with 6 (distances within
  // 0.5%, the same slip in turns) at a third of the cost (docs/simulation.md#physics).
  double physics_dt = 1.0 / 50.0;  // seconds
  double control_dt = 0.1;          // seconds
  int substeps = 5;                 // control_dt / physics_dt
  std::vector<DynamicObstacleSpec> dynamic_obstacles;
  // A world made in memory (a run's generated worlds, docs/worlds.md#training-on-generated-worlds):
  // the command that writes it to files; file is then only its name.
  std::string generated;

  double time_limit() const { return time_limit_s > 0 ? time_limit_s : max_steps * control_dt; }
};

// An episode's length in control steps (grid max_steps; physics time_limit_s / control_dt): its
// actions are kept for resume and its recording in memory (docs/formats.md#limits).
inline constexpr long long kMaxEpisodeSteps = 1'000'000;

std::shared_ptr<const World> load_world(const std::string& file);
// The world file that load_world reads back as w (every number exact, physics and obstacles
// included), naming map_file for its map and robot_ref for its robot (empty: none). The map must
// be one an ASCII map can hold (origin 0): write it with ascii_map.
std::string world_yaml_text(const World& w, const std::string& map_file, const std::string& robot_ref);

// The most entries a world list may hold.
inline constexpr std::size_t kMaxWorldList = 10000;
// A world list (docs/formats.md#world-lists): a .txt file naming one world file per line, relative
// to the list's folder; blank lines and lines starting with '#' are skipped. The entries as
// written, in order; InputError naming the list and line for an entry that does not exist.
std::vector<std::string> read_world_list(const std::string& file);
// The .yaml worlds of a folder, by name; InputError naming the folder when it has none.
std::vector<std::string> folder_worlds(const std::string& dir);
// A world argument expanded: a folder to its worlds, a .txt list to its entries (resolved), a file
// to itself.
std::vector<std::string> expand_world_arg(const std::string& path);

// Cells of the 8-connected straight line from a to b, both included (Bresenham).
std::vector<CellXY> line_cells(CellXY a, CellXY b);

}  // namespace rlnav
