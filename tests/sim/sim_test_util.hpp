#pragma once
// Shared by the physics, sensor and fusion tests: rooms as ASCII maps, our Burger, and the
// analytic ray distance inside an axis-aligned box.
#include <array>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "sim/robot/robot_model.hpp"
#include "sim/world/grid_map.hpp"
#include "test_util.hpp"

namespace rlnav::test {

inline std::string burger_urdf() { return source_dir() + "/robots/turtlebot3_burger/turtlebot3_burger.urdf"; }

inline std::shared_ptr<const RobotModel> burger() {
  static auto r = std::make_shared<const RobotModel>(load_robot(burger_urdf()));
  return r;
}

// ASCII rows (top first) of a width x height room: a one-cell wall around free cells.
inline std::string room_text(int width, int height) {
  std::string t;
  for (int y = 0; y < height; ++y) {
    std::string row(static_cast<std::size_t>(width), '.');
    if (y == 0 || y == height - 1) row.assign(static_cast<std::size_t>(width), '#');
    row.front() = row.back() = '#';
    t += row + "\n";
  }
  return t;
}

// The same room with blocks: each {x0, y0, x1, y1} (cells, y = 0 the bottom row, inclusive) walled.
inline std::string room_text(int width, int height, const std::vector<std::array<int, 4>>& blocks) {
  std::string t = room_text(width, height);
  for (const auto& b : blocks)
    for (int y = b[1]; y <= b[3]; ++y)
      for (int x = b[0]; x <= b[2]; ++x) t[static_cast<std::size_t>((height - 1 - y) * (width + 1) + x)] = '#';
  return t;
}

// 10 x 5 cells of 0.5 m: a wall at x = 5 from y = 0 to 3 (a detour over its top).
inline GridMap corridor() {
  GridMap m;
  m.width = 10;
  m.height = 5;
  m.resolution = 0.5;
  m.cells.assign(50, Cell::Free);
  for (int y = 0; y <= 3; ++y) m.cells[static_cast<std::size_t>(m.index({5, y}))] = Cell::Occupied;
  return m;
}

// Distance from (x, y) along heading a to the boundary of the square [lo, hi]^2 seen from inside.
inline double box_distance(double x, double y, double a, double lo, double hi) {
  const double c = std::cos(a), s = std::sin(a);
  double t = INFINITY;
  if (c > 1e-12) t = std::min(t, (hi - x) / c);
  if (c < -1e-12) t = std::min(t, (lo - x) / c);
  if (s > 1e-12) t = std::min(t, (hi - y) / s);
  if (s < -1e-12) t = std::min(t, (lo - y) / s);
  return t;
}

}  // namespace rlnav::test
