#include "sim/gen/generate.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "core/error.hpp"
#include "core/rng.hpp"
#include "core/text.hpp"
#include "sim/plan/astar.hpp"
#include "sim/plan/geodesic.hpp"
#include "sim/world/moves.hpp"

namespace rlnav {

namespace {

constexpr int kMaxAttempts = 200;
constexpr int kMinSide = 8, kMaxSide = 1000;

const std::vector<GenParam>& common_params() {
  static const std::vector<GenParam> p = {
      {"apart", 0, 1, 0.7, false, "the goal's route distance from the start, as a fraction of the farthest reachable"},
      {"min_route", 0, 5, 0.5, false, "the least route from start to goal, in lengths of the map's longer side"},
      {"moving", 0, 8, 0, true, "moving obstacles, each patrolling across the route"},
      {"moving_speed", 0.05, 1, 0.5, false, "their speed as a fraction of the robot's top speed"},
      {"moving_radius", 0.05, 0.5, 0.1, false, "their radius (m)"},
      {"time_factor", 1.2, 20, 3, false, "the time limit over the route's time at top speed"},
  };
  return p;
}

const std::map<std::string, std::vector<GenParam>>& kind_params() {
  static const std::map<std::string, std::vector<GenParam>> p = {
      {"cave",
       {{"fill", 0, 0.6, 0.35, false, "initial probability that an interior cell is filled"},
        {"smooth", 0, 10, 3, true, "cellular-automaton smoothing iterations"},
        {"fill_threshold", 1, 8, 5, true, "a cell with at least this many filled neighbours (of 8) fills"},
        {"clear_threshold", 0, 7, 1, true, "a cell with at most this many filled neighbours clears"}}},
      {"rooms",
       {{"rooms_x", 1, 12, 3, true, "rooms across"},
        {"rooms_y", 1, 12, 3, true, "rooms up"},
        {"door", 2, 12, 3, true, "door width (cells)"},
        {"extra_doors", 0, 1, 0.3, false, "probability of a door in a wall the spanning tree did not need"},
        {"jitter", 0, 0.4, 0.2, false, "how far each wall may move from the even split, as a fraction of a room"},
        {"blocks", 0, 40, 2, true, "square blocks of 2-3 cells placed in the rooms"}}},
      {"maze",
       {{"corridor", 1, 10, 3, true, "passage width (cells)"},
        {"wall", 1, 4, 1, true, "wall thickness (cells)"},
        {"braid", 0, 1, 0.2, false, "fraction of dead ends opened into a neighbour (loops)"}}},
      {"pillars",
       {{"density", 0, 0.45, 0.12, false, "fraction of the interior covered by pillars"},
        {"size", 1, 6, 2, true, "largest pillar side (cells); sides are drawn from 1..size"},
        {"gap", 0, 6, 1, true, "least free cells between two pillars"}}},
      {"corridor",
       {{"folds", 1, 20, 3, true, "walls folding the room into one corridor"},
        {"gap", 2, 40, 8, true, "the opening at each wall's end (cells)"},
        {"thickness", 1, 4, 1, true, "wall thickness (cells)"},
        {"blocks", 0, 20, 1, true, "square blocks of 2-3 cells placed in the corridor"},
        {"transpose", 0, 1, 0.5, false, "probability that the folds run vertically"}}},
  };
  return p;
}

// The value of a parameter: the request's, else the default.
struct Params {
  std::map<std::string, double> v;
  double operator[](const std::string& k) const { return v.at(k); }
  int i(const std::string& k) const { return static_cast<int>(std::lround(v.at(k))); }
};

void fill_rect(GridMap& m, int x0, int y0, int x1, int y1, Cell c) {  // inclusive, clipped
  for (int y = std::max(0, y0); y <= std::min(m.height - 1, y1); ++y)
    for (int x = std::max(0, x0); x <= std::min(m.width - 1, x1); ++x) m.cells[static_cast<std::size_t>(y * m.width + x)] = c;
}

void set(GridMap& m, int x, int y, Cell c) {
  if (m.in_bounds(x, y)) m.cells[static_cast<std::size_t>(y * m.width + x)] = c;
}

void border(GridMap& m) {
  fill_rect(m, 0, 0, m.width - 1, 0, Cell::Occupied);
  fill_rect(m, 0, m.height - 1, m.width - 1, m.height - 1, Cell::Occupied);
  fill_rect(m, 0, 0, 0, m.height - 1, Cell::Occupied);
  fill_rect(m, m.width - 1, 0, m.width - 1, m.height - 1, Cell::Occupied);
}

int below(Rng& rng, int n) { return n <= 0 ? 0 : static_cast<int>(rng.below(static_cast<std::uint64_t>(n))); }

// Blocks of 2-3 cells at random interior places (rooms, corridor).
void blocks(GridMap& m, Rng& rng, int n) {
  for (int k = 0; k < n; ++k) {
    const int s = 2 + below(rng, 2);
    const int x = 2 + below(rng, m.width - 4 - s), y = 2 + below(rng, m.height - 4 - s);
    fill_rect(m, x, y, x + s - 1, y + s - 1, Cell::Occupied);
  }
}

// BARN's generator (Perille et al. 2020): random fill, then a cellular automaton smooths it into caves.
void cave(GridMap& m, Rng& rng, const Params& p) {
  for (int y = 1; y < m.height - 1; ++y)
    for (int x = 1; x < m.width - 1; ++x) set(m, x, y, rng.uniform() < p["fill"] ? Cell::Occupied : Cell::Free);
  for (int it = 0; it < p.i("smooth"); ++it) {
    GridMap next = m;
    for (int y = 1; y < m.height - 1; ++y)
      for (int x = 1; x < m.width - 1; ++x) {
        int n = 0;
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) n += (dx || dy) && !m.free(x + dx, y + dy);
        if (n >= p.i("fill_threshold")) set(next, x, y, Cell::Occupied);
        else if (n <= p.i("clear_threshold")) set(next, x, y, Cell::Free);
      }
    m.cells = std::move(next.cells);
  }
}

// Rooms on a jittered rx x ry split, joined by doors along a random spanning tree (plus extras).
void rooms(GridMap& m, Rng& rng, const Params& p) {
  auto splits = [&](int n, int side) {
    std::vector<int> s{0};
    const double room = static_cast<double>(side - 1) / n;
    for (int k = 1; k < n; ++k) {
      const double j = (rng.uniform() * 2 - 1) * p["jitter"] * room;
      s.push_back(static_cast<int>(std::lround(k * room + j)));
    }
    s.push_back(side - 1);
    for (std::size_t k = 1; k < s.size(); ++k) s[k] = std::max(s[k], s[k - 1] + 3);  // rooms of 2 cells at least
    return s;
  };
  const int rx = p.i("rooms_x"), ry = p.i("rooms_y");
  const std::vector<int> xs = splits(rx, m.width), ys = splits(ry, m.height);
  for (int k = 1; k < rx; ++k) fill_rect(m, xs[k], 0, xs[k], m.height - 1, Cell::Occupied);
  for (int k = 1; k < ry; ++k) fill_rect(m, 0, ys[k], m.width - 1, ys[k], Cell::Occupied);
  // Walls between neighbouring rooms: (room a, room b, vertical?, fixed coordinate, span).
  struct Wall {
    int a, b;
    bool vertical;
    int at, lo, hi;
  };
  std::vector<Wall> walls;
  for (int j = 0; j < ry; ++j)
    for (int i = 0; i < rx; ++i) {
      if (i + 1 < rx) walls.push_back({j * rx + i, j * rx + i + 1, true, xs[i + 1], ys[j] + 1, ys[j + 1] - 1});
      if (j + 1 < ry) walls.push_back({j * rx + i, (j + 1) * rx + i, false, ys[j + 1], xs[i] + 1, xs[i + 1] - 1});
    }
  for (std::size_t k = walls.size(); k > 1; --k) std::swap(walls[k - 1], walls[static_cast<std::size_t>(below(rng, static_cast<int>(k)))]);
  std::vector<int> root(static_cast<std::size_t>(rx * ry));
  for (std::size_t k = 0; k < root.size(); ++k) root[k] = static_cast<int>(k);
  auto find = [&](int a) {
    while (root[static_cast<std::size_t>(a)] != a) a = root[static_cast<std::size_t>(a)] = root[static_cast<std::size_t>(root[static_cast<std::size_t>(a)])];
    return a;
  };
  for (const Wall& w : walls) {
    const bool tree = find(w.a) != find(w.b);
    if (!tree && rng.uniform() >= p["extra_doors"]) continue;
    root[static_cast<std::size_t>(find(w.a))] = find(w.b);
    const int len = w.hi - w.lo + 1, door = std::min(p.i("door"), len);
    const int from = w.lo + below(rng, len - door + 1);
    for (int k = from; k < from + door; ++k) w.vertical ? set(m, w.at, k, Cell::Free) : set(m, k, w.at, Cell::Free);
  }
  blocks(m, rng, p.i("blocks"));
}

// A recursive-backtracker maze on a lattice of passages `corridor` wide between walls `wall` thick.
void maze(GridMap& m, Rng& rng, const Params& p) {
  const int c = p.i("corridor"), w = p.i("wall"), pitch = c + w;
  fill_rect(m, 0, 0, m.width - 1, m.height - 1, Cell::Occupied);
  const int nx = std::max(1, (m.width - w) / pitch), ny = std::max(1, (m.height - w) / pitch);
  auto x0 = [&](int i) { return w + i * pitch; };
  auto y0 = [&](int j) { return w + j * pitch; };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) fill_rect(m, x0(i), y0(j), x0(i) + c - 1, y0(j) + c - 1, Cell::Free);
  static constexpr int dx[4] = {1, -1, 0, 0}, dy[4] = {0, 0, 1, -1};
  auto open = [&](int i, int j, int d) {  // the wall between lattice cell (i, j) and its neighbour d
    const int ni = i + dx[d], nj = j + dy[d];
    fill_rect(m, std::min(x0(i), x0(ni)), std::min(y0(j), y0(nj)), std::max(x0(i), x0(ni)) + c - 1,
              std::max(y0(j), y0(nj)) + c - 1, Cell::Free);
  };
  std::vector<char> seen(static_cast<std::size_t>(nx * ny), 0);
  std::vector<int> degree(seen.size(), 0);
  std::vector<std::pair<int, int>> stack{{below(rng, nx), below(rng, ny)}};
  seen[static_cast<std::size_t>(stack[0].second * nx + stack[0].first)] = 1;
  while (!stack.empty()) {
    const auto [i, j] = stack.back();
    int choice[4], n = 0;
    for (int d = 0; d < 4; ++d) {
      const int ni = i + dx[d], nj = j + dy[d];
      if (ni >= 0 && nj >= 0 && ni < nx && nj < ny && !seen[static_cast<std::size_t>(nj * nx + ni)]) choice[n++] = d;
    }
    if (!n) {
      stack.pop_back();
      continue;
    }
    const int d = choice[below(rng, n)];
    open(i, j, d);
    ++degree[static_cast<std::size_t>(j * nx + i)];
    ++degree[static_cast<std::size_t>((j + dy[d]) * nx + i + dx[d])];
    seen[static_cast<std::size_t>((j + dy[d]) * nx + i + dx[d])] = 1;
    stack.push_back({i + dx[d], j + dy[d]});
  }
  // Braiding: a dead end opens into a random neighbour.
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      if (degree[static_cast<std::size_t>(j * nx + i)] != 1 || rng.uniform() >= p["braid"]) continue;
      int choice[4], n = 0;
      for (int d = 0; d < 4; ++d) {
        const int ni = i + dx[d], nj = j + dy[d];
        if (ni >= 0 && nj >= 0 && ni < nx && nj < ny) choice[n++] = d;
      }
      if (n) open(i, j, choice[below(rng, n)]);
    }
}

