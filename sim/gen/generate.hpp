#pragma once
// Procedural worlds (docs/worlds.md#generators): cave, rooms, maze, pillars and corridor maps with
// a start and goal far apart along the route and optional moving obstacles across it. A world is
// a pure function of (kind, size, parameters, seed), and navigable for the footprint it was asked for.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "sim/world/grid_map.hpp"
#include "sim/world/world.hpp"

namespace rlnav {

// One parameter of a generator: its range, its default, and whether it counts something.
struct GenParam {
  std::string name;
  double lo, hi, value;
  bool integer;
  std::string doc;
};
// The kinds, in order; each with its own parameters followed by the common ones.
const std::vector<std::string>& generator_kinds();
// InputError naming the kind (with the closest known one) when there is no such generator.
std::vector<GenParam> generator_params(const std::string& kind);

struct GenRequest {
  std::string kind;
  int width = 30, height = 30;  // cells, border walls included
  double cell_m = 0.25;
  std::map<std::string, double> set;  // parameters that differ from the defaults
  // The robot the world must admit: routes are planned on the map inflated by inflate_m (the
  // footprint's radius and the planner's clearance), the time limit from the top speed.
  double inflate_m = 0.16;
  double top_speed_mps = 0.22;
};
// Checks the request: sizes, every key known to the kind and in range (InputError naming it).
void validate(const GenRequest& r);

struct GeneratedWorld {
  GridMap map;  // its start and goal set
  double start_yaw = 0;
  std::vector<DynamicObstacleSpec> moving;
  std::vector<CellXY> route;  // A* on the inflated map, start first
  double route_m = 0;         // its length
  double time_limit_s = 0;
  int max_steps = 0;
  int attempts = 0;  // layouts drawn before one was navigable
  std::map<std::string, double> params;  // every parameter's value
};
// Deterministic in (request, seed). Throws InputError when 200 layouts in a row are not
// navigable (the parameters leave no room for the footprint).
GeneratedWorld generate_world(const GenRequest& r, std::uint64_t seed);

// What world_yaml writes that the generator does not decide: the goal disc's radius, and the
// formats of the start's yaw and of the other numbers (csv_number's), which a world built in
// memory must round to as well (mix_world) to be the written one.
inline constexpr double kGeneratedGoalRadiusM = 0.2;
inline constexpr const char* kGeneratedYawFormat = "%.6f";
inline constexpr const char* kGeneratedNumberFormat = "%.9g";
// The world file naming map_file (an ASCII map, ascii_map).
std::string world_yaml(const GeneratedWorld& g, const GenRequest& r, std::uint64_t seed, const std::string& map_file,
                       const std::string& robot);

}  // namespace rlnav
