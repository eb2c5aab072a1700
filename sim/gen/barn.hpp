#pragma once
// BARN's worlds as rlnav worlds (docs/worlds.md#barn): the cylinders of a Gazebo world and the
// generator's path file, on BARN's 0.15 m lattice in BARN's own world frame (map_server maps with
// their origin), either the whole benchmark arena or the 30 x 30 obstacle field alone.
#include <string>
#include <utility>
#include <vector>

#include "sim/world/grid_map.hpp"
#include "sim/world/npy.hpp"
#include "sim/world/sdf.hpp"

namespace rlnav {

enum class BarnLayout { Arena, Field };

// Facts of the benchmark (../shared/testdata/barn/README.md; Perille et al., SSRR 2020).
inline constexpr double kBarnCellM = 0.15;
inline constexpr double kBarnCylinderRadiusM = 0.075;
inline constexpr int kBarnFieldSide = 30;
inline constexpr double kBarnRow0X = -4.425, kBarnCol0Y = 5.175;  // field cell (0, 0)'s centre
inline constexpr double kBarnStartX = -2.25, kBarnStartY = 3.0, kBarnGoalX = -2.25, kBarnGoalY = 13.0;
inline constexpr double kBarnGoalRadiusM = 1.0;
// Open ground we add around the arena before a closing wall: the arena is open beyond the field.
inline constexpr int kBarnArenaMarginCells = 10;
inline constexpr double kBarnArenaTopY = 15.0;
// Free cells before each open end of the field layout, then a wall.
inline constexpr int kBarnFieldApronCells = 3;
inline constexpr double kBarnFieldGoalRadiusM = 0.15;
inline constexpr int kBarnWorlds = 300;

struct BarnWorld {
  GridMap map;                 // start and goal set; map cell (i, j) is BARN's x and y
  double start_yaw = 0;
  double goal_radius = 0;
  std::vector<CellXY> path;    // BARN's path cells in map cells, first column first
  std::vector<CellXY> route;   // A* on the map inflated for the robot, start first
  double route_m = 0;
  double barn_path_m = 0;      // BARN's path length (start, path cells, goal) as its challenge computes it
  double time_limit_s = 0;
  int max_steps = 0;
  int filled = 0;              // interior cells the BARN writer left out, filled back
  GridMap field;               // the 30 x 30 field alone, BARN's path on it (for the difficulty metrics)
  std::vector<CellXY> field_path;
};

// InputError naming sdf_file (with the model and its line) for a cylinder off BARN's lattice, of
// another radius or outside the arena, and npy_file for a path that is not (n >= 2, 2) cells of
// the field or runs through a blocked cell; and naming both when the robot (inflate_m: its radius
// plus the planner's clearance) has no route from start to goal.
BarnWorld barn_world(const SdfWorld& sdf, const std::string& sdf_file, const NpyArray& path, const std::string& npy_file,
                     BarnLayout layout, double inflate_m, double top_speed_mps, double time_factor);

// The world file (the map as `map_file`, a map_server YAML), the map_server YAML (its PGM as
// `image`) and the PGM (P5, 0 blocked, 254 free).
std::string barn_world_yaml(const BarnWorld& b, int index, BarnLayout layout, const std::string& map_file,
                            const std::string& robot);
std::string map_server_yaml(const GridMap& m, const std::string& image);
std::string pgm_image(const GridMap& m);

// BARN's published world lists (README there): the challenge's local test list (0, 6, ..., 294)
// and the ros_jackal generalization split's 50 test and 250 training worlds.
std::vector<int> barn_challenge_50();
std::vector<int> barn_ros_jackal_test_50();
std::vector<int> barn_ros_jackal_train_250();
// The three by name (challenge_50, ros_jackal_test_50, ros_jackal_train_250), in that order:
// rlnav import barn writes splits/NAME.txt for each.
const std::vector<std::pair<std::string, std::vector<int>>>& barn_splits();

}  // namespace rlnav
