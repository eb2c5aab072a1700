#include "sim/plan/any_angle.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <queue>

#include "core/rng.hpp"
#include "sim/plan/astar.hpp"

namespace rlnav {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

GridMap map_of(const std::string& text, double res = 1.0) {
  GridMap m = parse_ascii_map(text, "test");
  m.resolution = res;
  return m;
}

// The reference the pruned search must equal: Dijkstra over every grid point and both ends,
// each pair joined when visible (no corner selection, no pruning), but for the points where
// two blocked cells meet diagonally.
double brute_force(const AnyAngle& a, const GridMap& m, double px, double py, double qx, double qy) {
  std::vector<double> X{px, qx}, Y{py, qy};
  for (int j = 0; j <= m.height; ++j)
    for (int i = 0; i <= m.width; ++i) {
      // Not where two blocked cells meet at a corner: a path turning there slips between them.
      const bool ll = !m.free(i - 1, j - 1), lr = !m.free(i, j - 1), ul = !m.free(i - 1, j), ur = !m.free(i, j);
      if ((ll && ur && !lr && !ul) || (lr && ul && !ll && !ur)) continue;
      X.push_back(i), Y.push_back(j);
    }
  const std::size_t n = X.size();
  std::vector<double> d(n, kInf);
  std::vector<char> done(n, 0);
  d[0] = 0;
  for (;;) {
    std::size_t u = n;
    for (std::size_t k = 0; k < n; ++k)
      if (!done[k] && std::isfinite(d[k]) && (u == n || d[k] < d[u])) u = k;
    if (u == n) return kInf;
    if (u == 1) return d[1];
    done[u] = 1;
    for (std::size_t v = 0; v < n; ++v)
      if (!done[v] && a.visible(X[u], Y[u], X[v], Y[v]))
        d[v] = std::min(d[v], d[u] + std::hypot(X[v] - X[u], Y[v] - Y[u]));
  }
}

GridMap random_map(Rng& rng, int w, int h, double fill) {
  GridMap m;
  m.width = w;
  m.height = h;
  m.cells.resize(static_cast<std::size_t>(w * h));
  for (auto& c : m.cells) c = rng.uniform() < fill ? Cell::Occupied : Cell::Free;
  return m;
}

TEST(AnyAngle, AnOpenMapIsTheStraightLine) {
  const GridMap m = map_of("..........\n..........\n..........\n..........\n", 0.5);
  const AnyAngle a(m);
  EXPECT_EQ(a.corners(), 0u);
  EXPECT_NEAR(a.shortest_m(0.25, 0.25, 4.75, 1.75), std::hypot(4.5, 1.5), 1e-12);
  // Along the map's edge too: the boundary is touched, not entered.
  EXPECT_NEAR(a.shortest_m(0.0, 0.0, 5.0, 0.0), 5.0, 1e-12);
}

TEST(AnyAngle, AWallIsPassedOverItsCorners) {
  // A wall at x = 2 over rows 1..3; from (0.5, 2.5) to (4.5, 2.5) around the top corners
  // (2, 4) and (3, 4): two diagonals of 1.5 cells and the wall's 1-cell top.
  const GridMap m = map_of(".....\n..#..\n..#..\n..#..\n.....\n");
  const AnyAngle a(m);
  EXPECT_EQ(a.corners(), 4u);
  EXPECT_NEAR(a.cell_length(0.5, 2.5, 4.5, 2.5), 2 * std::hypot(1.5, 1.5) + 1.0, 1e-12);
  // The 8-connected route between the same cell centres is longer: that is what SPL was measured on.
  const auto grid = astar(m, {0, 2}, {4, 2});
  ASSERT_TRUE(grid);
  EXPECT_GT(grid->length, a.cell_length(0.5, 2.5, 4.5, 2.5) + 0.3);
  // The grid's scale and origin carry over to metres.
  GridMap s = m;
  s.resolution = 0.25;
  s.origin_x = -3;
  s.origin_y = 7;
  const AnyAngle b(s);
  EXPECT_NEAR(b.shortest_m(-3 + 0.125, 7 + 0.625, -3 + 1.125, 7 + 0.625), 0.25 * (2 * std::hypot(1.5, 1.5) + 1.0), 1e-12);
}

TEST(AnyAngle, NoPathSlipsBetweenCellsThatMeetAtACorner) {
  // A diagonal of blocked cells touching only at corners cuts the map in two.
  const GridMap m = map_of("#...\n.#..\n..#.\n...#\n");
  const AnyAngle a(m);
  EXPECT_FALSE(a.visible(1.5, 1.5, 2.5, 2.5));  // through the point (2, 2) between (1, 2) and (2, 1)
  EXPECT_FALSE(a.visible(2, 1, 2, 3));           // along x = 2, from beside one blocked cell to beside the other
  EXPECT_TRUE(std::isinf(a.cell_length(0.5, 0.5, 3.5, 3.5)));
  // Open one cell of the diagonal and the map joins again.
  const GridMap open = map_of("#...\n.#..\n....\n...#\n");
  const AnyAngle b(open);
  EXPECT_TRUE(std::isfinite(b.cell_length(0.5, 0.5, 3.5, 3.5)));
  // Grazing one blocked cell's corner is allowed.
  EXPECT_TRUE(b.visible(1.5, 1.5, 2.5, 2.5));  // past (2, 2), the lower-right corner of (1, 2)
}

TEST(AnyAngle, BlockedEndsHaveNoPath) {
  const GridMap m = map_of("...\n.#.\n...\n");
  const AnyAngle a(m);
  EXPECT_TRUE(std::isinf(a.cell_length(1.5, 1.5, 0.5, 0.5)));
  EXPECT_TRUE(std::isinf(a.cell_length(0.5, 0.5, 7.5, 0.5)));
}

// On random clutter: the pruned search equals the exhaustive one, is symmetric, and lies between
// the straight line and the 8-connected route (which a point may always follow).
TEST(AnyAngle, EqualsTheExhaustiveSearchOnRandomMaps) {
  Rng rng(2026, "any_angle");
  int compared = 0, bent = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const GridMap m = random_map(rng, 9, 7, 0.3);
    const AnyAngle a(m);
    for (int q = 0; q < 4; ++q) {
      const CellXY s{static_cast<int>(rng.uniform() * m.width), static_cast<int>(rng.uniform() * m.height)};
      const CellXY g{static_cast<int>(rng.uniform() * m.width), static_cast<int>(rng.uniform() * m.height)};
      if (!m.free(s) || !m.free(g)) continue;
      const double px = s.x + 0.5, py = s.y + 0.5, qx = g.x + 0.5, qy = g.y + 0.5;
      const double d = a.cell_length(px, py, qx, qy);
      const double ref = brute_force(a, m, px, py, qx, qy);
      const auto grid = astar(m, s, g);
      EXPECT_EQ(std::isfinite(d), grid.has_value()) << "trial " << trial;
      if (!grid) continue;
      ++compared;
      EXPECT_NEAR(d, ref, 1e-9) << "trial " << trial;
      EXPECT_NEAR(d, a.cell_length(qx, qy, px, py), 1e-9);
      EXPECT_GE(d, std::hypot(qx - px, qy - py) - 1e-12);
      EXPECT_LE(d, grid->length + 1e-9);
      bent += d > std::hypot(qx - px, qy - py) + 1e-6;
    }
  }
  EXPECT_GT(compared, 60);
  EXPECT_GT(bent, 20);  // the maps are cluttered enough that most paths bend
}

