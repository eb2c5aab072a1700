#pragma once
// A global plan that keeps off the walls, as move_base's navfn plans on a costmap inflated with a
// cost that decays away from obstacles (docs/planners.md#the-global-plan): A* on the map split
// into finer cells, cells nearer a wall than the body's half-width forbidden, each step's cost its
// length times 1 + weight exp(-(clearance - half_width) / decay). It centres the route in
// passages the 8-connected route on the inflated map closes (a doorway two cells wide).
#include <vector>

#include "sim/physics/obstacle_path.hpp"
#include "sim/world/grid_map.hpp"

namespace rlnav {

struct CostmapConfig {
  int split = 4;            // each cell into split x split (fewer when the map is large)
  double weight = 4.0;      // the cost next to the body's limit, over free space's 1
  double decay_m = 0.08;    // how fast it falls off with clearance
  double cap_m = 0.6;       // clearance beyond this costs nothing more
};

// Metres, from the cell of (sx, sy) to that of (gx, gy), as fine-cell centres with the exact start
// and goal points at its ends. Empty when no route is wide enough for half_width_m (then also
// with the start's or goal's cell closed by it: those two are always allowed).
std::vector<PlanarPose> costmap_route(const GridMap& map, double half_width_m, double sx, double sy, double gx, double gy,
                                      const CostmapConfig& c = {});

}  // namespace rlnav
