#include "sim/control/pure_pursuit.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"

namespace rlnav {


PlanarPose route_target(const PlanarPose& p, const std::vector<PlanarPose>& route, std::size_t& route_i, std::size_t search,
                        double lookahead_m) {
  RLNAV_CHECK(!route.empty());
  route_i = std::min(route_i, route.size() - 1);
  std::size_t best = route_i;
  double bd = 1e300;
  for (std::size_t i = route_i; i < std::min(route.size(), route_i + search); ++i) {
    const double d = std::hypot(route[i].x - p.x, route[i].y - p.y);
    if (d < bd) bd = d, best = i;
  }
  route_i = best;
  for (std::size_t i = route_i; i < route.size(); ++i)
    if (std::hypot(route[i].x - p.x, route[i].y - p.y) >= lookahead_m) return route[i];
  return route.back();
}

void pure_pursuit(const PlanarPose& p, const std::vector<PlanarPose>& route, std::size_t& route_i,
                  const DiffDriveLimits& lim, const PursuitConfig& c, double& v, double& omega) {
  const PlanarPose t = route_target(p, route, route_i, c.search, c.lookahead_m);
  const double alpha = wrap_angle(std::atan2(t.y - p.y, t.x - p.x) - p.yaw);
  const double L = std::max(0.05, std::hypot(t.x - p.x, t.y - p.y));
  v = 0, omega = 0;
  if (std::abs(alpha) > c.turn_in_place) {
    omega = std::clamp(c.turn_gain * alpha, -lim.omega_max, lim.omega_max);
  } else {
    v = lim.v_max * std::cos(alpha);
    omega = 2 * v * std::sin(alpha) / L;  // curvature 2 sin(alpha) / L
  }
}

}  // namespace rlnav
