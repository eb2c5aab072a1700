#include "sim/gen/barn.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "core/error.hpp"
#include "core/text.hpp"
#include "sim/plan/astar.hpp"
#include "sim/plan/geodesic.hpp"

namespace rlnav {
namespace {

// A coordinate on the lattice of cells whose centres are at c0 + k * cell; InputError otherwise.
int lattice(double v, double c0, const SdfCylinder& c, const std::string& file) {
  const double k = (v - c0) / kBarnCellM;
  const double r = std::round(k);
  if (!(std::abs(k - r) < 1e-3) || std::abs(r) > 1e6)
    throw InputError(file + ": line " + std::to_string(c.line) + ": model '" + c.model + "' at (" + shortest_text(c.x) + ", " +
                     shortest_text(c.y) + ") is off BARN's 0.15 m lattice");
  return static_cast<int>(r);
}

void block(GridMap& m, int x, int y) { m.cells[static_cast<std::size_t>(y) * m.width + x] = Cell::Occupied; }

// The cell of a point; one on a cell's edge belongs to the cell above or right of it.
int cell_index(double v, double origin) { return static_cast<int>(std::floor((v - origin) / kBarnCellM + 1e-9)); }

}  // namespace

BarnWorld barn_world(const SdfWorld& sdf, const std::string& sdf_file, const NpyArray& path, const std::string& npy_file,
                     BarnLayout layout, double inflate_m, double top_speed_mps, double time_factor) {
  RLNAV_CHECK(top_speed_mps > 0 && time_factor > 0 && inflate_m >= 0);
  const int n = kBarnFieldSide;
  // Field cells from the cylinders; the containment below it kept apart (field columns < 0).
  std::vector<char> field(static_cast<std::size_t>(n * n), 0);
  std::vector<std::pair<int, int>> containment;
  for (const SdfCylinder& c : sdf.cylinders) {
    if (std::abs(c.radius - kBarnCylinderRadiusM) > 1e-6)
      throw InputError(sdf_file + ": line " + std::to_string(c.line) + ": model '" + c.model + "' has radius " +
                       shortest_text(c.radius) + " m; BARN's cylinders have 0.075 m");
    const int r = lattice(c.x, kBarnRow0X, c, sdf_file), col = lattice(c.y, kBarnCol0Y, c, sdf_file);
    // The arena: field rows 0..29 (x -4.5..0), from the back wall (y 0..0.15, column -34) to the field's end.
    if (r < 0 || r >= n || col < -34 || col >= n)
      throw InputError(sdf_file + ": line " + std::to_string(c.line) + ": model '" + c.model + "' at (" + shortest_text(c.x) +
                       ", " + shortest_text(c.y) + ") is outside BARN's arena (x -4.5..0, y 0..9.6)");
    if (col >= 0) field[static_cast<std::size_t>(r * n + col)] = 1;
    else containment.emplace_back(r, col);
  }
  BarnWorld b;
  // The writer leaves out a filled cell whose 8 neighbours are filled: such cells filled back
  // (the README's rule). A larger hollow left inside a blob stays free: enclosed, unreachable.
  for (int r = 1; r + 1 < n; ++r)
    for (int c = 1; c + 1 < n; ++c) {
      if (field[static_cast<std::size_t>(r * n + c)]) continue;
      bool all = true;
      for (int dr = -1; dr <= 1 && all; ++dr)
        for (int dc = -1; dc <= 1 && all; ++dc)
          if ((dr || dc) && !field[static_cast<std::size_t>((r + dr) * n + c + dc)]) all = false;
      if (all) field[static_cast<std::size_t>(r * n + c)] = 2;  // marked apart: one pass sees the file's cells only
    }
  for (char& f : field)
    if (f == 2) f = 1, ++b.filled;
  // The path: (n >= 2, 2) field cells (row, column), free.
  if (path.shape.size() != 2 || path.shape[1] != 2 || path.shape[0] < 2)
    throw InputError(npy_file + ": a path must have shape (n, 2) with n >= 2 (row, column), got a shape of " +
                     std::to_string(path.shape.size()) + " dimensions" +
                     (path.shape.size() == 2 ? " (" + std::to_string(path.shape[0]) + ", " + std::to_string(path.shape[1]) + ")" : ""));
  std::vector<std::pair<int, int>> cells;
  for (std::size_t k = 0; k < path.shape[0]; ++k) {
    const std::int64_t r = path.data[2 * k], c = path.data[2 * k + 1];
    if (r < 0 || r >= n || c < 0 || c >= n)
      throw InputError(npy_file + ": path cell " + std::to_string(k) + " (" + std::to_string(r) + ", " + std::to_string(c) +
                       ") is outside the 30 x 30 field");
    if (field[static_cast<std::size_t>(r * n + c)])
      throw InputError(npy_file + ": path cell " + std::to_string(k) + " (" + std::to_string(r) + ", " + std::to_string(c) +
                       ") is blocked in " + sdf_file);
    cells.emplace_back(static_cast<int>(r), static_cast<int>(c));
  }
  // BARN's own path length, as the challenge's run.py measures it (its cell-to-world conversion is
  // one cell off the cylinders' lattice; kept, so that scores and time ratios compare).
  {
    double px = kBarnStartX, py = kBarnStartY;
    for (const auto& [r, c] : cells) {
      const double x = kBarnRow0X - kBarnCellM + kBarnCellM * r, y = kBarnCol0Y - kBarnCellM + kBarnCellM * c;
      b.barn_path_m += std::hypot(x - px, y - py);
      px = x, py = y;
    }
    b.barn_path_m += std::hypot(kBarnGoalX - px, kBarnGoalY - py);
  }

  // The field alone (difficulty metrics, and the field layout's middle).
  GridMap& f = b.field;
  f.source = sdf_file;
  f.width = f.height = n;
  f.resolution = kBarnCellM;
  f.origin_x = kBarnRow0X - kBarnCellM / 2;
  f.origin_y = kBarnCol0Y - kBarnCellM / 2;
  f.cells.assign(static_cast<std::size_t>(n * n), Cell::Free);
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c)
      if (field[static_cast<std::size_t>(r * n + c)]) block(f, r, c);
  for (const auto& [r, c] : cells) b.field_path.push_back({r, c});

