#include "sim/env/feasibility.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/text.hpp"
#include "sim/plan/geodesic.hpp"
#include "sim/robot/footprint.hpp"

namespace rlnav {

namespace {

std::string metres(double v) { return csv_number(v, "%.3f") + " m"; }

// The map with each cell split into s x s, so that cell centres sample positions every 1/s cell.
GridMap split(const GridMap& m, int s) {
  GridMap out = m;
  out.width = m.width * s;
  out.height = m.height * s;
  out.resolution = m.resolution / s;
  out.cells.assign(static_cast<std::size_t>(out.width) * static_cast<std::size_t>(out.height), Cell::Free);
  for (int y = 0; y < out.height; ++y)
    for (int x = 0; x < out.width; ++x) out.cells[static_cast<std::size_t>(y) * out.width + x] = m.at(x / s, y / s);
  return out;
}

// The map its routes are tested on: each cell split 4 x 4 (2 x 2 or none on large maps), so that
// positions are sampled every quarter cell.
GridMap fine_map(const GridMap& m) {
  const double cells = static_cast<double>(m.width) * m.height;
  return split(m, cells * 16 <= 4e6 ? 4 : cells * 4 <= 4e6 ? 2 : 1);
}

// The route length (m) from the world's start to its goal for a body of half-width r on `fine`;
// inf when the goal cannot be reached. Each sample stands for positions up to half a sub-cell from
// it, so the test is never stricter than the geometry and at most a quarter cell more generous.
double route_for(const World& w, const GridMap& fine, double r) {
  const int s = static_cast<int>(std::lround(w.map.resolution / fine.resolution));
  const GridMap plan = inflate(fine, std::max(0.0, r - 0.5 * fine.resolution));
  const CellXY start{w.start.x * s + s / 2, w.start.y * s + s / 2}, goal{w.goal.x * s + s / 2, w.goal.y * s + s / 2};
  // A start or goal that close to a wall is not judged (the robot may still get out): the route on the raw map.
  const GeodesicField f(plan.free(start) && plan.free(goal) ? plan : fine, goal);
  return f.cells_at(start) * fine.resolution;
}

}  // namespace

Feasibility physics_feasibility(const World& w, const RobotModel& robot, const DiffDriveLimits& limits) {
  Feasibility f;
  double x0 = 0, x1 = 0, y0 = 0, y1 = 0;
  footprint_box(robot, x0, x1, y0, y1);
  f.half_width_m = 0.5 * (y1 - y0);
  f.radius_m = footprint_radius(robot);
  const GridMap fine = fine_map(w.map);
  f.route_m = route_for(w, fine, f.half_width_m);
  f.body_passes = std::isfinite(f.route_m);
  f.circle_passes = std::isfinite(route_for(w, fine, f.radius_m));
  f.top_speed = limits.v_max;
  if (robot.wheels) f.top_speed = std::min(f.top_speed, limits.wheel_speed_max * robot.wheels->radius);
  f.time_limit_s = w.time_limit();
  f.time_needed_s = f.route_m / f.top_speed;
  if (!f.body_passes) {
    f.impossible.push_back("the robot's body (" + metres(2 * f.half_width_m) +
                           " wide) cannot pass from the start to the goal: a passage on every route is narrower");
    return f;
  }
  if (!f.circle_passes)
    f.warnings.push_back("the footprint circle (radius " + metres(f.radius_m) +
                         ") does not pass a passage on every route: the a priori filter, which keeps that circle off the walls, will not let the robot through");
  char b[256];
  // The route is 8-connected, up to 1/cos(22.5 deg) = 1.0824 times a straight line: refuse only
  // when even that much shorter a route cannot be driven in time.
  if (f.time_needed_s / 1.0824 > f.time_limit_s) {
    std::snprintf(b, sizeof b, "the route (%.2f m) takes %.1f s at the top speed of %.3f m/s, more than the time limit of %.1f s (set time_limit_s)",
                  f.route_m, f.time_needed_s, f.top_speed, f.time_limit_s);
    f.impossible.push_back(b);
  } else if (f.time_needed_s > kTightTimeFraction * f.time_limit_s) {
    std::snprintf(b, sizeof b, "the route (%.2f m) takes %.1f s at the top speed of %.3f m/s, %.0f %% of the time limit of %.1f s: little room to turn or slow down",
                  f.route_m, f.time_needed_s, f.top_speed, 100 * f.time_needed_s / f.time_limit_s, f.time_limit_s);
    f.warnings.push_back(b);
  }
  return f;
}

}  // namespace rlnav
