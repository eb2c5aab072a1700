#pragma once
// Blocked cells merged into few axis-aligned rectangles: the static geometry of the physics tier
// (one box per rectangle, never one body per cell) and of rendering.
#include <vector>

#include "sim/world/grid_map.hpp"

namespace rlnav {

struct CellRect {
  int x = 0, y = 0;        // lower-left cell
  int width = 1, height = 1;  // in cells
};

// Greedy cover: scanning rows from y = 0, each unclaimed blocked cell starts a rectangle grown as
// wide as possible, then as tall as the whole width allows. The rectangles do not overlap and
// cover exactly the blocked cells (occupied, and unknown when unknown_blocks). Deterministic.
std::vector<CellRect> merge_blocked_cells(const GridMap& map, bool unknown_blocks = true);

}  // namespace rlnav
