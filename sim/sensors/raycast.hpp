#pragma once
// Horizontal rays against the world's static geometry and moving obstacles: an exact grid
// traversal (Amanatides & Woo 1987) of the blocked cells, the very cells the physics tier
// extrudes into walls, plus analytic ray-circle hits for the cylindrical obstacles. The sensors'
// fast path; tests prove it equals Bullet's ray casts against the same world.
#include <vector>

#include "sim/physics/obstacle_path.hpp"
#include "sim/world/grid_map.hpp"

namespace rlnav {

struct Circle {
  double x = 0, y = 0, r = 0;
};

class Raycaster2D {
 public:
  explicit Raycaster2D(const GridMap& map, bool unknown_blocks = true);
  // Distance from (x, y) along heading `angle` to the first wall or circle, or +inf when nothing
  // lies within max_range. 0 when the origin is inside a wall or circle.
  double cast(double x, double y, double angle, double max_range, const std::vector<Circle>& circles) const;
  double cast_walls(double x, double y, double dx, double dy, double max_range) const;

 private:
  const GridMap* map_;
  std::vector<unsigned char> blocked_;
};

}  // namespace rlnav
