#pragma once
// Distances on a grid map for continuous robots (docs/environments.md#routes): the map inflated
// by a footprint, each cell's clearance, and the geodesic field to a goal with its route.
#include <vector>

#include "sim/world/grid_map.hpp"

namespace rlnav {

// The map as the planner sees it: cells whose centre lies within `inflate_m` of a blocked cell
// are blocked too (a costmap's inflation by the robot's radius), so routes keep the robot off
// the walls. Where inflation would close the start or goal, the raw map is used.
GridMap inflate(const GridMap& map, double inflate_m);
// Distance (m) from each cell centre to the nearest blocked or unknown cell's edge, capped at cap_m.
std::vector<double> clearance_field(const GridMap& map, double cap_m);

// Geodesic distance to a goal cell in metres, continuous in the position: the least of
// (cell distance + straight line to that cell's centre) over the 3x3 cells around a point.
class GeodesicField {
 public:
  GeodesicField() = default;
  GeodesicField(const GridMap& plan, CellXY goal);
  double at(double x, double y) const;  // +inf where unreachable
  // The point `ahead_m` further along the route from (x, y): down the field cell by cell.
  void lookahead(double x, double y, double ahead_m, double& px, double& py) const;
  // The route from `start` to the goal as cell centres (start first); empty when unreachable.
  std::vector<CellXY> route(CellXY start) const;
  double cells_at(CellXY c) const { return dist_[static_cast<std::size_t>(map_->index(c))]; }
  const GridMap& map() const { return *map_; }
  CellXY goal() const { return goal_; }

 private:
  const GridMap* map_ = nullptr;
  CellXY goal_;
  std::vector<double> dist_;  // cells
};

}  // namespace rlnav
