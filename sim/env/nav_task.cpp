#include "sim/env/nav_task.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "core/error.hpp"
#include "sim/plan/astar.hpp"
#include "sim/world/moves.hpp"

namespace rlnav {

StartSampler::StartSampler(const World& world, const GridMap& plan, const std::vector<double>& clearance, StartConfig c)
    : world_(&world), plan_(&plan), c_(c) {
  for (int i = 0; i < static_cast<int>(world.map.cells.size()); ++i)
    if (plan.cells[static_cast<std::size_t>(i)] == Cell::Free && clearance[static_cast<std::size_t>(i)] >= c.clearance_m)
      candidates_.push_back(i);
  if (c.random && candidates_.size() < 2)
    throw InputError(world.file + ": env.starts random: fewer than two free cells with " + std::to_string(c.clearance_m) +
                     " m clearance");
}

void StartSampler::sample(Rng& rng, const std::vector<Disc>& obstacles, double keep_off, PlanarPose& start,
                          CellXY& goal) const {
  RLNAV_CHECK(world_ != nullptr && candidates_.size() >= 2);
  const GridMap& m = world_->map;
  for (int attempt = 0; attempt < 1000; ++attempt) {
    const CellXY s = m.cell_of(candidates_[rng.below(candidates_.size())]);
    const double sx = m.center_x(s.x), sy = m.center_y(s.y);
    bool clear = true;
    for (const Disc& o : obstacles) clear &= std::hypot(o.x - sx, o.y - sy) > o.radius + keep_off;
    if (!clear) continue;
    const std::vector<double> from = distance_field(*plan_, s);
    std::vector<int> goals;
    for (int c : candidates_)
      if (std::isfinite(from[static_cast<std::size_t>(c)]) && from[static_cast<std::size_t>(c)] * m.resolution >= c_.min_geodesic_m)
        goals.push_back(c);
    if (goals.empty()) continue;
    goal = m.cell_of(goals[rng.below(goals.size())]);
    start = {sx, sy, rng.uniform(-std::numbers::pi, std::numbers::pi)};
    return;
  }
  throw InputError(world_->file + ": no random start/goal pair " + std::to_string(c_.min_geodesic_m) +
                   " m apart in 1000 draws (lower env.starts.min_geodesic_m)");
}

RewardTerms NavTask::reward(const GeodesicField& f, const PlanarPose& from, const PlanarPose& to, Outcome outcome,
                            double dt, double nearest_m, double route_dir, double reference_m) const {
  RewardTerms t;
  const double d0 = f.at(from.x, from.y), d1 = f.at(to.x, to.y);
  const bool both = std::isfinite(d0) && std::isfinite(d1);
  if (both) t.progress = c_.progress * (d0 - d1);
  if (outcome == Outcome::Goal) t.goal = c_.goal;
  if (is_collision(outcome)) t.collision = c_.collision;
  t.time = c_.time * dt;
  if (c_.proximity != 0 && nearest_m < c_.proximity_m)
    t.proximity = c_.proximity * (1.0 - std::max(0.0, nearest_m) / c_.proximity_m) * dt;
  if (c_.heading != 0) t.heading = c_.heading * std::cos(std::remainder(to.yaw - route_dir, 2 * M_PI)) * dt;
  // Terminal states keep their potential, as on the grid tier.
  if (c_.shaping && both)
    t.shaping = c_.shaping_gamma * c_.shaping_scale * (reference_m - d1) - c_.shaping_scale * (reference_m - d0);
  return t;
}

}  // namespace rlnav
