#include "sim/plan/astar.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

#include "core/error.hpp"
#include "sim/world/moves.hpp"

namespace rlnav {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

double octile(CellXY a, CellXY b) {
  const int dx = std::abs(a.x - b.x), dy = std::abs(a.y - b.y);
  return (kSqrt2 - 1.0) * std::min(dx, dy) + std::max(dx, dy);
}

struct Node {
  double f, h;
  int idx;
  // Min-heap on f, then h (prefer nodes nearer the goal), then index: deterministic order.
  bool operator<(const Node& o) const {
    if (f != o.f) return f > o.f;
    if (h != o.h) return h > o.h;
    return idx > o.idx;
  }
};
}  // namespace

std::optional<GridPath> astar(const GridMap& map, CellXY start, CellXY goal) {
  if (!map.free(start) || !map.free(goal)) return std::nullopt;
  const std::size_t n = map.cells.size();
  std::vector<double> g(n, kInf);
  std::vector<int> parent(n, -1);
  std::vector<char> closed(n, 0);
  std::priority_queue<Node> open;
  const int s = map.index(start), t = map.index(goal);
  g[s] = 0.0;
  open.push({octile(start, goal), octile(start, goal), s});
  while (!open.empty()) {
    const Node cur = open.top();
    open.pop();
    if (closed[cur.idx]) continue;
    closed[cur.idx] = 1;
    if (cur.idx == t) break;
    const CellXY c = map.cell_of(cur.idx);
    for (int mv = 0; mv < kNumMoves; ++mv) {
      if (!move_legal(map, c, mv)) continue;
      const CellXY nb{c.x + kMoveDx[mv], c.y + kMoveDy[mv]};
      const int ni = map.index(nb);
      if (closed[ni]) continue;
      const double ng = g[cur.idx] + move_length(mv);
      if (ng < g[ni]) {
        g[ni] = ng;
        parent[ni] = cur.idx;
        const double h = octile(nb, goal);
        open.push({ng + h, h, ni});
      }
    }
  }
  if (!std::isfinite(g[t])) return std::nullopt;
  GridPath p;
  p.length = g[t];
  for (int i = t; i != -1; i = parent[i]) p.cells.push_back(map.cell_of(i));
  std::reverse(p.cells.begin(), p.cells.end());
  RLNAV_CHECK(p.cells.front() == start);
  return p;
}

std::vector<double> distance_field(const GridMap& map, CellXY goal) {
  std::vector<double> d(map.cells.size(), kInf);
  if (!map.free(goal)) return d;
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> q;
  d[map.index(goal)] = 0.0;
  q.push({0.0, map.index(goal)});
  while (!q.empty()) {
    const auto [dist, idx] = q.top();
    q.pop();
    if (dist > d[idx]) continue;
    const CellXY c = map.cell_of(idx);
    // Legality is symmetric (same corner rule both ways), so expanding forward moves is exact.
    for (int mv = 0; mv < kNumMoves; ++mv) {
      if (!move_legal(map, c, mv)) continue;
      const int ni = map.index({c.x + kMoveDx[mv], c.y + kMoveDy[mv]});
      const double nd = dist + move_length(mv);
      if (nd < d[ni]) {
        d[ni] = nd;
        q.push({nd, ni});
      }
    }
  }
  return d;
}

}  // namespace rlnav
