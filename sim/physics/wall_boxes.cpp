#include "sim/physics/wall_boxes.hpp"

namespace rlnav {

std::vector<CellRect> merge_blocked_cells(const GridMap& map, bool unknown_blocks) {
  const int W = map.width, H = map.height;
  std::vector<char> todo(static_cast<std::size_t>(W) * H, 0);
  for (int i = 0; i < W * H; ++i) {
    const Cell c = map.cells[static_cast<std::size_t>(i)];
    todo[static_cast<std::size_t>(i)] = c == Cell::Occupied || (unknown_blocks && c == Cell::Unknown);
  }
  auto at = [&](int x, int y) -> char& { return todo[static_cast<std::size_t>(y) * W + x]; };
  std::vector<CellRect> out;
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      if (!at(x, y)) continue;
      int w = 1;
      while (x + w < W && at(x + w, y)) ++w;
      int h = 1;
      for (bool grow = true; grow && y + h < H; ) {
        for (int k = 0; k < w; ++k)
          if (!at(x + k, y + h)) {
            grow = false;
            break;
          }
        if (grow) ++h;
      }
      for (int j = 0; j < h; ++j)
        for (int k = 0; k < w; ++k) at(x + k, y + j) = 0;
      out.push_back({x, y, w, h});
    }
  return out;
}

}  // namespace rlnav
