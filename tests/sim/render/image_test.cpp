#include "sim/render/image.hpp"

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "test_util.hpp"

namespace rlnav {
namespace {

TEST(Image, PngRoundTripKeepsEveryPixelAndTheRowOrder) {
  Image img(7, 4);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 7; ++x) {
      std::uint8_t* p = img.at(x, y);
      p[0] = static_cast<std::uint8_t>(x * 30);
      p[1] = static_cast<std::uint8_t>(y * 60);
      p[2] = static_cast<std::uint8_t>(x * y);
    }
  const std::string f = (test::temp_dir() / "a.png").string();
  write_png(f, img);
  const Image back = read_png(f);
  EXPECT_EQ(back.width, 7);
  EXPECT_EQ(back.height, 4);
  EXPECT_EQ(back, img);
  EXPECT_EQ(back.at(0, 3)[1], 180);  // row 3 is the bottom row
}

TEST(Image, NotAPngIsInputErrorNamingTheFile) {
  const auto d = test::temp_dir();
  const std::string f = test::write(d / "x.png", "hello");
  try {
    read_png(f);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("x.png"), std::string::npos);
  }
  EXPECT_THROW(read_png((d / "missing.png").string()), InputError);
}

}  // namespace
}  // namespace rlnav
