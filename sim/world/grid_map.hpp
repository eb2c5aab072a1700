#pragma once
// Occupancy grids from ASCII or ROS map_server files (docs/formats.md#maps).
// Cell (x, y): x = column from the left, y = row from the bottom; the last text line / image row is y = 0.
#include <algorithm>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace rlnav {

enum class Cell : std::uint8_t { Free = 0, Occupied = 1, Unknown = 2 };

struct CellXY {
  int x = 0;
  int y = 0;
  friend bool operator==(const CellXY&, const CellXY&) = default;
};

// The farthest a map_server map's origin may lie from 0 (m): kilometres beyond any real map.
inline constexpr double kMaxOriginM = 1e6;

struct GridMap {
  std::string source;            // file it came from, for messages
  int width = 0;                 // cells
  int height = 0;                // cells
  double resolution = 1.0;       // metres per cell
  double origin_x = 0.0;         // metres: world position of cell (0, 0)'s lower-left corner
  double origin_y = 0.0;
  double origin_yaw = 0.0;       // rad, as map_server records it (rlnav requires 0)
  std::vector<Cell> cells;       // row-major from y = 0 upwards: index = y * width + x
  std::optional<CellXY> start;   // ASCII 'S'
  std::optional<CellXY> goal;    // ASCII 'G'

  bool in_bounds(int x, int y) const { return x >= 0 && y >= 0 && x < width && y < height; }
  bool in_bounds(CellXY c) const { return in_bounds(c.x, c.y); }
  Cell at(int x, int y) const { return cells[static_cast<std::size_t>(y) * width + x]; }
  // Traversable: in bounds and free (unknown is not traversable).
  bool free(int x, int y) const { return in_bounds(x, y) && at(x, y) == Cell::Free; }
  bool free(CellXY c) const { return free(c.x, c.y); }
  int index(CellXY c) const { return c.y * width + c.x; }
  CellXY cell_of(int index) const { return {index % width, index / width}; }
  std::size_t count(Cell kind) const;
  // Cell centre in metres (REP-103 world frame).
  double center_x(int x) const { return origin_x + (x + 0.5) * resolution; }
  double center_y(int y) const { return origin_y + (y + 0.5) * resolution; }
  // Cell containing a world point; may be out of bounds.
  CellXY cell_at(double wx, double wy) const;
  // The offset (>= 0 per axis) from a world point to the square of cell (cx, cy); 0 inside it.
  void offset_to_cell(double wx, double wy, int cx, int cy, double& dx, double& dy) const {
    const double x0 = origin_x + cx * resolution, y0 = origin_y + cy * resolution;
    dx = std::max({x0 - wx, 0.0, wx - (x0 + resolution)});
    dy = std::max({y0 - wy, 0.0, wy - (y0 + resolution)});
  }
};

// Limits for every map (docs/formats.md#limits): what a 2-D navigation study needs, and what keeps a
// file from making the tool allocate without bound.
inline constexpr long long kMaxMapSide = 16384;        // cells
inline constexpr long long kMaxMapCells = 50'000'000;  // width x height
inline constexpr double kMinCellSize = 0.001, kMaxCellSize = 1000;  // metres per cell (cell_size, resolution)

// ASCII grid: '#' occupied, '.' free, 'S' start, 'G' goal; ';' comment lines. Resolution 1, origin 0.
GridMap load_ascii_map(const std::string& file);
GridMap parse_ascii_map(const std::string& text, const std::string& source);
// The map as ASCII ('#', '.'; the top text line is the top row): what parse_ascii_map reads back.
std::string ascii_map(const GridMap& m);
// ROS map_server YAML + PGM (P5 or P2), trinary mode.
GridMap load_ros_map(const std::string& yaml_file);
// By extension: .txt -> ASCII, .yaml/.yml -> ROS.
GridMap load_map(const std::string& file);

}  // namespace rlnav
