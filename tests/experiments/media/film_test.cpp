#include "experiments/media/film.hpp"

#include <gtest/gtest.h>

#include <cstdio>

#include "core/error.hpp"
#include "core/fs.hpp"
#include "sim/render/video.hpp"
#include "test_util.hpp"

namespace rlnav::exp {
namespace {

namespace fs = std::filesystem;

std::string paper30() { return test::source_dir() + "/worlds/paper30.yaml"; }

TEST(Film, DriveEpisodeFollowsThePhysicsAndRecordsLidar) {
  const EpisodeRecord r = drive_episode(paper30(), "", {}, 0.2, 0.0, 2.0, true);
  EXPECT_EQ(r.tier, Tier::Physics);
  EXPECT_EQ(r.steps(), 20);
  ASSERT_EQ(r.robot_poses.size(), 21u);
  EXPECT_NEAR(r.robot_poses.back().x - r.robot_poses.front().x, 0.37, 0.05);  // 0.2 m/s for 2 s, less the ramp
  EXPECT_NEAR(r.fps, 10.0, 1e-9);
  ASSERT_TRUE(r.has_lidar);
  EXPECT_EQ(r.ranges.front().size(), 360u);
  EXPECT_EQ(r.obstacles.front().size(), 1u);
  // Deterministic.
  const EpisodeRecord again = drive_episode(paper30(), "", {}, 0.2, 0.0, 2.0, true);
  EXPECT_DOUBLE_EQ(again.robot_poses.back().x, r.robot_poses.back().x);
  EXPECT_THROW(drive_episode(paper30(), "", {}, 0.2, 0.0, -1.0, false), InputError);
}

TEST(Film, FramesAreOnePerStepAndIdenticalWhenFilmedTwice) {
  const auto d = test::temp_dir();
  const EpisodeRecord r = drive_episode(paper30(), "", {}, 0.2, 0.5, 0.8, true);
  FilmOptions o;
  o.render.width = 160;
  o.render.height = 120;
  o.frames_dir = (d / "a").string();
  o.last_png = (d / "last.png").string();
  const FilmResult fa = film(r, o);
  EXPECT_EQ(fa.frames, 9);
  EXPECT_EQ(read_png(o.last_png), read_png((d / "a" / "frame_000008.png").string()));
  o.frames_dir = (d / "b").string();
  film(r, o);
  for (int i = 0; i < 9; ++i) {
    char n[32];
    std::snprintf(n, sizeof n, "frame_%06d.png", i);
    EXPECT_EQ(read_png((d / "a" / n).string()), read_png((d / "b" / n).string())) << n;
  }
  EXPECT_NE(read_png((d / "a" / "frame_000000.png").string()), read_png((d / "a" / "frame_000008.png").string()));
}

TEST(Film, Mp4AndPngsTogetherAgree) {
  if (find_ffmpeg().empty() || find_on_path("ffprobe").empty()) GTEST_SKIP() << "no ffmpeg/ffprobe on PATH";
  const auto d = test::temp_dir();
  const EpisodeRecord r = drive_episode(paper30(), "", {}, 0.2, 0.3, 1.2, false);
  FilmOptions o;
  o.render.width = 320;
  o.render.height = 240;
  o.render.camera = CameraKind::Chase;
  o.mp4 = (d / "v.mp4").string();
  o.frames_dir = (d / "f").string();
  EXPECT_EQ(film(r, o).frames, 13);
  EXPECT_EQ(test::probe_video(o.mp4), "h264,320,240,yuv420p,13\n");
  const std::string first = (d / "first.png").string();
  ASSERT_EQ(std::system(("ffmpeg -v error -y -i '" + o.mp4 + "' -frames:v 1 '" + first + "'").c_str()), 0);
  const Image a = read_png(first), b = read_png((d / "f" / "frame_000000.png").string());
  ASSERT_EQ(a.rgb.size(), b.rgb.size());
  double err = 0;
  for (std::size_t i = 0; i < a.rgb.size(); ++i) err += std::abs(a.rgb[i] - b.rgb[i]);
  EXPECT_LT(err / static_cast<double>(a.rgb.size()), 4.0);
}

TEST(Film, TheSameRecordingGivesTheSameMp4Bytes) {
  // x264 is deterministic unless told otherwise (--non-deterministic), threads included.
  if (find_ffmpeg().empty()) GTEST_SKIP() << "no ffmpeg on PATH";
  const auto d = test::temp_dir();
  const EpisodeRecord r = drive_episode(paper30(), "", {}, 0.2, -0.4, 1.0, true);
  FilmOptions o;
  o.render.width = 320;
  o.render.height = 240;
  o.mp4 = (d / "a.mp4").string();
  film(r, o);
  o.mp4 = (d / "b.mp4").string();
  film(r, o);
  EXPECT_EQ(read_text_file((d / "a.mp4").string()), read_text_file((d / "b.mp4").string()));
}

TEST(Film, NothingToWriteOrAMissingWorldAreInputErrors) {
  const EpisodeRecord r = drive_episode(paper30(), "", {}, 0.1, 0.0, 0.2, false);
  EXPECT_THROW(film(r, FilmOptions{}), InputError);
  EpisodeRecord moved = r;
  moved.world = "/nonexistent/world.yaml";
  FilmOptions o;
  o.frames_dir = (test::temp_dir() / "f").string();
  EXPECT_THROW(film(moved, o), InputError);
  // A recording that names no world says so (it printed "the recording's world  is not there").
  moved.world = "";
  try {
    film(moved, o);
    ADD_FAILURE() << "filmed without a world";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("names no world"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace rlnav::exp
