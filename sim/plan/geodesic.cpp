#include "sim/plan/geodesic.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.hpp"
#include "sim/plan/astar.hpp"
#include "sim/world/moves.hpp"

namespace rlnav {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

// Distance from (px, py) to the axis-aligned square of cell (cx, cy).
double to_cell(const GridMap& m, double px, double py, int cx, int cy) {
  double dx, dy;
  m.offset_to_cell(px, py, cx, cy, dx, dy);
  return std::hypot(dx, dy);
}
}  // namespace

std::vector<double> clearance_field(const GridMap& m, double cap_m) {
  RLNAV_CHECK(cap_m > 0);
  const int k = static_cast<int>(std::ceil(cap_m / m.resolution)) + 1;
  std::vector<double> out(m.cells.size(), 0.0);
  // Blocked cells counted over rectangles (a summed-area table): a window inside the map with none
  // is skipped, its answer the cap, as the scan would find.
  const std::size_t W = static_cast<std::size_t>(m.width) + 1;
  std::vector<int> sat(W * (static_cast<std::size_t>(m.height) + 1), 0);
  for (int y = 0; y < m.height; ++y)
    for (int x = 0; x < m.width; ++x)
      sat[(y + 1) * W + x + 1] = sat[y * W + x + 1] + sat[(y + 1) * W + x] - sat[y * W + x] + (m.free(x, y) ? 0 : 1);
  for (int y = 0; y < m.height; ++y)
    for (int x = 0; x < m.width; ++x) {
      if (!m.free(x, y)) continue;
      if (x - k >= 0 && y - k >= 0 && x + k < m.width && y + k < m.height) {
        const std::size_t x0 = x - k, y0 = y - k, x1 = x + k + 1, y1 = y + k + 1;
        if (sat[y1 * W + x1] - sat[y0 * W + x1] - sat[y1 * W + x0] + sat[y0 * W + x0] == 0) {
          out[static_cast<std::size_t>(m.index({x, y}))] = cap_m;
          continue;
        }
      }
      const double cx = m.center_x(x), cy = m.center_y(y);
      double best = cap_m;
      for (int dy = -k; dy <= k; ++dy)
        for (int dx = -k; dx <= k; ++dx)
          if (!m.free(x + dx, y + dy)) best = std::min(best, to_cell(m, cx, cy, x + dx, y + dy));
      out[static_cast<std::size_t>(m.index({x, y}))] = best;
    }
  return out;
}

GridMap inflate(const GridMap& map, double inflate_m) {
  GridMap out = map;
  if (inflate_m <= 0) return out;
  const std::vector<double> c = clearance_field(map, inflate_m + map.resolution);
  for (std::size_t i = 0; i < c.size(); ++i)
    if (map.cells[i] == Cell::Free && c[i] < inflate_m) out.cells[i] = Cell::Occupied;
  return out;
}

GeodesicField::GeodesicField(const GridMap& plan, CellXY goal) : map_(&plan), goal_(goal) {
  RLNAV_CHECK(plan.free(goal));
  dist_ = distance_field(plan, goal);
}

double GeodesicField::at(double x, double y) const {
  const GridMap& m = *map_;
  const CellXY c = m.cell_at(x, y);
  double best = kInf;
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx) {
      const CellXY n{c.x + dx, c.y + dy};
      if (!m.in_bounds(n)) continue;
      const double d = dist_[static_cast<std::size_t>(m.index(n))];
      if (!std::isfinite(d)) continue;
      best = std::min(best, d * m.resolution + std::hypot(x - m.center_x(n.x), y - m.center_y(n.y)));
    }
  return best;
}

static bool downhill(const GridMap& m, const std::vector<double>& dist, CellXY& c) {
  double best = dist[static_cast<std::size_t>(m.index(c))];
  int pick = -1;
  for (int k = 0; k < kNumMoves; ++k)
    if (move_legal(m, c, k)) {
      const double d = dist[static_cast<std::size_t>(m.index({c.x + kMoveDx[k], c.y + kMoveDy[k]}))];
      if (d < best) best = d, pick = k;
    }
  if (pick < 0) return false;
  c = {c.x + kMoveDx[pick], c.y + kMoveDy[pick]};
  return true;
}

void GeodesicField::lookahead(double x, double y, double ahead_m, double& px, double& py) const {
  const GridMap& m = *map_;
  CellXY c = m.cell_at(x, y);
  // Off the planning map (inside the inflation): start from the best neighbour.
  if (!m.in_bounds(c) || !std::isfinite(dist_[static_cast<std::size_t>(m.index(c))])) {
    double best = kInf;
    CellXY pick = c;
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const CellXY n{c.x + dx, c.y + dy};
        if (!m.in_bounds(n)) continue;
        const double d = dist_[static_cast<std::size_t>(m.index(n))];
        if (d < best) best = d, pick = n;
      }
    if (!std::isfinite(best)) {
      px = m.center_x(goal_.x), py = m.center_y(goal_.y);
      return;
    }
    c = pick;
  }
  const int steps = std::max(1, static_cast<int>(std::lround(ahead_m / m.resolution)));
  for (int i = 0; i < steps && !(c == goal_); ++i)
    if (!downhill(m, dist_, c)) break;
  px = m.center_x(c.x);
  py = m.center_y(c.y);
}

std::vector<CellXY> GeodesicField::route(CellXY start) const {
  std::vector<CellXY> r;
  const GridMap& m = *map_;
  if (!m.in_bounds(start) || !std::isfinite(dist_[static_cast<std::size_t>(m.index(start))])) return r;
  r.push_back(start);
  CellXY c = start;
  while (!(c == goal_)) {
    if (!downhill(m, dist_, c)) break;
    r.push_back(c);
  }
  return r;
}

}  // namespace rlnav
