#include "sim/render/text.hpp"

#include <gtest/gtest.h>

namespace rlnav {
namespace {

int changed(const Image& a, const Image& b, int x0, int y0, int x1, int y1) {
  int n = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) n += a.at(x, y)[0] != b.at(x, y)[0];
  return n;
}

TEST(Text, DrawsInsideItsBoxOnly) {
  Image blank(200, 60), img(200, 60);
  for (auto& v : blank.rgb) v = 128;
  img = blank;
  draw_text(img, 10, 5, "STEP 12", 2);
  const auto [w, h] = text_size("STEP 12", 2);
  EXPECT_EQ(w, (7 * 6 - 1 + 4) * 2);
  EXPECT_EQ(h, (7 + 4) * 2);
  EXPECT_EQ(changed(blank, img, 0, 0, 200, 60), changed(blank, img, 10, 5, 10 + w, 5 + h));
  EXPECT_EQ(changed(blank, img, 10, 5, 10 + w, 5 + h), w * h);  // backing box everywhere inside
  // Ink: bright pixels exist and differ between strings.
  Image other = blank;
  draw_text(other, 10, 5, "STEP 13", 2);
  EXPECT_GT(changed(img, other, 0, 0, 200, 60), 0);
}

TEST(Text, LowerCaseDrawsAsUpperAndUnknownAsQuestionMark) {
  Image a(80, 30), b(80, 30), c(80, 30), q(80, 30);
  draw_text(a, 0, 0, "goal", 1);
  draw_text(b, 0, 0, "GOAL", 1);
  EXPECT_EQ(a, b);
  draw_text(c, 0, 0, "#", 1);
  draw_text(q, 0, 0, "?", 1);
  EXPECT_EQ(c, q);
}

TEST(Text, ClipsAtTheImageEdge) {
  Image img(20, 10);
  draw_text(img, 15, 5, "LONG TEXT", 3);  // must not write outside
  draw_text(img, -40, -40, "X", 2);
  SUCCEED();
}

}  // namespace
}  // namespace rlnav
