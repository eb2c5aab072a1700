#include "sim/render/video.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>

#include "core/error.hpp"
#include "test_util.hpp"

namespace rlnav {
namespace {

// A frame with a moving square on a gradient.
Image frame(int w, int h, int k) {
  Image img(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      std::uint8_t* p = img.at(x, y);
      p[0] = static_cast<std::uint8_t>(x * 255 / w);
      p[1] = static_cast<std::uint8_t>(y * 255 / h);
      p[2] = 90;
      if (x >= 10 + 4 * k && x < 40 + 4 * k && y >= 20 && y < 50) p[0] = p[1] = p[2] = 250;
    }
  return img;
}

#define NEED_FFMPEG()                                                                   \
  if (find_ffmpeg().empty() || find_on_path("ffprobe").empty()) GTEST_SKIP() << "no ffmpeg/ffprobe on PATH"

TEST(Video, Mp4HasTheSizeAndFrameCountAsked) {
  NEED_FFMPEG();
  const std::string f = (test::temp_dir() / "sub" / "v.mp4").string();
  Mp4Writer w(f, 160, 96, 10);
  for (int k = 0; k < 17; ++k) w.write(frame(160, 96, k));
  w.close();
  EXPECT_EQ(w.frames(), 17);
  EXPECT_EQ(test::probe_video(f), "h264,160,96,yuv420p,17\n");
}

TEST(Video, FirstFrameMatchesWhatWasWritten) {
  NEED_FFMPEG();
  const auto d = test::temp_dir();
  const std::string f = (d / "v.mp4").string(), png = (d / "first.png").string();
  Mp4Writer w(f, 160, 96, 5);
  const Image first = frame(160, 96, 0);
  w.write(first);
  for (int k = 1; k < 5; ++k) w.write(frame(160, 96, k));
  w.close();
  ASSERT_EQ(std::system(("ffmpeg -v error -y -i '" + f + "' -frames:v 1 '" + png + "'").c_str()), 0);
  const Image back = read_png(png);
  ASSERT_EQ(back.width, 160);
  ASSERT_EQ(back.height, 96);
  double err = 0;
  for (std::size_t i = 0; i < back.rgb.size(); ++i) err += std::abs(back.rgb[i] - first.rgb[i]);
  err /= static_cast<double>(back.rgb.size());
  EXPECT_LT(err, 3.0);  // yuv420p and H.264 at crf 18 are lossy, but only just
  // And the square is where it was: bright at its centre, not beside it.
  EXPECT_GT(back.at(25, 35)[2], 200);
  EXPECT_LT(back.at(60, 35)[2], 140);
}

TEST(Video, OddSizeAndMissingFfmpegAreInputErrors) {
  const auto d = test::temp_dir();
  EXPECT_THROW(Mp4Writer((d / "a.mp4").string(), 161, 96, 10), InputError);
  EXPECT_THROW(Mp4Writer((d / "a.mp4").string(), 160, 96, 0), InputError);
  ::setenv("RLNAV_FFMPEG", "/nonexistent/ffmpeg", 1);
  try {
    Mp4Writer w((d / "b.mp4").string(), 160, 96, 10);
    ADD_FAILURE() << "no error without ffmpeg";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("ffmpeg not found"), std::string::npos);
  }
  ::unsetenv("RLNAV_FFMPEG");
}

TEST(Video, AnFfmpegThatFailsIsReportedWithItsMessage) {
  NEED_FFMPEG();
  // A folder where the file should be: ffmpeg cannot open it for writing.
  const auto d = test::temp_dir();
  std::filesystem::create_directories(d / "taken.mp4");
  try {
    Mp4Writer w((d / "taken.mp4").string(), 160, 96, 10);
    for (int k = 0; k < 3; ++k) w.write(frame(160, 96, k));
    w.close();
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("ffmpeg"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace rlnav
