#pragma once
// 8-bit RGB images, rows top to bottom, and PNG files through libpng.
#include <cstdint>
#include <string>
#include <vector>

namespace rlnav {

struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;  // width * height * 3, row 0 at the top

  Image() = default;
  Image(int w, int h) : width(w), height(h), rgb(static_cast<std::size_t>(w) * h * 3, 0) {}
  const std::uint8_t* at(int x, int y) const { return &rgb[(static_cast<std::size_t>(y) * width + x) * 3]; }
  std::uint8_t* at(int x, int y) { return &rgb[(static_cast<std::size_t>(y) * width + x) * 3]; }
  friend bool operator==(const Image&, const Image&) = default;
};

// Written atomically (temp file, fsync, rename). std::runtime_error on an I/O failure.
void write_png(const std::string& file, const Image& img);
// Any PNG, converted to 8-bit RGB; InputError naming the file when it is not one.
Image read_png(const std::string& file);

}  // namespace rlnav