// Square pillars of random sides, `gap` free cells apart, until `density` of the interior is covered.
void pillars(GridMap& m, Rng& rng, const Params& p) {
  const long long interior = static_cast<long long>(m.width - 2) * (m.height - 2);
  const long long want = std::llround(p["density"] * static_cast<double>(interior));
  const int gap = p.i("gap");
  long long covered = 0;
  for (int tries = 0; covered < want && tries < 50 * static_cast<int>(want + 1); ++tries) {
    const int s = 1 + below(rng, p.i("size"));
    const int x = 1 + below(rng, m.width - 1 - s), y = 1 + below(rng, m.height - 1 - s);
    bool clear = true;
    for (int yy = y - gap; yy < y + s + gap && clear; ++yy)
      for (int xx = x - gap; xx < x + s + gap && clear; ++xx)
        if (xx > 0 && yy > 0 && xx < m.width - 1 && yy < m.height - 1 && !m.free(xx, yy)) clear = false;
    if (!clear) continue;
    fill_rect(m, x, y, x + s - 1, y + s - 1, Cell::Occupied);
    covered += static_cast<long long>(s) * s;
  }
}

// Walls from alternate sides, each leaving `gap` cells open at its far end: one folded corridor.
void corridor(GridMap& m, Rng& rng, const Params& p) {
  const bool vertical = rng.uniform() < p["transpose"];
  const int across = vertical ? m.width : m.height, along = vertical ? m.height : m.width;
  const int folds = p.i("folds"), t = p.i("thickness"), gap = p.i("gap");
  bool from_low = rng.uniform() < 0.5;
  for (int k = 1; k <= folds; ++k) {
    const int at = static_cast<int>(std::lround(static_cast<double>(k) * (across - 1) / (folds + 1)));
    const int lo = from_low ? 0 : gap + 1, hi = from_low ? along - 2 - gap : along - 1;
    for (int d = 0; d < t; ++d) {
      const int a = at - t / 2 + d;
      if (vertical) fill_rect(m, a, lo, a, hi, Cell::Occupied);
      else fill_rect(m, lo, a, hi, a, Cell::Occupied);
    }
    from_low = !from_low;
  }
  blocks(m, rng, p.i("blocks"));
}

