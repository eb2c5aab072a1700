#include "sim/world/world.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "core/error.hpp"
#include "core/fs.hpp"
#include "core/text.hpp"
#include "sim/world/yaml_reader.hpp"

namespace rlnav {

namespace fs = std::filesystem;

std::vector<CellXY> line_cells(CellXY a, CellXY b) {
  std::vector<CellXY> out;
  const int dx = std::abs(b.x - a.x), dy = -std::abs(b.y - a.y);
  const int sx = a.x < b.x ? 1 : -1, sy = a.y < b.y ? 1 : -1;
  int err = dx + dy;
  CellXY c = a;
  for (;;) {
    out.push_back(c);
    if (c == b) break;
    const int e2 = 2 * err;
    if (e2 >= dy) {
      err += dy;
      c.x += sx;
    }
    if (e2 <= dx) {
      err += dx;
      c.y += sy;
    }
  }
  return out;
}

static std::string cell_str(CellXY c) { return "(" + std::to_string(c.x) + ", " + std::to_string(c.y) + ")"; }

static CellXY read_cell(const YamlReader& r, const std::string& key, const std::string& what) {
  const auto v = r.get_doubles(key, 2);
  for (double d : v) {
    if (d != std::floor(d)) r.fail(key, what + " cells must be whole numbers");
    // Checked before the cast: the message shows the value given, not a wrapped int.
    if (std::abs(d) > static_cast<double>(kMaxMapSide))
      r.fail(key, what + " cell " + shortest_text(d) + " is outside any map (sides are at most " +
                      std::to_string(kMaxMapSide) + " cells)");
  }
  return {static_cast<int>(v[0]), static_cast<int>(v[1])};
}

// A pose key: {cell: [x, y]} or {xy: [x, y]} (metres), with yaw when allowed.
static CellXY read_place(const YamlReader& parent, const std::string& key, const GridMap& m, double* yaw) {
  const YamlReader r = parent.child(key);
  const bool has_cell = r.has("cell"), has_xy = r.has("xy");
  if (has_cell == has_xy) parent.fail(key, "give exactly one of 'cell' or 'xy'");
  CellXY c;
  if (has_cell) {
    c = read_cell(r, "cell", key);
  } else {
    const auto xy = r.get_doubles("xy", 2);
    c = m.cell_at(xy[0], xy[1]);
  }
  if (yaw) *yaw = r.get_double_in("yaw", 0.0, -2 * std::numbers::pi, 2 * std::numbers::pi, "rad");
  r.finish();
  if (!m.in_bounds(c)) parent.fail(key, cell_str(c) + " is outside the " + std::to_string(m.width) + "x" +
                                            std::to_string(m.height) + " map");
  if (!m.free(c)) parent.fail(key, cell_str(c) + " is not a free cell");
  return c;
}

std::shared_ptr<const World> load_world(const std::string& file) {
  YamlReader y(load_yaml_file(file), file);
  auto w = std::make_shared<World>();
  w->file = file;
  const fs::path dir = fs::path(file).parent_path();
  auto resolve = [&](const std::string& p) { return fs::path(p).is_relative() ? (dir / p).string() : p; };

  w->map_file = resolve(y.get_string("map"));
  try {
    w->map = load_map(w->map_file);
  } catch (const InputError& e) {
    throw InputError(y.where("map") + ": " + e.what());  // the chain: world, map, image
  }
  const bool ascii = fs::path(w->map_file).extension() == ".txt";
  if (ascii) {
    if (!y.has("cell_size")) y.fail("cell_size", "missing (required for ASCII maps: metres per cell)");
    w->map.resolution = y.get_double("cell_size");
    if (!(w->map.resolution >= kMinCellSize && w->map.resolution <= kMaxCellSize))
      y.fail("cell_size", "must be in [0.001, 1000] metres, got " + shortest_text(w->map.resolution));
  } else if (y.has("cell_size")) {
    y.fail("cell_size", "only for ASCII maps; a map_server map carries its own resolution");
  }
  const GridMap& m = w->map;
  w->wall_height = y.get_double("wall_height", 0.5);
  if (!(w->wall_height >= 0.01 && w->wall_height <= 100)) y.fail("wall_height", "must be in [0.01, 100] metres");

  if (y.has("start")) {
    w->start = read_place(y, "start", m, &w->start_yaw);
  } else if (m.start) {
    w->start = *m.start;
  } else {
    y.fail("start", "missing: set 'start' or put an 'S' in the map");
  }
  if (y.has("goal")) {
    w->goal = read_place(y, "goal", m, nullptr);
  } else if (m.goal) {
    w->goal = *m.goal;
  } else {
    y.fail("goal", "missing: set 'goal' or put a 'G' in the map");
  }
  if (w->start == w->goal) y.fail("goal", "equals the start");
  w->goal_radius = y.get_double("goal_radius", 0.2);
  if (!(w->goal_radius >= 0.001 && w->goal_radius <= 1000)) y.fail("goal_radius", "must be in [0.001, 1000] metres");
  const long long ms = y.get_int("max_steps", 400);
  if (ms <= 0 || ms > kMaxEpisodeSteps) y.fail("max_steps", "must be in 1.." + std::to_string(kMaxEpisodeSteps));
  w->max_steps = static_cast<int>(ms);
  if (y.has("time_limit_s")) {
    w->time_limit_s = y.get_double("time_limit_s");
    if (!(w->time_limit_s > 0 && w->time_limit_s <= 1e6)) y.fail("time_limit_s", "must be in (0, 1e6] seconds");
  }
  if (y.has("robot")) {
    w->robot = resolve(y.get_string("robot"));
    bool found = false;
    try {
      found = input_exists(w->robot);
    } catch (const InputError& e) {
      y.fail("robot", e.what());
    }
    if (!found) y.fail("robot", "file not found: " + w->robot);
  }
  if (y.has("sensors")) (void)y.raw("sensors");  // read by load_sensor_config (sim/sensors)
  if (y.has("physics")) {
    const YamlReader p = y.child("physics");
    const double rate = p.get_double("rate_hz", 50.0);
    if (!(rate >= 1 && rate <= 100000)) p.fail("rate_hz", "must be in 1..100000 (physics steps per second)");
    w->physics_dt = 1.0 / rate;
    w->control_dt = p.get_double("control_dt", 0.1);
    if (!(w->control_dt > 0 && w->control_dt <= 10)) p.fail("control_dt", "must be in (0, 10] seconds");
    const double n = w->control_dt * rate;
    if (std::abs(n - std::round(n)) > 1e-6 * n || std::round(n) < 1)
      p.fail("control_dt", "must be a whole multiple of the physics step 1/rate_hz (here " +
                               std::to_string(n) + " physics steps)");
    w->substeps = static_cast<int>(std::round(n));
    p.finish();
  }
  if (w->time_limit_s / w->control_dt > static_cast<double>(kMaxEpisodeSteps))
    y.fail(y.has("time_limit_s") ? "time_limit_s" : "physics", "an episode of " + std::to_string(w->time_limit_s) + " s is " +
                                  std::to_string(static_cast<long long>(w->time_limit_s / w->control_dt)) +
                                  " control steps; the limit is " + std::to_string(kMaxEpisodeSteps));
  if (y.has("dynamic_obstacles")) {
    for (const YamlReader& o : y.children("dynamic_obstacles")) {
      DynamicObstacleSpec d;
      d.radius = o.get_double("radius", 0.1);
      // An obstacle of radius 1e300 passed: the robot drove inside it untouched.
      if (!(d.radius > 0 && d.radius <= 100)) o.fail("radius", "must be in (0, 100] metres, got " + shortest_text(d.radius));
      d.speed_ratio = o.get_double("speed_ratio");
      if (d.speed_ratio <= 0 || d.speed_ratio > 1)
        o.fail("speed_ratio", "must be in (0, 1]: the obstacle is slower than the planning robot");
      d.loop = o.get_bool("loop", true);
      d.height = o.get_double("height", 0.2);
      if (!(d.height > 0 && d.height <= 100)) o.fail("height", "must be in (0, 100] metres, got " + shortest_text(d.height));
      const YAML::Node wps = o.raw("waypoints");
      if (!wps.IsSequence() || wps.size() == 0) o.fail("waypoints", "expected a non-empty list of [x, y] cells");
      for (std::size_t i = 0; i < wps.size(); ++i) {
        const std::string wh = o.where("waypoints", i);
        if (!wps[i].IsSequence() || wps[i].size() != 2) throw InputError(wh + ": expected [x, y]");
        const double fx = YamlReader::as_double(wps[i][0], wh), fy = YamlReader::as_double(wps[i][1], wh);
        if (fx != std::floor(fx) || fy != std::floor(fy)) throw InputError(wh + ": cells must be whole numbers");
        if (std::abs(fx) > static_cast<double>(kMaxMapSide) || std::abs(fy) > static_cast<double>(kMaxMapSide))
          throw InputError(wh + ": [" + shortest_text(fx) + ", " + shortest_text(fy) + "] is outside the map");
        const CellXY c{static_cast<int>(fx), static_cast<int>(fy)};
        if (!m.free(c)) throw InputError(wh + ": " + cell_str(c) + " is outside the map or not free");
        if (!d.waypoints.empty())
          for (CellXY p : line_cells(d.waypoints.back(), c))
            if (!m.free(p)) throw InputError(wh + ": the segment to " + cell_str(c) + " crosses a blocked cell " + cell_str(p));
        d.waypoints.push_back(c);
      }
      if (d.loop && d.waypoints.size() > 1)
        for (CellXY p : line_cells(d.waypoints.back(), d.waypoints.front()))
          if (!m.free(p))
            o.fail("loop", "the closing segment back to the first waypoint crosses a blocked cell " + cell_str(p));
      o.finish();
      w->dynamic_obstacles.push_back(std::move(d));
    }
  }
  y.finish();
  return w;
}

std::string world_yaml_text(const World& w, const std::string& map_file, const std::string& robot_ref) {
  RLNAV_CHECK(w.map.origin_x == 0 && w.map.origin_y == 0);
  auto num = [](double v) { return shortest_text(v); };
  auto cell = [](CellXY c) { return "[" + std::to_string(c.x) + ", " + std::to_string(c.y) + "]"; };
  std::ostringstream o;
  if (!w.generated.empty()) o << "# Generated: " << w.generated << "\n";
  o << "map: " << map_file << "\ncell_size: " << num(w.map.resolution) << "\nwall_height: " << num(w.wall_height)
    << "\nstart: {cell: " << cell(w.start) << ", yaw: " << num(w.start_yaw) << "}\ngoal: {cell: " << cell(w.goal)
    << "}\ngoal_radius: " << num(w.goal_radius) << "\nmax_steps: " << w.max_steps << "\n";
  if (w.time_limit_s > 0) o << "time_limit_s: " << num(w.time_limit_s) << "\n";
  if (!robot_ref.empty()) o << "robot: " << robot_ref << "\n";
  o << "physics: {rate_hz: " << num(1.0 / w.physics_dt) << ", control_dt: " << num(w.control_dt) << "}\n";
  if (!w.dynamic_obstacles.empty()) {
    o << "dynamic_obstacles:\n";
    for (const auto& d : w.dynamic_obstacles) {
      o << "  - {radius: " << num(d.radius) << ", speed_ratio: " << num(d.speed_ratio) << ", height: " << num(d.height)
        << ", loop: " << (d.loop ? "true" : "false") << ", waypoints: [";
      for (std::size_t i = 0; i < d.waypoints.size(); ++i) o << (i ? ", " : "") << cell(d.waypoints[i]);
      o << "]}\n";
    }
  }
  return o.str();
}

std::vector<std::string> read_world_list(const std::string& file) {
  std::istringstream in(read_text_file(file));
  std::vector<std::string> out;
  std::string line;
  const fs::path dir = fs::path(file).parent_path();
  for (int n = 1; std::getline(in, line); ++n) {
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ' || line.back() == '\t')) line.pop_back();
    const auto a = line.find_first_not_of(" \t");
    if (a == std::string::npos || line[a] == '#') continue;
    line = line.substr(a);
    const fs::path p = fs::path(line).is_relative() ? dir / line : fs::path(line);
    if (!input_exists(p)) throw InputError(file + ": line " + std::to_string(n) + ": file not found: " + p.string());
    if (input_is_directory(p)) throw InputError(file + ": line " + std::to_string(n) + ": " + p.string() + " is a folder, not a world file");
    if (out.size() >= kMaxWorldList) throw InputError(file + ": more than " + std::to_string(kMaxWorldList) + " worlds");
    out.push_back(line);
  }
  if (out.empty()) throw InputError(file + ": the world list names no world");
  return out;
}

std::vector<std::string> folder_worlds(const std::string& dir) {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& f : fs::directory_iterator(dir, ec))
    if (f.path().extension() == ".yaml") names.push_back(f.path().filename().string());
  if (ec) throw InputError(dir + ": " + ec.message());
  if (names.empty()) throw InputError("the folder " + dir + " has no .yaml world files");
  std::sort(names.begin(), names.end());
  return names;
}

std::vector<std::string> expand_world_arg(const std::string& path) {
  std::vector<std::string> out;
  if (input_is_directory(path)) {
    for (const auto& n : folder_worlds(path)) out.push_back((fs::path(path) / n).string());
  } else if (fs::path(path).extension() == ".txt") {
    const fs::path dir = fs::path(path).parent_path();
    for (const auto& e : read_world_list(path)) out.push_back(fs::path(e).is_relative() ? (dir / e).string() : e);
  } else {
    out.push_back(path);
  }
  return out;
}

}  // namespace rlnav
