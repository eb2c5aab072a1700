#include "sim/sensors/raycast.hpp"

#include <algorithm>
#include <cmath>
#include <tuple>
#include <limits>

#include "core/error.hpp"

namespace rlnav {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}

Raycaster2D::Raycaster2D(const GridMap& map, bool unknown_blocks) : map_(&map), blocked_(map.cells.size()) {
  for (std::size_t i = 0; i < map.cells.size(); ++i)
    blocked_[i] = map.cells[i] == Cell::Occupied || (unknown_blocks && map.cells[i] == Cell::Unknown);
}

double Raycaster2D::cast_walls(double x, double y, double dx, double dy, double max_range) const {
  const GridMap& m = *map_;
  const double res = m.resolution;
  // Grid coordinates in cells.
  double gx = (x - m.origin_x) / res, gy = (y - m.origin_y) / res;
  int cx = static_cast<int>(std::floor(gx)), cy = static_cast<int>(std::floor(gy));
  const double tmax_cells = max_range / res;
  double t = 0;  // in cells along the unit direction
  // Outside the map: advance to where the ray enters it (or give up).
  if (!m.in_bounds(cx, cy)) {
    double t0 = 0, t1 = tmax_cells;
    for (auto [p, d, hi] : {std::tuple{gx, dx, double(m.width)}, std::tuple{gy, dy, double(m.height)}}) {
      if (d == 0) {
        if (p < 0 || p >= hi) return kInf;
        continue;
      }
      double a = (0 - p) / d, b = (hi - p) / d;
      if (a > b) std::swap(a, b);
      t0 = std::max(t0, a);
      t1 = std::min(t1, b);
    }
    if (t0 > t1) return kInf;
    t = t0;
    gx += t * dx;
    gy += t * dy;
    cx = std::clamp(static_cast<int>(std::floor(gx + dx * 1e-12)), 0, m.width - 1);
    cy = std::clamp(static_cast<int>(std::floor(gy + dy * 1e-12)), 0, m.height - 1);
  }
  const int sx = dx > 0 ? 1 : -1, sy = dy > 0 ? 1 : -1;
  const double ddx = dx != 0 ? std::abs(1.0 / dx) : kInf, ddy = dy != 0 ? std::abs(1.0 / dy) : kInf;
  double nx = dx != 0 ? t + ((dx > 0 ? (cx + 1 - gx) : (gx - cx)) * ddx) : kInf;
  double ny = dy != 0 ? t + ((dy > 0 ? (cy + 1 - gy) : (gy - cy)) * ddy) : kInf;
  while (true) {
    if (blocked_[static_cast<std::size_t>(cy) * m.width + cx]) return t * res;
    if (nx < ny) {
      t = nx;
      nx += ddx;
      cx += sx;
    } else {
      t = ny;
      ny += ddy;
      cy += sy;
    }
    if (t > tmax_cells || !m.in_bounds(cx, cy)) return kInf;
  }
}

double Raycaster2D::cast(double x, double y, double angle, double max_range, const std::vector<Circle>& circles) const {
  RLNAV_CHECK(std::isfinite(x) && std::isfinite(y) && std::isfinite(angle) && max_range > 0);
  const double dx = std::cos(angle), dy = std::sin(angle);
  double best = cast_walls(x, y, dx, dy, max_range);
  for (const Circle& c : circles) {
    const double ox = x - c.x, oy = y - c.y;
    const double b = ox * dx + oy * dy, cc = ox * ox + oy * oy - c.r * c.r;
    if (cc <= 0) return 0.0;  // inside
    const double disc = b * b - cc;
    if (disc < 0 || b > 0) continue;
    const double t = -b - std::sqrt(disc);
    if (t < best) best = t;
  }
  return best <= max_range ? best : kInf;
}

}  // namespace rlnav