// The cells of the largest component of free cells on `plan` under the grid's moves (no corner
// cutting): one breadth-first pass, linear in the map.
std::vector<int> largest_component(const GridMap& plan) {
  std::vector<char> seen(plan.cells.size(), 0);
  std::vector<int> best, comp;
  for (int s = 0; s < static_cast<int>(plan.cells.size()); ++s) {
    if (plan.cells[static_cast<std::size_t>(s)] != Cell::Free || seen[static_cast<std::size_t>(s)]) continue;
    comp.assign(1, s);
    seen[static_cast<std::size_t>(s)] = 1;
    for (std::size_t q = 0; q < comp.size(); ++q) {
      const CellXY c = plan.cell_of(comp[q]);
      for (int k = 0; k < kNumMoves; ++k) {
        if (!move_legal(plan, c, k)) continue;
        const int n = plan.index({c.x + kMoveDx[k], c.y + kMoveDy[k]});
        if (!seen[static_cast<std::size_t>(n)]) seen[static_cast<std::size_t>(n)] = 1, comp.push_back(n);
      }
    }
    if (comp.size() > best.size()) best.swap(comp);
  }
  // In index order: the cells drawn from it (start, goal) do not depend on how it was searched.
  std::sort(best.begin(), best.end());
  return best;
}

