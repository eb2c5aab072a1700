#pragma once
// The Euclidean shortest path of a point through a map's free cells (docs/metrics.md#spl): the
// lower bound that no robot, however it drives, can beat. SPL and the path ratio on the physics
// tier are measured against it; an 8-connected route is up to 8 % longer than a straight line.
#include <algorithm>
#include <vector>

#include "sim/world/grid_map.hpp"

namespace rlnav {

// Free space is the closed union of the free cells (unknown and out of bounds are blocked). A
// segment may touch a blocked cell (run along its edge, graze its corner) but not enter it, and
// may not slip between two blocked cells that meet at a corner. Shortest paths bend only at
// grid points with exactly one blocked cell of four (the free space's reflex corners), so the
// search is A* over those corners with visibility tested lazily (exact, no discretization of
// the angle).
class AnyAngle {
 public:
  AnyAngle() = default;
  explicit AnyAngle(const GridMap& map);
  // Metres from (x0, y0) to (x1, y1), world frame; +inf when no path joins them or either
  // point lies outside the free space.
  double shortest_m(double x0, double y0, double x1, double y1) const;
  // In cell units: cell (i, j) is the square [i, i + 1] x [j, j + 1].
  bool visible(double px, double py, double qx, double qy) const;
  double cell_length(double px, double py, double qx, double qy) const;  // +inf as above
  std::size_t corners() const { return cx_.size(); }

 private:
  bool blocked(int x, int y) const { return !map_->free(x, y); }
  const GridMap* map_ = nullptr;
  std::vector<int> cx_, cy_;          // the reflex corners (grid points)
  std::vector<signed char> sx_, sy_;  // the quadrant of each one's blocked cell (-1 or +1)
};

// SPL's reference on the physics tier: the shortest way to the goal disk, given the point's
// shortest path to its centre.
inline double to_goal_disk_m(double shortest_m, double goal_radius_m) { return std::max(0.0, shortest_m - goal_radius_m); }

}  // namespace rlnav
