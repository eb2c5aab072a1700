#pragma once
// Shared by the rendering tests: pixel colour comparisons and a small known world.
#include <gtest/gtest.h>

#include <cstdlib>
#include <memory>
#include <string>

#include "sim/render/image.hpp"
#include "sim/render/scene.hpp"
#include "sim/world/world.hpp"
#include "../sim_test_util.hpp"

namespace rlnav::test {

// Largest channel difference between a pixel and a colour.
inline int colour_distance(const Image& img, int x, int y, const Eigen::Vector3f& rgb) {
  const auto want = to_rgb8(rgb);
  const std::uint8_t* p = img.at(x, y);
  int d = 0;
  for (int c = 0; c < 3; ++c) d = std::max(d, std::abs(p[c] - want[static_cast<std::size_t>(c)]));
  return d;
}

inline std::string pixel_str(const Image& img, int x, int y) {
  const std::uint8_t* p = img.at(x, y);
  return "(" + std::to_string(p[0]) + ", " + std::to_string(p[1]) + ", " + std::to_string(p[2]) + ") at " +
         std::to_string(x) + "," + std::to_string(y);
}

// Pixel at a world point, rounded to the pixel that contains it.
inline std::pair<int, int> pixel_at(const Eigen::Matrix4f& vp, const Eigen::Vector3d& p, int w, int h) {
  const Eigen::Vector2d q = project(vp, p, w, h);
  return {static_cast<int>(std::floor(q.x())), static_cast<int>(std::floor(q.y()))};
}

// A 12 x 10 room of 0.5 m cells with a 2 x 2 block at cells (7..8, 3..4) and one obstacle.
inline std::shared_ptr<const World> render_room(const std::string& robot_line = "") {
  const auto d = temp_dir();
  std::string rows = room_text(12, 10);
  for (int y : {3, 4})
    for (int x : {7, 8}) rows[static_cast<std::size_t>((9 - y) * 13 + x)] = '#';
  write(d / "room.txt", rows);
  return load_world(write(d / "room.yaml", "map: room.txt\ncell_size: 0.5\nwall_height: 0.5\n"
                                           "start: {cell: [2, 2], yaw: 0}\ngoal: {cell: [9, 7]}\n" + robot_line +
                                           "dynamic_obstacles:\n  - {radius: 0.2, speed_ratio: 0.5, waypoints: [[3, 7], [5, 7]]}\n"));
}

}  // namespace rlnav::test
