#pragma once
// Shortest paths on the 8-connected grid: orthogonal cost 1, diagonal sqrt(2), no corner cutting.
#include <optional>
#include <vector>

#include "sim/world/grid_map.hpp"

namespace rlnav {

struct GridPath {
  std::vector<CellXY> cells;  // start first, goal last
  double length = 0.0;        // in cells
};

// Exact optimum (octile heuristic, admissible and consistent). nullopt when unreachable.
std::optional<GridPath> astar(const GridMap& map, CellXY start, CellXY goal);

// Geodesic distance (cells) from every cell to `goal` under the same move rules; +inf where
// unreachable or blocked. Index as map.index(cell).
std::vector<double> distance_field(const GridMap& map, CellXY goal);

}  // namespace rlnav
