#include "experiments/media/frames.hpp"

#include <gtest/gtest.h>

#include "experiments/run/recording.hpp"
#include "sim/env/grid_env.hpp"
#include "sim/sensors/sensors.hpp"
#include "test_util.hpp"

namespace rlnav::exp {
namespace {

namespace fs = std::filesystem;

// A recorded grid episode as frames: one per pose, one shared trail, the overlay's text.
TEST(Frames, AGridEpisodeGivesAFramePerPoseWithOneSharedTrail) {
  const fs::path d = test::temp_dir();
  test::write(d / "maze.txt", "S.#....\n..#.##.\n..#..#.\n.....#G\n");
  const std::string world = test::write(d / "maze.yaml", "map: maze.txt\ncell_size: 0.25\nmax_steps: 60\n");
  GridEnv env(load_world(world));
  Recorder rec(true, load_sensor_config(world).lidar);
  env.reset(3);
  rec.begin(env, 7, "eval");
  for (int m : {0, 6, 6, 6}) {
    const TimeStep st = env.step(m);
    rec.step(env, st);
  }
  const auto frames = to_frames(rec.record());
  ASSERT_EQ(frames.size(), 5u);
  EXPECT_EQ(frames[4].trail_size(), 5u);
  EXPECT_EQ(frames[2].trail_size(), 3u);
  // One trail for the episode, not a copy per frame (a long drive grew as its length squared).
  EXPECT_EQ(frames[0].shared_trail.get(), frames[4].shared_trail.get());
  EXPECT_TRUE(frames[4].trail.empty());
  EXPECT_NE(frames[2].text.find("STEP 2/4"), std::string::npos);
  EXPECT_TRUE(frames[0].has_lidar);
  EXPECT_TRUE(to_frames(rec.record(), false)[2].text.empty());
}

// A checkpoint's film is named by the episode whose policy it drives (a kept policy read as the
// last episode's).
TEST(Frames, APolicysFilmNamesTheEpisodeOfThePolicy) {
  EpisodeRecord r;
  r.robot_poses = {{0.125, 0.125, 0}, {0.375, 0.125, 0}};
  r.obstacles = {{}, {}};
  r.actions = {{0}};
  r.rewards = {-0.1};
  r.fps = 5;
  r.kind = "kept policy";
  r.episode = 180;
  EXPECT_NE(to_frames(r)[1].text.find("kept policy OF EPISODE 180  STEP 1/1"), std::string::npos) << to_frames(r)[1].text;
  r.kind = "eval";
  EXPECT_NE(to_frames(r)[1].text.find("eval 180  STEP 1/1"), std::string::npos) << to_frames(r)[1].text;
}

TEST(Frames, AnEpisodeOfNoStepsIsOneFrame) {
  EpisodeRecord r;
  r.robot_poses = {{0.125, 0.125, 0}};
  r.obstacles = {{}};
  EXPECT_EQ(to_frames(r, true).size(), 1u);
}

}  // namespace
}  // namespace rlnav::exp
