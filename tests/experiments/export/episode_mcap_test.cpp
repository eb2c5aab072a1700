#include "experiments/export/episode_mcap.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>

#include "core/error.hpp"
#include "core/fs.hpp"
#include "sim/env/checked_env.hpp"
#include "sim/env/robot_env.hpp"
#include "test_util.hpp"

namespace rlnav::exp {
namespace {

namespace fs = std::filesystem;

// A physics episode in a room with a moving obstacle, recorded as the run loop records it (the
// filter on, so some commands are replaced), then saved and read back.
EpisodeRecord physics_episode(const fs::path& d, int steps, bool lidar) {
  std::string rows;
  for (int y = 0; y < 12; ++y) rows += (y == 0 || y == 11) ? std::string(20, '#') + "\n" : "#" + std::string(18, '.') + "#\n";
  test::write(d / "room.txt", rows);
  const std::string w = test::write(
      d / "room.yaml", "map: room.txt\ncell_size: 0.25\nstart: {cell: [2, 5], yaw: 0}\ngoal: {cell: [16, 6]}\ntime_limit_s: 60\n"
                       "robot: " + test::source_dir() + "/robots/turtlebot3_burger/turtlebot3_burger.urdf\n"
                       "dynamic_obstacles:\n  - {radius: 0.1, speed_ratio: 0.5, waypoints: [[9, 2], [9, 9]]}\n");
  RobotEnvConfig c;
  c.filter = true;
  CheckedEnv env(std::make_unique<RobotEnv>(std::vector<Scenario>{load_scenario(w)}, c));
  Recorder rec(lidar);
  env.reset(3);
  rec.begin(env, 7, "eval");
  for (int k = 0; k < steps && !env.done(); ++k) {
    const EnvAction a{-1, {1.0f, k < 10 ? 0.0f : 0.3f}};
    rec.step(env, env.step(a), &a);
  }
  fs::create_directories(d / "rec");
  const std::string f = (d / "rec" / "eval_000007.json").string();
  save_record(f, rec.record());
  return load_record(f);
}

TEST(EpisodeMcap, ARecordingKeepsItsPhysicsExtras) {
  const auto d = test::temp_dir();
  const EpisodeRecord r = physics_episode(d, 40, false);
  ASSERT_EQ(r.steps(), 40);
  ASSERT_EQ(r.ekf_poses.size(), 41u);
  ASSERT_EQ(r.proposed.size(), 40u);
  ASSERT_EQ(r.sonar.size(), 41u);
  EXPECT_EQ(r.sonar_frames.size(), r.sonar[0].size());
  EXPECT_FALSE(r.route.empty());
  // Full speed ahead was proposed every step; what was executed is the drive's (and filter's) answer.
  EXPECT_NEAR(r.proposed[0][0], 0.22, 1e-9);
  EXPECT_LT(r.actions[0][0], 0.22);
  // The estimate stays near ground truth over 4 s, but is its own.
  const double drift = std::hypot(r.ekf_poses.back().x - r.robot_poses.back().x, r.ekf_poses.back().y - r.robot_poses.back().y);
  EXPECT_LT(drift, 0.1);
  EXPECT_NE(r.ekf_poses.back().x, r.robot_poses.back().x);
}

// Every channel a Foxglove user needs, read back by @mcap/core and every message valid against the
// published @foxglove/schemas (ours against the schemas in the file).
TEST(EpisodeMcap, FoxgloveSchemasAndEveryRecordReadBack) {
  const test::NodeReaders nr = test::node_readers("@mcap/core");
  if (nr.skip) GTEST_SKIP() << nr.missing;
  ASSERT_EQ(nr.missing, "");
  for (bool lidar : {false, true}) {
    const auto d = test::temp_dir();
    const EpisodeRecord r = physics_episode(d, 60, lidar);
    const int n = r.steps();
    write_file_atomic(d / "e.mcap", episode_mcap(r, "test"));
    const std::string out = test::capture("node " + (nr.dir / "mcap_check.js").string() + " " + (d / "e.mcap").string());
    const auto j = nlohmann::json::parse(out);
    EXPECT_EQ(j["invalid"].size(), 0u) << out;
    const auto& t = j["topics"];
    EXPECT_EQ(t["/map"], 1);
    EXPECT_EQ(t["/route"], 1);
    EXPECT_EQ(t["/tf"], 5 * (n + 1));
    EXPECT_EQ(t["/scan"], n + 1);
    EXPECT_EQ(t["/scene"], n + 1);
    EXPECT_EQ(t["/sonar"], n + 1);
    EXPECT_EQ(t["/command"], n);
    EXPECT_EQ(t["/reward"], n);
    EXPECT_EQ(t["/outcome"], 1);
    EXPECT_EQ(t["/path"], n / 10 + 1 + (n % 10 != 0)) << out;  // every tenth pose and the last
    EXPECT_EQ(j["schemas"]["/map"], "foxglove.Grid");
    EXPECT_EQ(j["schemas"]["/tf"], "foxglove.FrameTransform");
    EXPECT_EQ(j["schemas"]["/scan"], "foxglove.LaserScan");
    EXPECT_EQ(j["schemas"]["/scene"], "foxglove.SceneUpdate");
    EXPECT_EQ(j["schemas"]["/path"], "foxglove.PosesInFrame");
    EXPECT_EQ(j["messages"], j["stream_messages"]);
  }
}

// The scan cast at export equals the one the Recorder cast (both noise-free from the true pose;
// the recorded one rounded to 1 mm on saving, and cast at export from the saved poses, rounded to
// 0.1 mm and 0.1 mrad: 0.35 mm at 3.5 m); a grid recording is refused.
TEST(EpisodeMcap, ScansCastAtExportAreTheRecordedOnes) {
  const test::NodeReaders nr = test::node_readers("@mcap/core");
  if (nr.skip) GTEST_SKIP() << nr.missing;
  ASSERT_EQ(nr.missing, "");
  const auto d = test::temp_dir();
  EpisodeRecord with = physics_episode(d, 20, true);
  EpisodeRecord without = with;
  without.has_lidar = false;
  without.ranges.clear();
  write_file_atomic(d / "a.mcap", episode_mcap(with, "a"));
  write_file_atomic(d / "b.mcap", episode_mcap(without, "b"));
  auto scans = [&](const char* f) {
    return nlohmann::json::parse(test::capture("node " + (nr.dir / "mcap_check.js").string() + " " + (d / f).string() + " /scan"))["dump"];
  };
  const auto a = scans("a.mcap"), b = scans("b.mcap");
  ASSERT_EQ(a.size(), 21u);
  ASSERT_EQ(b.size(), 21u);
  int returns = 0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    ASSERT_EQ(a[k]["ranges"].size(), 360u);
    EXPECT_NEAR(a[k]["start_angle"].get<double>(), b[k]["start_angle"].get<double>(), 1e-9);
    for (std::size_t i = 0; i < 360; ++i) {
      EXPECT_NEAR(a[k]["ranges"][i].get<double>(), b[k]["ranges"][i].get<double>(), 1.5e-3) << k << " " << i;
      returns += a[k]["ranges"][i].get<double>() > 0;
    }
  }
  EXPECT_GT(returns, 1000);
  EpisodeRecord grid = with;
  grid.tier = Tier::Grid;
  EXPECT_THROW(episode_mcap(grid, "g"), InputError);
}

}  // namespace
}  // namespace rlnav::exp
