#include "sim/render/video.hpp"

#include <gtest/gtest.h>

#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <vector>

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

// A video gets the mode any new file gets (it was 0600, from its temp file, whatever the umask).
TEST(Video, AVideoHasTheUmasksMode) {
  NEED_FFMPEG();
  const mode_t was = ::umask(022);
  const std::string f = (test::temp_dir() / "m.mp4").string();
  {
    Mp4Writer w(f, 64, 64, 10);
    w.write(frame(64, 64, 0));
    w.close();
  }
  ::umask(was);
  struct stat st {};
  ASSERT_EQ(::stat(f.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0644u);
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

// The files in a folder, by name.
std::vector<std::string> files_in(const std::filesystem::path& d) {
  std::vector<std::string> out;
  for (const auto& e : std::filesystem::directory_iterator(d)) out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

TEST(Video, AnFfmpegThatFailsIsReportedWithItsMessageAndLeavesNoFile) {
  const auto d = test::temp_dir();
  const std::string fake = test::write(d / "ffmpeg", "#!/bin/sh\necho 'boom: no encoder' >&2\ncat >/dev/null\nexit 1\n");
  std::filesystem::permissions(fake, std::filesystem::perms::owner_all);
  ::setenv("RLNAV_FFMPEG", fake.c_str(), 1);
  std::filesystem::create_directories(d / "out");
  try {
    Mp4Writer w((d / "out" / "v.mp4").string(), 160, 96, 10);
    for (int k = 0; k < 3; ++k) w.write(frame(160, 96, k));
    w.close();
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("ffmpeg failed: boom: no encoder"), std::string::npos) << e.what();
  }
  ::unsetenv("RLNAV_FFMPEG");
  EXPECT_TRUE(files_in(d / "out").empty());  // neither the video nor a temp file
}

// A full disk: ffmpeg 5.1 prints "Error writing trailer" and exits 0 with a file cut short. The
// file size limit (RLIMIT_FSIZE, SIGXFSZ ignored: writes fail with EFBIG) stands in for it.
TEST(Video, AFullDiskIsAnErrorAndKeepsThePreviousVideo) {
  NEED_FFMPEG();
  const auto d = test::temp_dir();
  const std::string f = test::write(d / "v.mp4", "the previous video");
  std::vector<Image> frames;
  std::uint32_t x = 12345;
  for (int k = 0; k < 20; ++k) {
    Image img(160, 96);
    for (auto& b : img.rgb) b = static_cast<std::uint8_t>((x = x * 1664525u + 1013904223u) >> 24);  // noise: no compression
    frames.push_back(std::move(img));
  }
  struct rlimit old {};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &old), 0);
  const auto old_handler = ::signal(SIGXFSZ, SIG_IGN);
  struct rlimit lim = old;
  lim.rlim_cur = 64 * 1024;
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &lim), 0);
  std::string error;
  try {
    Mp4Writer w(f, 160, 96, 10);
    for (const Image& img : frames) w.write(img);
    w.close();
  } catch (const std::runtime_error& e) {
    error = e.what();
  }
  ::setrlimit(RLIMIT_FSIZE, &old);
  ::signal(SIGXFSZ, old_handler);
  EXPECT_NE(error.find("v.mp4: ffmpeg failed"), std::string::npos) << error;
  EXPECT_EQ(test::read(f), "the previous video");
  EXPECT_EQ(files_in(d), std::vector<std::string>{"v.mp4"});
}

TEST(Video, ABrokenMp4IsRecognised) {
  NEED_FFMPEG();
  const auto d = test::temp_dir();
  const std::string f = (d / "v.mp4").string();
  Mp4Writer w(f, 160, 96, 10);
  for (int k = 0; k < 5; ++k) w.write(frame(160, 96, k));
  w.close();
  EXPECT_NO_THROW(check_mp4(f));
  const std::string whole = test::read(f);
  const std::string cut = test::write(d / "cut.mp4", whole.substr(0, whole.size() - 100));
  EXPECT_THROW(check_mp4(cut), std::runtime_error);
  // ftyp, free and an mdat that says "to the end" but no moov: what a full disk left (above).
  const std::string no_moov = test::write(d / "no_moov.mp4", whole.substr(0, 32) + std::string("\0\0\0\x08" "free\0\0\0\0mdat", 16));
  EXPECT_THROW(check_mp4(no_moov), std::runtime_error);
  EXPECT_THROW(check_mp4(test::write(d / "empty.mp4", "")), std::runtime_error);
}

// Checked before any frame is drawn; files the writer did not create are left alone.
TEST(Video, OutputPathsAreCheckedFirstAndOtherFilesLeftAlone) {
  const auto d = test::temp_dir();
  auto message = [](const std::string& f) {
    try {
      Mp4Writer w(f, 160, 96, 10);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message((d / "plot.png").string()).find("plot.png: the file name must end in .mp4"), std::string::npos);
  std::filesystem::create_directories(d / "taken.mp4");
  EXPECT_NE(message((d / "taken.mp4").string()).find("is a folder"), std::string::npos);
  test::write(d / "file", "x");
  EXPECT_NE(message((d / "file" / "v.mp4").string()).find("cannot create its folder"), std::string::npos);
  EXPECT_THROW(require_writable_output((d / "a.mp4").string(), ".png"), InputError);
  EXPECT_NO_THROW(require_writable_output((d / "new" / "A.PNG").string(), ".png"));
  if (find_ffmpeg().empty()) return;
  const std::string log = test::write(d / "v.mp4.ffmpeg.log", "the user's own notes");
  Mp4Writer w((d / "v.mp4").string(), 160, 96, 10);
  for (int k = 0; k < 3; ++k) w.write(frame(160, 96, k));
  w.close();
  EXPECT_EQ(test::read(log), "the user's own notes");
}

}  // namespace
}  // namespace rlnav