  GridMap& m = b.map;
  m.source = sdf_file;
  m.resolution = kBarnCellM;
  int dx = 0, dy = 0;  // field cell (0, 0) in map cells
  if (layout == BarnLayout::Arena) {
    dx = kBarnArenaMarginCells;
    dy = 34;  // the back wall's row is the map's first
    m.width = n + 2 * kBarnArenaMarginCells;
    m.height = static_cast<int>(std::lround(kBarnArenaTopY / kBarnCellM));
    m.origin_x = f.origin_x - dx * kBarnCellM;
    m.origin_y = f.origin_y - dy * kBarnCellM;
  } else {
    dx = 0;
    dy = kBarnFieldApronCells + 1;
    m.width = n;
    m.height = n + 2 * dy;
    m.origin_x = f.origin_x;
    m.origin_y = f.origin_y - dy * kBarnCellM;
  }
  m.cells.assign(static_cast<std::size_t>(m.width) * m.height, Cell::Free);
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c)
      if (field[static_cast<std::size_t>(r * n + c)]) block(m, r + dx, c + dy);
  // A closing wall around everything (beyond BARN's arena the ground is open; ours ends there).
  for (int x = 0; x < m.width; ++x) block(m, x, 0), block(m, x, m.height - 1);
  for (int y = 0; y < m.height; ++y) block(m, 0, y), block(m, m.width - 1, y);
  if (layout == BarnLayout::Arena) {
    for (const auto& [r, c] : containment) block(m, r + dx, c + dy);
  } else {
    for (int y = 0; y < m.height; ++y) block(m, 0, y), block(m, n - 1, y);  // the field's solid rows run along the aprons
  }
  for (const auto& [r, c] : cells) b.path.push_back({r + dx, c + dy});

  if (layout == BarnLayout::Arena) {
    m.start = CellXY{cell_index(kBarnStartX, m.origin_x), cell_index(kBarnStartY, m.origin_y)};
    m.goal = CellXY{cell_index(kBarnGoalX, m.origin_x), cell_index(kBarnGoalY, m.origin_y)};
    b.goal_radius = kBarnGoalRadiusM;
  } else {
    m.start = b.path.front();
    m.goal = b.path.back();
    b.goal_radius = kBarnFieldGoalRadiusM;
  }
  for (std::size_t k = 0; k < b.path.size(); ++k)
    if (!m.free(b.path[k]))
      throw InputError(npy_file + ": path cell " + std::to_string(k) + " (" + std::to_string(cells[k].first) + ", " +
                       std::to_string(cells[k].second) + ") lies on the field's solid edge (rows 0 and 29)");
  if (!m.free(*m.start) || !m.free(*m.goal))
    throw InputError(sdf_file + ": a cylinder stands on BARN's " + (m.free(*m.start) ? "goal (-2.25, 13)" : "start (-2.25, 3)"));
  b.start_yaw = std::numbers::pi / 2;  // BARN's robot faces +y, through the field
  const GridMap plan = inflate(m, inflate_m);
  const auto route = astar(plan, *m.start, *m.goal);
  if (!route)
    throw InputError(sdf_file + " with " + npy_file + ": no route from start to goal for a robot of radius " +
                     csv_number(inflate_m) + " m (its footprint plus the planner's clearance)");
  b.route = route->cells;
  b.route_m = route->length * kBarnCellM;
  b.time_limit_s = std::max(30.0, std::ceil(time_factor * b.route_m / top_speed_mps / 10) * 10);
  b.max_steps = std::max(100, static_cast<int>(std::ceil(4 * route->length / 10) * 10));
  return b;
}

