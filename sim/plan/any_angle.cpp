#include "sim/plan/any_angle.hpp"

#include <cmath>
#include <limits>
#include <queue>

#include "core/error.hpp"

namespace rlnav {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
// Positions are in cells, of maps at most 16,384 cells a side: 1e-9 of a cell is far below any
// geometry and far above the rounding of a crossing's parameter.
constexpr double kEps = 1e-9;

bool integral(double v) { return std::abs(v - std::round(v)) < kEps; }
}  // namespace

AnyAngle::AnyAngle(const GridMap& map) : map_(&map) {
  for (int j = 1; j < map.height; ++j)
    for (int i = 1; i < map.width; ++i) {
      // The four cells around grid point (i, j): lower-left, lower-right, upper-left, upper-right.
      const bool b[4] = {blocked(i - 1, j - 1), blocked(i, j - 1), blocked(i - 1, j), blocked(i, j)};
      if (b[0] + b[1] + b[2] + b[3] != 1) continue;
      const int q = b[0] ? 0 : b[1] ? 1 : b[2] ? 2 : 3;
      cx_.push_back(i);
      cy_.push_back(j);
      sx_.push_back(q % 2 ? 1 : -1);
      sy_.push_back(q / 2 ? 1 : -1);
    }
}

bool AnyAngle::visible(double px, double py, double qx, double qy) const {
  RLNAV_CHECK(map_ != nullptr);
  const double dx = qx - px, dy = qy - py;
  const bool vertical = std::abs(dx) < kEps, horizontal = std::abs(dy) < kEps;
  // The piece of the segment between parameters a and b lies in one cell, or on one grid line.
  auto piece_free = [&](double a, double b) {
    const double t = 0.5 * (a + b), mx = px + t * dx, my = py + t * dy;
    if (vertical && integral(mx)) {
      const int x = static_cast<int>(std::lround(mx)), y = static_cast<int>(std::floor(my));
      return !blocked(x - 1, y) || !blocked(x, y);
    }
    if (horizontal && integral(my)) {
      const int x = static_cast<int>(std::floor(mx)), y = static_cast<int>(std::lround(my));
      return !blocked(x, y - 1) || !blocked(x, y);
    }
    return !blocked(static_cast<int>(std::floor(mx)), static_cast<int>(std::floor(my)));
  };
  // The next grid line crossed strictly inside the segment, per axis.
  const int stepx = dx > 0 ? 1 : -1, stepy = dy > 0 ? 1 : -1;
  double kx = vertical ? 0 : (dx > 0 ? std::floor(px + kEps) + 1 : std::ceil(px - kEps) - 1);
  double ky = horizontal ? 0 : (dy > 0 ? std::floor(py + kEps) + 1 : std::ceil(py - kEps) - 1);
  auto tx_of = [&] { return vertical ? kInf : (kx - px) / dx; };
  auto ty_of = [&] { return horizontal ? kInf : (ky - py) / dy; };
  double prev = 0;
  for (;;) {
    const double tx = tx_of(), ty = ty_of();
    const double t = std::min(tx, ty);
    if (t >= 1 - kEps / std::max(1.0, std::hypot(dx, dy))) break;
    if (!piece_free(prev, t)) return false;
    // Through a grid point: the two cells beside the segment there must not both be blocked.
    const bool both = std::abs(tx - ty) * std::max(std::abs(dx), std::abs(dy)) < kEps;
    if (both) {
      const int gx = static_cast<int>(kx), gy = static_cast<int>(ky);
      const bool rising = (dx > 0) == (dy > 0);
      if (rising ? blocked(gx - 1, gy) && blocked(gx, gy - 1) : blocked(gx - 1, gy - 1) && blocked(gx, gy)) return false;
    }
    // Along a grid line: one side must stay free through the point, else it slips between two.
    if (vertical && !both && integral(px)) {
      const int x = static_cast<int>(std::lround(px)), y = static_cast<int>(ky);
      if ((blocked(x - 1, y - 1) || blocked(x - 1, y)) && (blocked(x, y - 1) || blocked(x, y))) return false;
    }
    if (horizontal && !both && integral(py)) {
      const int x = static_cast<int>(kx), y = static_cast<int>(std::lround(py));
      if ((blocked(x - 1, y - 1) || blocked(x, y - 1)) && (blocked(x - 1, y) || blocked(x, y))) return false;
    }
    if (both || tx < ty) kx += stepx;
    if (both || ty < tx) ky += stepy;
    prev = t;
  }
  return piece_free(prev, 1);
}

double AnyAngle::cell_length(double px, double py, double qx, double qy) const {
  RLNAV_CHECK(map_ != nullptr);
  auto inside = [&](double x, double y) {
    // A point on a cell's edge or corner is free if any cell touching it is.
    const int x0 = static_cast<int>(std::floor(x - kEps)), x1 = static_cast<int>(std::floor(x + kEps));
    const int y0 = static_cast<int>(std::floor(y - kEps)), y1 = static_cast<int>(std::floor(y + kEps));
    return !blocked(x0, y0) || !blocked(x1, y0) || !blocked(x0, y1) || !blocked(x1, y1);
  };
  if (!inside(px, py) || !inside(qx, qy)) return kInf;
  if (visible(px, py, qx, qy)) return std::hypot(qx - px, qy - py);
  // Nodes: the corners, then the start and the goal.
  const std::size_t n = cx_.size(), s = n, g = n + 1;
  auto X = [&](std::size_t k) { return k < n ? cx_[k] : k == s ? px : qx; };
  auto Y = [&](std::size_t k) { return k < n ? cy_[k] : k == s ? py : qy; };
  std::vector<double> dist(n + 2, kInf);
  std::vector<char> closed(n + 2, 0);
  using Item = std::pair<double, std::size_t>;  // (f, node)
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  dist[s] = 0;
  open.push({std::hypot(qx - px, qy - py), s});
  while (!open.empty()) {
    const auto [f, u] = open.top();
    open.pop();
    if (closed[u]) continue;
    if (u == g) return dist[g];
    closed[u] = 1;
    const double ux = X(u), uy = Y(u);
    for (std::size_t v = 0; v < n + 2; ++v) {
      if (closed[v] || v == s) continue;
      const double vx = X(v), vy = Y(v);
      // A shortest path leaves a corner along a line that does not enter its blocked cell.
      if (u < n && (vx - ux) * (vy - uy) * sx_[u] * sy_[u] > 0) continue;
      const double d = dist[u] + std::hypot(vx - ux, vy - uy);
      if (d >= dist[v] || d + std::hypot(qx - vx, qy - vy) >= dist[g]) continue;
      if (!visible(ux, uy, vx, vy)) continue;
      dist[v] = d;
      open.push({d + std::hypot(qx - vx, qy - vy), v});
    }
  }
  return kInf;
}

double AnyAngle::shortest_m(double x0, double y0, double x1, double y1) const {
  RLNAV_CHECK(map_ != nullptr);
  const GridMap& m = *map_;
  const double r = m.resolution;
  return r * cell_length((x0 - m.origin_x) / r, (y0 - m.origin_y) / r, (x1 - m.origin_x) / r, (y1 - m.origin_y) / r);
}

}  // namespace rlnav
