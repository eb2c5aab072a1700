#include "sim/gen/difficulty.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "core/error.hpp"
#include "sim/plan/any_angle.hpp"

namespace rlnav {

double free_ray_m(const Raycaster2D& rays, const GridMap& m, double x, double y, double angle) {
  const double dx = std::cos(angle), dy = std::sin(angle);
  const double hit = rays.cast_walls(x, y, dx, dy, std::hypot(m.width, m.height) * m.resolution);
  if (std::isfinite(hit)) return hit;
  // Off the map, whose edge counts as a wall: where the ray leaves it.
  double t = std::numeric_limits<double>::infinity();
  if (dx != 0) t = std::min(t, ((dx > 0 ? m.width * m.resolution : 0.0) + m.origin_x - x) / dx);
  if (dy != 0) t = std::min(t, ((dy > 0 ? m.height * m.resolution : 0.0) + m.origin_y - y) / dy);
  return t;
}

namespace {
// Distance from a cell's centre to the nearest blocked cell's edge: rings outwards until no
// nearer cell can be left (a cell r rings out is at least r - 1/2 cells away).
double nearest_blocked_m(const GridMap& m, CellXY c) {
  const double x = m.center_x(c.x), y = m.center_y(c.y);
  double best = std::numeric_limits<double>::infinity();
  const int far = std::max(m.width, m.height) + 1;
  for (int r = 1; r <= far && (r - 0.5) * m.resolution < best; ++r)
    for (int dy = -r; dy <= r; ++dy)
      for (int dx = -r; dx <= r; dx += (std::abs(dy) == r ? 1 : 2 * r)) {
        if (m.free(c.x + dx, c.y + dy)) continue;
        double ox, oy;
        m.offset_to_cell(x, y, c.x + dx, c.y + dy, ox, oy);
        best = std::min(best, std::hypot(ox, oy));
      }
  return best;
}
}  // namespace

Difficulty difficulty(const GridMap& m, const std::vector<CellXY>& route) {
  RLNAV_CHECK(!route.empty());
  constexpr double kPi = std::numbers::pi;
  const Raycaster2D rays(m);
  Difficulty d;
  for (const CellXY c : route) {
    RLNAV_CHECK(m.free(c));
    const double x = m.center_x(c.x), y = m.center_y(c.y);
    d.closest_wall_m += nearest_blocked_m(m, c);
    double ray[kVisibilityRays], sum = 0;
    for (int k = 0; k < kVisibilityRays; ++k) sum += ray[k] = free_ray_m(rays, m, x, y, 2 * kPi * k / kVisibilityRays);
    d.visibility_m += sum / kVisibilityRays;
    int alternations = 0;
    for (int k = 0; k < kVisibilityRays; ++k)
      alternations += (ray[k] >= kDispersionRadiusM) != (ray[(k + 1) % kVisibilityRays] >= kDispersionRadiusM);
    d.dispersion += alternations;
    double narrowest = std::numeric_limits<double>::infinity();
    for (int k = 0; k < kVisibilityRays / 2; ++k) narrowest = std::min(narrowest, ray[k] + ray[k + kVisibilityRays / 2]);
    d.characteristic_dimension_m += narrowest;
  }
  const double n = static_cast<double>(route.size());
  d.closest_wall_m /= n;
  d.visibility_m /= n;
  d.dispersion /= n;
  d.characteristic_dimension_m /= n;
  const CellXY s = route.front(), g = route.back();
  const double straight = std::hypot(m.center_x(g.x) - m.center_x(s.x), m.center_y(g.y) - m.center_y(s.y));
  d.shortest_path_m = AnyAngle(m).shortest_m(m.center_x(s.x), m.center_y(s.y), m.center_x(g.x), m.center_y(g.y));
  d.tortuosity = straight > 0 ? d.shortest_path_m / straight : 1.0;
  return d;
}

}  // namespace rlnav
