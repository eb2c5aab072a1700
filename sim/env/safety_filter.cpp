#include "sim/env/safety_filter.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "core/error.hpp"

namespace rlnav {

SafetyFilter::SafetyFilter(const GridMap& map, SafetyConfig c, DiffDriveLimits lim) : map_(map), c_(c), lim_(lim) {
  RLNAV_CHECK(c_.horizon_s > 0 && c_.dt > 0 && c_.radius_m > 0 && c_.margin_m >= 0 && c_.lead_s >= 0);
}

void SafetyFilter::set_points(std::vector<double> still, std::vector<double> moving) {
  RLNAV_CHECK(still.size() % 2 == 0 && moving.size() % 2 == 0);
  still_ = std::move(still);
  moving_ = std::move(moving);
  base_.valid = false;
}

void SafetyFilter::set_pending(std::vector<PendingCommand> pending) {
  for (const PendingCommand& c : pending) RLNAV_CHECK(c.duration_s >= 0 && std::isfinite(c.v) && std::isfinite(c.omega));
  pending_ = std::move(pending);
  base_.valid = false;
}

double SafetyFilter::wall_distance(double x, double y, double reach) const {
  const GridMap& m = map_;
  const int x0 = static_cast<int>(std::floor((x - reach - m.origin_x) / m.resolution));
  const int x1 = static_cast<int>(std::floor((x + reach - m.origin_x) / m.resolution));
  const int y0 = static_cast<int>(std::floor((y - reach - m.origin_y) / m.resolution));
  const int y1 = static_cast<int>(std::floor((y + reach - m.origin_y) / m.resolution));
  double best = reach * reach;
  for (int cy = y0; cy <= y1; ++cy)
    for (int cx = x0; cx <= x1; ++cx) {
      if (m.free(cx, cy)) continue;
      double dx, dy;
      m.offset_to_cell(x, y, cx, cy, dx, dy);
      best = std::min(best, dx * dx + dy * dy);
    }
  return std::sqrt(best);
}

// Distance from a point, given relative to a pose, to the footprint rectangle (0 inside).
static double to_rect(const SafetyConfig& c, double dx, double dy, double cth, double sth) {
  const double lx = cth * dx + sth * dy, ly = -sth * dx + cth * dy;
  const double ex = std::max({c.x_min - lx, 0.0, lx - c.x_max}), ey = std::max({c.y_min - ly, 0.0, ly - c.y_max});
  return std::sqrt(ex * ex + ey * ey);
}

static double nearest(const SafetyConfig& c, const std::vector<double>& v, double x, double y, double yaw) {
  double best = 1e9;
  const double ct = std::cos(yaw), st = std::sin(yaw);
  for (std::size_t k = 0; k + 1 < v.size(); k += 2) best = std::min(best, to_rect(c, v[k] - x, v[k + 1] - y, ct, st));
  return best;
}

double SafetyFilter::point_distance(double x, double y, double yaw) const {
  return std::min(nearest(c_, still_, x, y, yaw), nearest(c_, moving_, x, y, yaw));
}

// One step of h seconds towards command (tv, tw) within the drive's acceleration limits (a
// unicycle at the midpoint heading): the kinematics of every predicted arc.
static void advance(const DiffDriveLimits& lim, double h, double tv, double tw, double& x, double& y, double& th, double& v,
                    double& w) {
  v = approach(v, tv, lim.a_max * h);
  w = approach(w, tw, lim.alpha_max * h);
  const double mid = th + 0.5 * w * h;
  x += v * h * std::cos(mid);
  y += v * h * std::sin(mid);
  th += w * h;
}

// The pose and velocity after driving the pending commands from (pose, v, w), in c.dt steps or less.
static void drive_pending(const SafetyConfig& c, const DiffDriveLimits& lim, const std::vector<PendingCommand>& pending,
                          PlanarPose& pose, double& v, double& w) {
  for (const PendingCommand& p : pending)
    for (double left = p.duration_s; left > 1e-12;) {
      const double h = std::min(c.dt, left);
      advance(lim, h, p.v, p.omega, pose.x, pose.y, pose.yaw, v, w);
      left -= h;
    }
}

const SafetyFilter::Base& SafetyFilter::base(const PlanarPose& asked, double v0, double w0) const {
  Base& B = base_;
  if (B.valid && B.x == asked.x && B.y == asked.y && B.yaw == asked.yaw && B.v0 == v0 && B.w0 == w0) return B;
  B.valid = true;
  B.x = asked.x, B.y = asked.y, B.yaw = asked.yaw, B.v0 = v0, B.w0 = w0;
  B.start = asked, B.sv = v0, B.sw = w0;
  drive_pending(c_, lim_, pending_, B.start, B.sv, B.sw);
  const PlanarPose& pose = B.start;
  // Already inside the margin (pushed there, or started there): an arc may not get closer than now.
  const double want = c_.radius_m + c_.margin_m;
  B.rw = std::min(want, wall_distance(pose.x, pose.y, want) - 1e-3);
  B.rp = std::max(0.0, std::min(c_.margin_m, point_distance(pose.x, pose.y, pose.yaw) - 1e-3));
  // With a lead, unmapped points start from margin + their growth over the lead, or from where they
  // are now if nearer: an arc must then move away at least as fast as they may come. (Lead 0 keeps
  // the rule the shipped results were measured with.)
  B.rm0 = c_.lead_s > 0 ? std::max(0.0, std::min(c_.margin_m + c_.obstacle_speed * c_.lead_s,
                                                 nearest(c_, moving_, pose.x, pose.y, pose.yaw) - 1e-3))
                        : B.rp;
  const double corner = std::max({std::hypot(c_.x_min, c_.y_min), std::hypot(c_.x_min, c_.y_max),
                                  std::hypot(c_.x_max, c_.y_min), std::hypot(c_.x_max, c_.y_max)});
  const double reach = lim_.v_max * c_.horizon_s + corner + 0.05;
  const double r_still = reach + B.rp, r_moving = reach + B.rm0 + c_.obstacle_speed * c_.horizon_s;
  auto keep = [&](const std::vector<double>& from, std::vector<double>& to, double r) {
    to.clear();
    for (std::size_t k = 0; k + 1 < from.size(); k += 2) {
      const double dx = from[k] - pose.x, dy = from[k + 1] - pose.y;
      if (dx * dx + dy * dy <= r * r) to.insert(to.end(), {from[k], from[k + 1]});
    }
  };
  keep(still_, B.still, r_still);
  keep(moving_, B.moving, r_moving);
  return B;
}

// Steps the arc a command drives from `pose` at velocity (v0, w0), within the drive's limits,
// calling at(i, x, y, th) at each sample until it returns false (then false). score and safe
// share it, so their decisions cannot drift apart.
template <class At>
static bool along_arc(const SafetyConfig& c, const DiffDriveLimits& lim, const PlanarPose& pose, double v0, double w0,
                      double v, double w, At at) {
  double x = pose.x, y = pose.y, th = pose.yaw, cv = v0, cw = w0;
  const int n = static_cast<int>(std::ceil(c.horizon_s / c.dt - 1e-9));
  for (int i = 1; i <= n; ++i) {
    advance(lim, c.dt, v, w, x, y, th, cv, cw);
    if (!at(i, x, y, th)) return false;
  }
  return true;
}

double SafetyFilter::score(const PlanarPose& pose, double v0, double w0, double v, double w, bool stop_early) const {
  const Base& B = base(pose, v0, w0);
  double worst = 1e9;
  along_arc(c_, lim_, B.start, B.sv, B.sw, v, w, [&](int i, double x, double y, double th) {
    if (B.rw > 0) worst = std::min(worst, wall_distance(x, y, B.rw + 0.01) - B.rw);
    const double ct = std::cos(th), st = std::sin(th), rm = B.rm0 + c_.obstacle_speed * i * c_.dt;
    for (std::size_t k = 0; k + 1 < B.still.size(); k += 2)
      worst = std::min(worst, to_rect(c_, B.still[k] - x, B.still[k + 1] - y, ct, st) - B.rp);
    for (std::size_t k = 0; k + 1 < B.moving.size(); k += 2)
      worst = std::min(worst, to_rect(c_, B.moving[k] - x, B.moving[k + 1] - y, ct, st) - rm);
    return !(stop_early && worst < 0);
  });
  return worst;
}

// Whether a point (dx, dy from a pose with cos/sin ct, st) is nearer the footprint than r: the
// same answer as to_rect(...) < r, without the square root for points plainly farther.
static bool nearer(const SafetyConfig& c, double dx, double dy, double ct, double st, double r) {
  const double lx = ct * dx + st * dy, ly = -st * dx + ct * dy;
  const double ex = std::max({c.x_min - lx, 0.0, lx - c.x_max}), ey = std::max({c.y_min - ly, 0.0, ly - c.y_max});
  const double q = ex * ex + ey * ey, bound = r * (1 + 1e-12) + 1e-300;
  if (q >= bound * bound) return false;
  return std::sqrt(q) < r;
}

// score(..., stop_early) >= 0, the decision alone (the filter asks it for up to 289 candidates a step).
bool SafetyFilter::safe(const PlanarPose& pose, double v0, double w0, double v, double w) const {
  const Base& B = base(pose, v0, w0);
  return along_arc(c_, lim_, B.start, B.sv, B.sw, v, w, [&](int i, double x, double y, double th) {
    if (B.rw > 0 && wall_distance(x, y, B.rw + 0.01) - B.rw < 0) return false;
    const double ct = std::cos(th), st = std::sin(th), rm = B.rm0 + c_.obstacle_speed * i * c_.dt;
    for (std::size_t k = 0; k + 1 < B.still.size(); k += 2)
      if (nearer(c_, B.still[k] - x, B.still[k + 1] - y, ct, st, B.rp)) return false;
    for (std::size_t k = 0; k + 1 < B.moving.size(); k += 2)
      if (nearer(c_, B.moving[k] - x, B.moving[k + 1] - y, ct, st, rm)) return false;
    return true;
  });
}

void box_to_command(const std::vector<float>& a, bool reverse, const DiffDriveLimits& L, double& v, double& omega) {
  const double a0 = std::clamp(static_cast<double>(a[0]), -1.0, 1.0), a1 = std::clamp(static_cast<double>(a[1]), -1.0, 1.0);
  v = reverse ? L.v_max * a0 : L.v_max * (a0 + 1) / 2;
  omega = L.omega_max * a1;
}

std::vector<float> command_to_box(double v, double omega, bool reverse, const DiffDriveLimits& L) {
  const double a0 = reverse ? v / L.v_max : 2 * v / L.v_max - 1;
  return {static_cast<float>(std::clamp(a0, -1.0, 1.0)), static_cast<float>(std::clamp(omega / L.omega_max, -1.0, 1.0))};
}

namespace {
// The lattice over the action box: 9 speeds x 17 turn rates, k = speed * 17 + turn.
constexpr int kLattice = 9 * 17;
constexpr int kLatticeReverse = 17 * 17;  // with reverse: speeds -v_max .. v_max in v_max / 8
std::vector<float> lattice_action(int k) {
  return {-1.0f + 0.25f * static_cast<float>(k / 17), -1.0f + 0.125f * static_cast<float>(k % 17)};
}
}  // namespace

void SafetyFilter::nearest_safe(const PlanarPose& pose, const DiffDrive& drive, const LatticeOptions& o, double& v,
                                double& omega) const {
  // Like the grid's nearest legal move, the robot is steered past a wall rather than stopped in
  // front of it (where a policy that keeps pushing would stand for good). With reverse the lattice
  // also holds the 8 reverse speeds the Burger can drive though the action box has none: a
  // forward-only robot cannot back out of the moving obstacle's way in time (it must first turn).
  const DiffDriveLimits& L = lim_;
  const bool rev = o.reverse;
  const int n = rev ? kLatticeReverse : kLattice;
  const auto candidate = [&](int k, double& cv, double& cw) {
    if (rev) {
      cv = L.v_max * (-1.0 + 0.125 * (k / 17));
      cw = L.omega_max * (-1.0 + 0.125 * (k % 17));
    } else {
      box_to_command(lattice_action(k), o.reverse_box, L, cv, cw);
    }
    drive.limit(cv, cw);
  };
  const std::vector<float> p = command_to_box(v, omega, o.reverse_box, L);
  std::array<std::pair<float, int>, kLatticeReverse> order;
  for (int k = 0; k < n; ++k) {
    float d;
    if (rev) {
      double cv, cw;
      candidate(k, cv, cw);
      const double dv = (cv - v) / L.v_max, dw = (cw - omega) / L.omega_max;
      d = static_cast<float>(16 * dv * dv + dw * dw);  // 4 x (2 dv)^2: the action box's scale
    } else {
      const std::vector<float> c = lattice_action(k);
      d = 4 * (c[0] - p[0]) * (c[0] - p[0]) + (c[1] - p[1]) * (c[1] - p[1]);
    }
    order[static_cast<std::size_t>(k)] = {d, k};
  }
  std::sort(order.begin(), order.begin() + n);
  for (int j = 0; j < n; ++j) {
    double cv, cw;
    candidate(order[static_cast<std::size_t>(j)].second, cv, cw);
    if (safe(pose, drive.v(), drive.omega(), cv, cw)) {
      v = cv, omega = cw;
      return;
    }
  }
  // Nothing safe (the moving obstacle closing in): the command that keeps the most room.
  double best = -1e18, bv = 0, bw = 0;
  for (int k = 0; k < n; ++k) {
    double cv, cw;
    candidate(k, cv, cw);
    const double sc = score(pose, drive.v(), drive.omega(), cv, cw);
    if (sc > best) best = sc, bv = cv, bw = cw;
  }
  v = bv;
  omega = bw;
}

}  // namespace rlnav