// What visible() accepts never enters a blocked cell: sampled densely along the segment.
TEST(AnyAngle, AVisibleSegmentStaysInTheFreeCells) {
  Rng rng(7, "any_angle_visible");
  const GridMap m = random_map(rng, 12, 12, 0.25);
  const AnyAngle a(m);
  int seen = 0;
  for (int k = 0; k < 3000; ++k) {
    // Ends on grid points half the time: the cases where segments graze corners and edges.
    auto coord = [&](int n) {
      const double u = rng.uniform() * n;
      return rng.uniform() < 0.5 ? std::round(u) : u;
    };
    const double px = coord(m.width), py = coord(m.height), qx = coord(m.width), qy = coord(m.height);
    if (!a.visible(px, py, qx, qy)) continue;
    ++seen;
    for (int i = 1; i < 400; ++i) {
      const double t = i / 400.0, x = px + t * (qx - px), y = py + t * (qy - py);
      // Strictly inside a blocked cell (1e-6 off its edges)?
      const int cx = static_cast<int>(std::floor(x)), cy = static_cast<int>(std::floor(y));
      const bool interior = x - cx > 1e-6 && cx + 1 - x > 1e-6 && y - cy > 1e-6 && cy + 1 - y > 1e-6;
      ASSERT_FALSE(interior && !m.free(cx, cy)) << px << "," << py << " -> " << qx << "," << qy << " at t " << t;
    }
  }
  EXPECT_GT(seen, 200);
}

}  // namespace
}  // namespace rlnav