// A cell drawn uniformly from those whose field value is at least frac of the largest.
int far_cell(const std::vector<double>& d, const std::vector<int>& comp, double frac, Rng& rng) {
  double far = 0;
  for (int k : comp) far = std::max(far, d[static_cast<std::size_t>(k)]);
  std::vector<int> pick;
  for (int k : comp)
    if (d[static_cast<std::size_t>(k)] >= frac * far - 1e-9) pick.push_back(k);
  return pick[static_cast<std::size_t>(below(rng, static_cast<int>(pick.size())))];
}

// Patrols across the route: at evenly spread points of it, between the walls either side.
std::vector<DynamicObstacleSpec> moving_obstacles(const GridMap& m, const std::vector<CellXY>& route, Rng& rng,
                                                  const Params& p) {
  std::vector<DynamicObstacleSpec> out;
  const int n = p.i("moving");
  for (int k = 0; k < n && route.size() > 6; ++k) {
    const double u = (k + 0.5 + 0.5 * (rng.uniform() - 0.5)) / n;
    const std::size_t i = std::clamp<std::size_t>(static_cast<std::size_t>(u * static_cast<double>(route.size() - 1)), 2,
                                                   route.size() - 3);
    const int tx = route[i + 1].x - route[i - 1].x, ty = route[i + 1].y - route[i - 1].y;
    const int nx = (ty > 0) - (ty < 0), ny = -((tx > 0) - (tx < 0));  // the route's normal, a king's move
    if (!nx && !ny) continue;
    auto reach = [&](int sx, int sy) {
      CellXY c = route[i];
      for (int s = 0; s < 8 && m.free(c.x + sx, c.y + sy) && m.free(c.x + sx, c.y) && m.free(c.x, c.y + sy); ++s)
        c = {c.x + sx, c.y + sy};
      return c;
    };
    const CellXY a = reach(nx, ny), b = reach(-nx, -ny);
    if (std::max(std::abs(a.x - b.x), std::abs(a.y - b.y)) < 2) continue;
    DynamicObstacleSpec o;
    o.radius = p["moving_radius"];
    o.speed_ratio = p["moving_speed"];
    o.waypoints = {a, b};
    o.loop = true;
    out.push_back(o);
  }
  return out;
}

