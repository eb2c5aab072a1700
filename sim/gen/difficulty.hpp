#pragma once
// How hard a world is to navigate (docs/worlds.md#difficulty): BARN's five metrics (Perille,
// Truong, Xiao and Stone, "Benchmarking Metric Ground Navigation", SSRR 2020), measured along a
// route from cell centres, in metres where they are lengths.
#include <vector>

#include "sim/sensors/raycast.hpp"
#include "sim/world/grid_map.hpp"

namespace rlnav {

struct Difficulty {
  double closest_wall_m = 0;             // mean distance to the nearest blocked cell
  double visibility_m = 0;               // mean free ray length, 32 rays per cell
  double dispersion = 0;                 // mean alternations open/closed among 32 rays at 2 m
  double characteristic_dimension_m = 0; // mean width of the narrowest chord through the cell (16 axes)
  double tortuosity = 0;                 // the free space's shortest path over the straight line, start to goal
  double shortest_path_m = 0;            // that shortest path (AnyAngle), start cell centre to goal cell centre
};
inline constexpr int kVisibilityRays = 32;
inline constexpr double kDispersionRadiusM = 2.0;

// The distance (m) from (x, y) along `angle` to the first blocked or unknown cell: the lidar's
// exact grid traversal (`rays` built on `m`), where the map's edge counts as blocked too.
double free_ray_m(const Raycaster2D& rays, const GridMap& m, double x, double y, double angle);
// Along `route` (cells, start first, at least one): RLNAV_CHECK that every cell is free.
Difficulty difficulty(const GridMap& m, const std::vector<CellXY>& route);

}  // namespace rlnav
