#include "sim/plan/costmap.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

#include "core/error.hpp"
#include "sim/plan/geodesic.hpp"
#include "sim/world/moves.hpp"

namespace rlnav {

namespace {

struct Node {
  double f;
  int idx;
  bool operator<(const Node& o) const { return f != o.f ? f > o.f : idx > o.idx; }  // min-heap, deterministic
};

}  // namespace

std::vector<PlanarPose> costmap_route(const GridMap& map, double half_width_m, double sx, double sy, double gx, double gy,
                                      const CostmapConfig& c) {
  RLNAV_CHECK(c.split >= 1 && c.weight >= 0 && c.decay_m > 0 && c.cap_m > 0);
  const double cells = static_cast<double>(map.width) * map.height;
  int s = c.split;
  while (s > 1 && cells * s * s > 4e6) --s;  // at most 4 million fine cells
  GridMap f = map;
  f.width = map.width * s;
  f.height = map.height * s;
  f.resolution = map.resolution / s;
  f.cells.resize(static_cast<std::size_t>(f.width) * f.height);
  for (int y = 0; y < f.height; ++y)
    for (int x = 0; x < f.width; ++x) f.cells[static_cast<std::size_t>(y) * f.width + x] = map.at(x / s, y / s);
  const std::vector<double> clear = clearance_field(f, c.cap_m);
  const CellXY a = f.cell_at(sx, sy), b = f.cell_at(gx, gy);
  std::vector<PlanarPose> out;
  if (!f.free(a) || !f.free(b)) return out;
  auto passable = [&](int i) { return clear[static_cast<std::size_t>(i)] >= half_width_m || i == f.index(a) || i == f.index(b); };
  auto cost = [&](int i) {
    const double cl = std::min(clear[static_cast<std::size_t>(i)], c.cap_m);
    return 1 + c.weight * std::exp(-(std::max(cl - half_width_m, 0.0)) / c.decay_m);
  };
  const std::size_t n = f.cells.size();
  std::vector<double> g(n, std::numeric_limits<double>::infinity());
  std::vector<int> parent(n, -1);
  std::priority_queue<Node> open;
  const int ia = f.index(a), ib = f.index(b);
  auto h = [&](int i) {
    const CellXY q = f.cell_of(i);
    return std::hypot(q.x - b.x, q.y - b.y);  // cost >= length: admissible
  };
  g[static_cast<std::size_t>(ia)] = 0;
  open.push({h(ia), ia});
  while (!open.empty()) {
    const Node cur = open.top();
    open.pop();
    const double gc = g[static_cast<std::size_t>(cur.idx)];
    if (cur.f > gc + h(cur.idx) + 1e-12) continue;  // stale
    if (cur.idx == ib) break;
    const CellXY q = f.cell_of(cur.idx);
    for (int mv = 0; mv < kNumMoves; ++mv) {
      if (!move_legal(f, q, mv)) continue;
      const int ni = f.index({q.x + kMoveDx[mv], q.y + kMoveDy[mv]});
      if (!passable(ni)) continue;
      const double ng = gc + move_length(mv) * 0.5 * (cost(cur.idx) + cost(ni));
      if (ng < g[static_cast<std::size_t>(ni)]) {
        g[static_cast<std::size_t>(ni)] = ng;
        parent[static_cast<std::size_t>(ni)] = cur.idx;
        open.push({ng + h(ni), ni});
      }
    }
  }
  if (!std::isfinite(g[static_cast<std::size_t>(ib)])) return out;
  for (int i = ib; i != -1; i = parent[static_cast<std::size_t>(i)]) {
    const CellXY q = f.cell_of(i);
    out.push_back({f.center_x(q.x), f.center_y(q.y), 0});
  }
  std::reverse(out.begin(), out.end());
  out.front() = {sx, sy, 0};
  out.back() = {gx, gy, 0};
  return out;
}

}  // namespace rlnav