Params params_of(const GenRequest& r) {
  Params p;
  for (const GenParam& g : generator_params(r.kind)) p.v[g.name] = g.value;
  for (const auto& [k, v] : r.set) p.v[k] = v;
  return p;
}

}  // namespace

const std::vector<std::string>& generator_kinds() {
  static const std::vector<std::string> k = {"cave", "rooms", "maze", "pillars", "corridor"};
  return k;
}

std::vector<GenParam> generator_params(const std::string& kind) {
  const auto it = kind_params().find(kind);
  if (it == kind_params().end()) {
    const std::string near = closest_word(kind, generator_kinds());
    std::string kinds;
    for (const std::string& k : generator_kinds()) kinds += (kinds.empty() ? "" : ", ") + k;
    throw InputError("no world generator '" + kind + "'" + (near.empty() ? "" : " (did you mean '" + near + "'?)") +
                     "; the kinds are " + kinds);
  }
  std::vector<GenParam> out = it->second;
  out.insert(out.end(), common_params().begin(), common_params().end());
  return out;
}

void validate(const GenRequest& r) {
  const std::vector<GenParam> ps = generator_params(r.kind);
  if (r.width < kMinSide || r.height < kMinSide || r.width > kMaxSide || r.height > kMaxSide)
    throw InputError("size " + std::to_string(r.width) + "x" + std::to_string(r.height) + ": each side must be in " +
                     std::to_string(kMinSide) + ".." + std::to_string(kMaxSide) + " cells");
  if (!(r.cell_m >= 0.01 && r.cell_m <= 10)) throw InputError("cell: " + csv_number(r.cell_m) + " m is outside [0.01, 10]");
  RLNAV_CHECK(r.inflate_m >= 0 && r.top_speed_mps > 0);
  std::vector<std::string> names;
  for (const GenParam& g : ps) names.push_back(g.name);
  for (const auto& kv : r.set) {
    const std::string& k = kv.first;
    const double v = kv.second;
    const auto it = std::find_if(ps.begin(), ps.end(), [&](const GenParam& g) { return g.name == k; });
    if (it == ps.end()) {
      const std::string near = closest_word(k, names);
      throw InputError(r.kind + ": unknown parameter '" + k + "'" + (near.empty() ? "" : " (did you mean '" + near + "'?)"));
    }
    if (!(v >= it->lo && v <= it->hi))
      throw InputError(r.kind + ": " + k + " = " + csv_number(v) + " is outside [" + csv_number(it->lo) + ", " +
                       csv_number(it->hi) + "] (" + it->doc + ")");
    if (it->integer && v != std::round(v)) throw InputError(r.kind + ": " + k + " = " + csv_number(v) + " must be a whole number");
  }
  // What the layout needs of the size (the folds may run either way: the shorter side counts).
  const Params p = params_of(r);
  const int side = std::min(r.width, r.height);
  auto need = [&](bool ok, const std::string& what) {
    if (!ok) throw InputError(r.kind + " on " + std::to_string(r.width) + "x" + std::to_string(r.height) + " cells: " + what);
  };
  if (r.kind == "rooms")
    need(3 * p.i("rooms_x") + 1 <= r.width && 3 * p.i("rooms_y") + 1 <= r.height,
         "rooms of at least 2 cells need a side of 3 x rooms + 1 cells (fewer rooms_x or rooms_y, or a larger --size)");
  if (r.kind == "maze")
    need((side - p.i("wall")) / (p.i("corridor") + p.i("wall")) >= 2,
         "fewer than 2 passages fit across (a narrower corridor or wall, or a larger --size)");
  if (r.kind == "corridor")
    need((p.i("folds") + 1) * (p.i("thickness") + 2) <= side && p.i("gap") + 3 <= side,
         "the folds or the gap do not fit (fewer folds, thinner walls, a smaller gap, or a larger --size)");
}