std::string barn_world_yaml(const BarnWorld& b, int index, BarnLayout layout, const std::string& map_file,
                            const std::string& robot) {
  std::ostringstream o;
  o << "# BARN world " << index << " (Perille et al., SSRR 2020; MIT): rlnav import barn --layout "
    << (layout == BarnLayout::Arena ? "arena" : "field") << "\n";
  if (layout == BarnLayout::Arena)
    o << "# BARN's start (-2.25, 3) lies on a cell corner, its goal (-2.25, 13) on an edge: the cells above and right\n"
         "# of them, centred at (-2.175, 3.075) and (-2.175, 12.975).\n";
  else
    o << "# The 30 x 30 field between aprons of " << kBarnFieldApronCells << " free cells; start and goal the path's ends.\n";
  o << "map: " << map_file << "\nstart: {cell: [" << b.map.start->x << ", " << b.map.start->y << "], yaw: "
    << csv_number(b.start_yaw, "%.6f") << "}\ngoal: {cell: [" << b.map.goal->x << ", " << b.map.goal->y
    << "]}\ngoal_radius: " << csv_number(b.goal_radius) << "\nmax_steps: " << b.max_steps
    << "\ntime_limit_s: " << csv_number(b.time_limit_s) << "\n";
  if (!robot.empty()) o << "robot: " << robot << "\n";
  return o.str();
}

std::string map_server_yaml(const GridMap& m, const std::string& image) {
  return "image: " + image + "\nresolution: " + csv_number(m.resolution) + "\norigin: [" + csv_number(m.origin_x) + ", " +
         csv_number(m.origin_y) + ", 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\nmode: trinary\n";
}

std::string pgm_image(const GridMap& m) {
  std::string s = "P5\n" + std::to_string(m.width) + " " + std::to_string(m.height) + "\n255\n";
  s.reserve(s.size() + m.cells.size());
  for (int y = m.height - 1; y >= 0; --y)  // the image's first row is the map's top
    for (int x = 0; x < m.width; ++x) s += static_cast<char>(m.at(x, y) == Cell::Free ? 254 : m.at(x, y) == Cell::Occupied ? 0 : 205);
  return s;
}

std::vector<int> barn_challenge_50() {
  std::vector<int> v;
  for (int i = 0; i < 300; i += 6) v.push_back(i);
  return v;
}

std::vector<int> barn_ros_jackal_test_50() {
  // Daffan/ros_jackal, configs/generalization/num_world_250.yaml, in its order.
  return {250, 292, 97, 162, 219, 125, 142, 289, 1,  106, 227, 79,  132, 31,  151, 220, 91,
          228, 160, 145, 224, 152, 10,  252, 69, 174, 244, 208, 158, 214, 211, 37,  120, 271,
          99,  21,  4,   5,   2,   32,  14,  96, 139, 212, 245, 84,  156, 128, 58,  48};
}

std::vector<int> barn_ros_jackal_train_250() {
  std::vector<int> test = barn_ros_jackal_test_50(), v;
  std::sort(test.begin(), test.end());
  for (int i = 0; i < 300; ++i)
    if (!std::binary_search(test.begin(), test.end(), i)) v.push_back(i);
  return v;
}

const std::vector<std::pair<std::string, std::vector<int>>>& barn_splits() {
  static const std::vector<std::pair<std::string, std::vector<int>>> splits = {
      {"challenge_50", barn_challenge_50()},
      {"ros_jackal_test_50", barn_ros_jackal_test_50()},
      {"ros_jackal_train_250", barn_ros_jackal_train_250()}};
  return splits;
}

}  // namespace rlnav
