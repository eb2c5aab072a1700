#pragma once
// A small overlay text: our own 5x7 bitmap glyphs (digits, letters drawn upper case, a few
// signs) blitted into an image, so overlays are identical on every machine.
#include <string>

#include "sim/render/image.hpp"

namespace rlnav {

// Draws `text` with its top-left corner at (x, y), each glyph pixel a scale x scale block, on a
// dark backing box for contrast. Characters without a glyph draw as '?'. Clipped to the image.
void draw_text(Image& img, int x, int y, const std::string& text, int scale = 2);
// Width and height in pixels that draw_text covers (backing box included).
std::pair<int, int> text_size(const std::string& text, int scale = 2);

}  // namespace rlnav