GeneratedWorld generate_world(const GenRequest& r, std::uint64_t seed) {
  validate(r);
  const Params p = params_of(r);
  GeneratedWorld g;
  g.params = p.v;
  for (int attempt = 0; attempt < kMaxAttempts; ++attempt) {
    Rng rng(derive_seed(seed, "worldgen." + r.kind), "attempt " + std::to_string(attempt));
    GridMap m;
    m.source = r.kind + " seed " + std::to_string(seed);
    m.width = r.width;
    m.height = r.height;
    m.resolution = r.cell_m;
    m.cells.assign(static_cast<std::size_t>(r.width) * r.height, Cell::Free);
    if (r.kind == "cave") cave(m, rng, p);
    else if (r.kind == "rooms") rooms(m, rng, p);
    else if (r.kind == "maze") maze(m, rng, p);
    else if (r.kind == "pillars") pillars(m, rng, p);
    else corridor(m, rng, p);
    border(m);
    // Navigable for the footprint: start and goal in the inflated map's largest component.
    const GridMap plan = inflate(m, r.inflate_m);
    const std::vector<int> comp = largest_component(plan);
    if (comp.size() < 2) continue;
    const int a = comp[static_cast<std::size_t>(below(rng, static_cast<int>(comp.size())))];
    const int s = far_cell(distance_field(plan, plan.cell_of(a)), comp, 0.8, rng);
    const std::vector<double> ds = distance_field(plan, plan.cell_of(s));
    const int goal = far_cell(ds, comp, p["apart"], rng);
    if (goal == s) continue;
    const auto route = astar(plan, plan.cell_of(s), plan.cell_of(goal));
    RLNAV_CHECK(route.has_value());
    if (route->length < p["min_route"] * std::max(r.width, r.height)) continue;
    m.start = plan.cell_of(s);
    m.goal = plan.cell_of(goal);
    g.route = route->cells;
    g.route_m = route->length * r.cell_m;
    const CellXY n = g.route.size() > 2 ? g.route[2] : g.route.back();
    g.start_yaw = std::atan2(n.y - m.start->y, n.x - m.start->x);
    g.moving = moving_obstacles(m, g.route, rng, p);
    g.time_limit_s = std::max(30.0, std::ceil(p["time_factor"] * g.route_m / r.top_speed_mps / 10) * 10);
    g.max_steps = std::max(100, static_cast<int>(std::ceil(4 * route->length / 10) * 10));
    g.attempts = attempt + 1;
    g.map = std::move(m);
    return g;
  }
  throw InputError(r.kind + " seed " + std::to_string(seed) + ": no navigable layout in " + std::to_string(kMaxAttempts) +
                   " tries for a footprint of radius " + csv_number(r.inflate_m) + " m with a route of at least " +
                   csv_number(p["min_route"] * std::max(r.width, r.height) * r.cell_m) +
                   " m (min_route): the parameters leave it no room (fewer obstacles, wider passages, finer cells or a "
                   "smaller min_route)");
}

std::string world_yaml(const GeneratedWorld& g, const GenRequest& r, std::uint64_t seed, const std::string& map_file,
                       const std::string& robot) {
  std::ostringstream o;
  o << "# Generated: rlnav worlds generate " << r.kind << " --seed " << seed << " --size " << r.width << "x" << r.height
    << " --cell " << csv_number(r.cell_m);
  for (const auto& [k, v] : r.set) o << " " << k << "=" << csv_number(v);
  o << "\n# Parameters:";
  for (const auto& [k, v] : g.params) o << " " << k << "=" << csv_number(v);
  o << "\nmap: " << map_file << "\ncell_size: " << csv_number(r.cell_m) << "\nstart: {cell: [" << g.map.start->x << ", "
    << g.map.start->y << "], yaw: " << csv_number(g.start_yaw, kGeneratedYawFormat) << "}\ngoal: {cell: [" << g.map.goal->x
    << ", " << g.map.goal->y << "]}\ngoal_radius: " << csv_number(kGeneratedGoalRadiusM) << "\nmax_steps: " << g.max_steps
    << "\ntime_limit_s: " << csv_number(g.time_limit_s, kGeneratedNumberFormat)
    << "\n";
  if (!robot.empty()) o << "robot: " << robot << "\n";
  if (!g.moving.empty()) {
    o << "dynamic_obstacles:\n";
    for (const auto& d : g.moving)
      o << "  - {radius: " << csv_number(d.radius, kGeneratedNumberFormat) << ", speed_ratio: "
        << csv_number(d.speed_ratio, kGeneratedNumberFormat) << ", waypoints: [["
        << d.waypoints[0].x << ", " << d.waypoints[0].y << "], [" << d.waypoints[1].x << ", " << d.waypoints[1].y
        << "]], loop: true}\n";
  }
  return o.str();
}

}  // namespace rlnav
