#pragma once
// The 8 grid moves, numbered CCW by angle from +x (REP-103): 0 E, 1 NE, 2 N, 3 NW, 4 W, 5 SW, 6 S, 7 SE.
#include <array>
#include <cmath>

#include "sim/world/grid_map.hpp"

namespace rlnav {

inline constexpr int kNumMoves = 8;
inline constexpr std::array<int, kNumMoves> kMoveDx = {1, 1, 0, -1, -1, -1, 0, 1};
inline constexpr std::array<int, kNumMoves> kMoveDy = {0, 1, 1, 1, 0, -1, -1, -1};
inline constexpr double kSqrt2 = 1.4142135623730951;

inline bool is_diagonal(int move) { return (move & 1) != 0; }
inline double move_length(int move) { return is_diagonal(move) ? kSqrt2 : 1.0; }

// A move is legal when the target is free and, for a diagonal, both orthogonal neighbours are
// free too (no corner cutting).
inline bool move_legal(const GridMap& m, CellXY c, int move) {
  const int dx = kMoveDx[move], dy = kMoveDy[move];
  if (!m.free(c.x + dx, c.y + dy)) return false;
  if (dx != 0 && dy != 0) return m.free(c.x + dx, c.y) && m.free(c.x, c.y + dy);
  return true;
}

// The move nearest in angle to the direction (ax, ay); exact ties go to the lower-numbered move
// counter-clockwise, (0, 0) maps to move 0.
inline int move_from_direction(double ax, double ay) {
  const double a = std::atan2(ay, ax);  // (-pi, pi]
  int k = static_cast<int>(std::floor(a / (M_PI / 4.0) + 0.5));
  return ((k % kNumMoves) + kNumMoves) % kNumMoves;
}

}  // namespace rlnav
