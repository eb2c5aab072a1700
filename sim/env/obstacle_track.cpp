#include "sim/env/obstacle_track.hpp"

#include <cmath>
#include <numeric>

#include "core/error.hpp"

namespace rlnav {

namespace {
constexpr long long kMaxPhases = 1000000;
}

ObstacleSchedule::ObstacleSchedule(const std::vector<DynamicObstacleSpec>& obstacles) {
  std::vector<long long> p(obstacles.size()), q(obstacles.size());
  std::vector<long long> trans(obstacles.size()), per(obstacles.size());
  long long transient = 0, period = 1;
  for (std::size_t i = 0; i < obstacles.size(); ++i) {
    const auto& o = obstacles[i];
    std::vector<CellXY> path;
    for (std::size_t k = 0; k < o.waypoints.size(); ++k) {
      if (k == 0) {
        path.push_back(o.waypoints[0]);
        continue;
      }
      auto seg = line_cells(o.waypoints[k - 1], o.waypoints[k]);
      path.insert(path.end(), seg.begin() + 1, seg.end());
    }
    const bool cyclic = o.loop && o.waypoints.size() > 1;
    if (cyclic) {
      auto seg = line_cells(o.waypoints.back(), o.waypoints.front());
      if (seg.size() > 2) path.insert(path.end(), seg.begin() + 1, seg.end() - 1);
    }
    const long long L = static_cast<long long>(path.size());
    q[i] = 1000;
    p[i] = std::max(1LL, std::llround(o.speed_ratio * 1000.0));
    const long long g = std::gcd(p[i], q[i]);
    p[i] /= g;
    q[i] /= g;
    if (L == 1) {
      trans[i] = 0;
      per[i] = 1;
    } else if (cyclic) {
      trans[i] = 0;
      per[i] = L * q[i] / std::gcd(p[i], L * q[i]);
    } else {
      trans[i] = ((L - 1) * q[i] + p[i] - 1) / p[i];  // steps until it rests on the last cell
      per[i] = 1;
    }
    transient = std::max(transient, trans[i]);
    period = std::lcm(period, per[i]);
    if (period + transient > kMaxPhases)
      throw InputError("dynamic_obstacles: their combined motion repeats only after more than " +
                       std::to_string(kMaxPhases) + " steps; use simpler speed ratios");
    paths_.push_back(std::move(path));
  }
  transient_ = static_cast<int>(transient);
  period_ = static_cast<int>(period);
  const int n = num_phases();
  table_.resize(static_cast<std::size_t>(n) * paths_.size());
  for (int t = 0; t < n; ++t)
    for (std::size_t i = 0; i < paths_.size(); ++i) {
      const long long L = static_cast<long long>(paths_[i].size());
      const long long s = t * p[i] / q[i];  // whole cells travelled
      const bool cyclic = obstacles[i].loop && obstacles[i].waypoints.size() > 1;
      const long long idx = cyclic ? s % L : std::min(s, L - 1);
      table_[static_cast<std::size_t>(t) * paths_.size() + i] = paths_[i][static_cast<std::size_t>(idx)];
    }
}

int ObstacleSchedule::phase(long long t) const {
  RLNAV_CHECK(t >= 0);
  if (t < transient_) return static_cast<int>(t);
  return static_cast<int>(transient_ + (t - transient_) % period_);
}

}  // namespace rlnav
