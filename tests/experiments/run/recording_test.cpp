#include "experiments/run/recording.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>
#include <sstream>

#include "core/error.hpp"
#include "core/fs.hpp"
#include "experiments/run/config.hpp"
#include "experiments/run/run.hpp"
#include "sim/env/randomize.hpp"
#include "sim/env/robot_env.hpp"
#include "sim/gen/mix.hpp"
#include "sim/world/yaml_reader.hpp"
#include "test_util.hpp"

namespace rlnav::exp {
namespace {

namespace fs = std::filesystem;

class RecordingTest : public ::testing::Test {
 protected:
  fs::path d;
  std::string world;
  void SetUp() override {
    d = test::temp_dir();
    test::write(d / "maze.txt", "S.#....\n..#.##.\n..#..#.\n.....#G\n");
    world = test::write(d / "maze.yaml", "map: maze.txt\ncell_size: 0.25\nmax_steps: 60\n"
                                         "dynamic_obstacles:\n  - {radius: 0.1, speed_ratio: 0.5, waypoints: [[3, 0], [3, 3]]}\n");
  }
  std::string config(int episodes, const std::string& record) {
    return test::write(d / "c.yaml", "world: maze.yaml\nseed: 1\nagent:\n  type: q_learning\n  alpha: 0.5\n"
                                     "  gamma: 0.95\n  epsilon: {schedule: fixed, value: 0.1}\ntrain:\n  episodes: " +
                                         std::to_string(episodes) + "\n" + record);
  }
};

TEST_F(RecordingTest, SaveAndLoadRoundTrip) {
  EpisodeRecord r;
  r.tier = Tier::Physics;
  r.kind = "drive";
  r.world = world;
  r.robot = "/x/robot.urdf";
  r.episode = 4;
  r.fps = 10;
  r.robot_poses = {{0.1, 0.2, 0.3}, {0.123456789, 0.2, -3.1}};
  r.obstacles = {{{1, 2, 0}}, {{1.5, 2, 0.5}}};
  r.actions = {{0.2, -0.1}};
  r.rewards = {-0.25};
  r.outcome = "wall";
  r.has_lidar = true;
  r.lidar_offset = {-0.03, 0, 0.17};
  r.angle_min = 0;
  r.angle_increment = M_PI;
  r.range_max = 3.5;
  r.ranges = {{1.0f, INFINITY}, {0.5f, 2.25f}};
  const std::string f = (d / "r.json").string();
  save_record(f, r);
  const EpisodeRecord b = load_record(f);
  EXPECT_EQ(b.tier, Tier::Physics);
  EXPECT_EQ(b.kind, "drive");
  EXPECT_EQ(b.robot, "/x/robot.urdf");
  EXPECT_EQ(b.episode, 4);
  ASSERT_EQ(b.robot_poses.size(), 2u);
  EXPECT_NEAR(b.robot_poses[1].x, 0.123456789, 1e-4);
  EXPECT_NEAR(b.robot_poses[1].yaw, -3.1, 1e-4);
  EXPECT_DOUBLE_EQ(b.obstacles[1][0].x, 1.5);
  EXPECT_DOUBLE_EQ(b.actions[0][1], -0.1);
  EXPECT_DOUBLE_EQ(b.total_return(), -0.25);
  EXPECT_EQ(b.outcome, "wall");
  ASSERT_TRUE(b.has_lidar);
  EXPECT_TRUE(std::isinf(b.ranges[0][1]));
  EXPECT_FLOAT_EQ(b.ranges[1][1], 2.25f);
  EXPECT_NEAR(b.lidar_offset.z(), 0.17, 1e-12);
  // Saving what was loaded gives the same bytes.
  save_record((d / "r2.json").string(), b);
  EXPECT_EQ(read_text_file(f), read_text_file((d / "r2.json").string()));
}

// A recording names its world and robot relative to its folder (inside the project or the folder)
// with the absolute paths beside them; version 1 files (absolute only) still load.
TEST_F(RecordingTest, PathsAreRelativeToTheRecordingAndSurviveAMove) {
  const test::InFolder in_project(d);
  fs::create_directories(d / "run" / "recordings");
  test::write(d / "run" / "w.yaml", read_text_file(world));
  test::write(d / "run" / "robot.urdf", "<robot/>");
  EpisodeRecord r;
  r.tier = Tier::Physics;
  r.kind = "drive";
  r.world = (d / "run" / "w.yaml").string();
  r.robot = (d / "run" / "robot.urdf").string();
  r.fps = 10;
  r.robot_poses = {{0, 0, 0}};
  r.obstacles = {{}};
  const std::string f = (d / "run" / "recordings" / "drive.json").string();
  save_record(f, r);
  const std::string text = read_text_file(f);
  EXPECT_NE(text.find(R"("world":"../w.yaml")"), std::string::npos) << text;
  EXPECT_NE(text.find(R"("robot":"../robot.urdf")"), std::string::npos) << text;
  EXPECT_EQ(load_record(f).world, r.world);
  // The folder moved: found beside the recording.
  fs::rename(d / "run", d / "moved");
  const EpisodeRecord m = load_record((d / "moved" / "recordings" / "drive.json").string());
  EXPECT_EQ(m.world, (d / "moved" / "w.yaml").string());
  EXPECT_EQ(m.robot, (d / "moved" / "robot.urdf").string());
  // The recording alone moved: the absolute paths it was written with.
  fs::create_directories(d / "run");
  test::write(d / "run" / "w.yaml", read_text_file(world));
  test::write(d / "alone" / "drive.json", read_text_file(d / "moved" / "recordings" / "drive.json"));
  EXPECT_EQ(load_record((d / "alone" / "drive.json").string()).world, (d / "run" / "w.yaml").string());
  // Version 1: absolute paths, no fallback keys.
  std::string v1 = text;
  const std::string rel = R"("world":"../w.yaml")", v2 = R"("version":3)";
  v1.replace(v1.find(v2), v2.size(), R"("version":1)");
  v1.replace(v1.find(rel), rel.size(), R"("world":")" + (d / "run" / "w.yaml").string() + "\"");
  const std::string f1 = test::write(d / "v1.json", v1);
  EXPECT_EQ(load_record(f1).world, (d / "run" / "w.yaml").string());
}

TEST_F(RecordingTest, MalformedFilesAreInputErrors) {
  for (const std::string text : {"{", "[]", R"({"format": "other"})",
                                 R"({"format": "rlnav-episode", "version": 99})",
                                 R"({"format": "rlnav-episode", "version": 1, "tier": "grid", "kind": "train", "world": "w",
                                    "robot": "", "episode": 1, "fps": 5, "outcome": "", "robot_poses": [[0, 0, 0]],
                                    "obstacles": [], "actions": [], "rewards": []})"}) {
    const std::string f = test::write(d / "bad.json", text);
    EXPECT_THROW(load_record(f), InputError) << text;
  }
}

// Found by the probe: a JSON nested 100,000 deep and an episode of no steps. The first is an
// error (no stack overflow while parsing or describing it), the second one frame.
TEST_F(RecordingTest, DeepNestingIsAnErrorAndAnEmptyEpisodeIsOneFrame) {
  for (const std::string& text : {std::string(100000, '[') + std::string(100000, ']'),
                                 std::string("{\"format\": ") + std::string(100000, '[') + std::string(100000, ']') + "}"}) {
    const std::string f = test::write(d / "deep.json", text);
    EXPECT_THROW(load_record(f), InputError);
  }
  EpisodeRecord r;
  r.tier = Tier::Grid;
  r.kind = "train";
  r.world = world;
  r.episode = 1;
  r.fps = 5;
  r.robot_poses = {{0.125, 0.125, 0}};
  r.obstacles = {{{0.875, 0.125, 0}}};
  save_record((d / "empty.json").string(), r);
  const EpisodeRecord b = load_record((d / "empty.json").string());
  EXPECT_TRUE(b.actions.empty());
  EXPECT_EQ(b.robot_poses.size(), 1u);
}

TEST_F(RecordingTest, GridEpisodeRecordsEveryStep) {
  const auto w = load_world(world);
  GridEnv env(w);
  Recorder rec(true, load_sensor_config(world).lidar);
  env.reset(3);
  rec.begin(env, 7, "eval");
  const int moves[] = {0, 6, 6, 6};  // east, then south down column 1
  for (int m : moves) {
    const TimeStep st = env.step(m);
    rec.step(env, st);
    if (st.terminated || st.truncated) break;
  }
  const EpisodeRecord& r = rec.record();
  EXPECT_EQ(r.kind, "eval");
  EXPECT_EQ(r.episode, 7);
  ASSERT_EQ(r.steps(), 4);
  ASSERT_EQ(r.robot_poses.size(), 5u);
  // The start cell (0, 3) of 0.25 m cells, then one cell east, then south.
  EXPECT_DOUBLE_EQ(r.robot_poses[0].x, 0.125);
  EXPECT_DOUBLE_EQ(r.robot_poses[0].y, 0.875);
  EXPECT_DOUBLE_EQ(r.robot_poses[1].x, 0.375);
  EXPECT_DOUBLE_EQ(r.robot_poses[1].yaw, 0.0);
  EXPECT_DOUBLE_EQ(r.robot_poses[4].y, 0.125);
  EXPECT_NEAR(r.robot_poses[3].yaw, -M_PI / 2, 1e-12);  // move 6: south
  ASSERT_EQ(r.obstacles[0].size(), 1u);
  EXPECT_DOUBLE_EQ(r.obstacles[0][0].x, 0.875);
  ASSERT_TRUE(r.has_lidar);
  ASSERT_EQ(r.ranges.size(), 5u);
  EXPECT_EQ(r.ranges[0].size(), 360u);
  // From (0.125, 0.875) facing +x: the wall column x = 2 starts at 0.5 m.
  EXPECT_NEAR(r.ranges[0][0], 0.375, 1e-6);
}

// A run on two worlds records each episode on its own world (the recorder once took the world
// before the first reset and recorded every episode as world 0, casting its lidar on world 0).
TEST_F(RecordingTest, EachEpisodeOfAMultiWorldEnvIsRecordedOnItsOwnWorld) {
  const std::string urdf = test::source_dir() + "/robots/turtlebot3_burger/turtlebot3_burger.urdf";
  auto room = [&](const std::string& name, int width) {
    std::string t;
    for (int y = 0; y < 12; ++y) {
      std::string row(static_cast<std::size_t>(width), '.');
      if (y == 0 || y == 11) row.assign(static_cast<std::size_t>(width), '#');
      row.front() = row.back() = '#';
      t += row + "\n";
    }
    test::write(d / (name + ".txt"), t);
    return test::write(d / (name + ".yaml"), "map: " + name + ".txt\ncell_size: 0.25\nstart: {cell: [2, 6], yaw: 0}\n"
                                             "goal: {cell: [" + std::to_string(width - 4) + ", 6]}\ntime_limit_s: 60\n"
                                             "robot: " + urdf + "\nsensors: {noise: false}\n");
  };
  const std::string narrow = room("narrow", 10), wide = room("wide", 16);
  RobotEnv env({load_scenario(narrow), load_scenario(wide)}, RobotEnvConfig{});
  Recorder rec(true);
  std::set<std::string> seen;
  for (std::uint64_t seed = 0; seed < 16 && seen.size() < 2; ++seed) {
    env.reset(seed);
    rec.begin(env, static_cast<int>(seed), "train");
    const TimeStep ts = env.step(EnvAction{-1, {0.0f, 0.0f}});
    rec.step(env, ts);
    const EpisodeRecord& r = rec.record();
    const std::string file = env.scene_info().world->file;
    EXPECT_EQ(r.world, fs::absolute(file).lexically_normal().string()) << "seed " << seed;
    // The beam straight ahead ends at the episode's own east wall: x = (width - 1) * 0.25 m.
    const double wall_x = (file == narrow ? 9 : 15) * 0.25;
    ASSERT_TRUE(r.has_lidar);
    const int ahead = static_cast<int>(std::lround(-r.angle_min / r.angle_increment)) % static_cast<int>(r.ranges[0].size());
    const double expect = wall_x - (r.robot_poses[0].x + r.lidar_offset.x());
    EXPECT_NEAR(r.ranges[0][static_cast<std::size_t>(ahead)], expect, 0.01) << file;
    seen.insert(file);
  }
  EXPECT_EQ(seen.size(), 2u);  // both worlds came up
}

// Under env.randomize the recording casts the lidar the episode drew, on its true mount: a
// 720-beam 270-degree lidar turned 90 degrees left, whose beam straight ahead of the mount looks
// at the room's north wall.
TEST_F(RecordingTest, ARandomizedEpisodeRecordsItsOwnLidar) {
  const std::string urdf = test::source_dir() + "/robots/turtlebot3_burger/turtlebot3_burger.urdf";
  std::string t;
  for (int y = 0; y < 12; ++y) t += (y == 0 || y == 11) ? std::string(16, '#') + "\n" : "#" + std::string(14, '.') + "#\n";
  test::write(d / "room.txt", t);
  const std::string room = test::write(d / "room.yaml", "map: room.txt\ncell_size: 0.25\nstart: {cell: [4, 6], yaw: 0}\n"
                                                        "goal: {cell: [12, 6]}\ntime_limit_s: 60\nrobot: " + urdf +
                                                            "\nsensors: {noise: false}\n");
  RobotEnvConfig c;
  c.randomize = parse_randomization(
      YamlReader(load_yaml_text("randomize: {lidar_models: 720x270, lidar_yaw_offset_deg: 90}", "test"), "test.yaml"), "randomize");
  RobotEnv env({load_scenario(room)}, c);
  env.reset(3);
  Recorder rec(true);
  rec.begin(env, 0, "eval");
  const EpisodeRecord& r = rec.record();
  ASSERT_TRUE(r.has_lidar);
  ASSERT_EQ(r.ranges[0].size(), 720u);
  EXPECT_NEAR(r.angle_min, -135 * std::numbers::pi / 180, 1e-12);
  EXPECT_NEAR(r.angle_increment, 270.0 / 720 * std::numbers::pi / 180, 1e-12);
  EXPECT_NEAR(r.lidar_yaw, std::numbers::pi / 2, 1e-9);
  // The beam at the mount's 0 (index 360) ends at the north wall, y = 11 * 0.25 m.
  const double expect = 11 * 0.25 - (r.robot_poses[0].y + r.lidar_offset.y());
  EXPECT_NEAR(r.ranges[0][360], expect, 0.01);
  // The robot's own scan agrees (noise off), beam for beam.
  for (std::size_t i = 0; i < 720; i += 37) {
    const double got = env.sensors().lidar().ranges[i];
    if (std::isfinite(got)) {
      EXPECT_NEAR(r.ranges[0][i], got, 1e-4) << i;
    }
  }
}

// A generated world exists only in memory: its recording writes it beside itself (worlds/) and
// names that file, which holds the episode's own map; the lidar is cast on it, not on the world
// of an earlier episode.
TEST_F(RecordingTest, AGeneratedWorldIsWrittenBesideItsRecording) {
  const std::string urdf = test::source_dir() + "/robots/turtlebot3_burger/turtlebot3_burger.urdf";
  test::write(d / "room.txt", "##########\n#........#\n#........#\n##########\n");
  const Scenario like = load_scenario(test::write(d / "like.yaml", "map: room.txt\ncell_size: 0.25\nstart: {cell: [1, 1]}\n"
                                                                   "goal: {cell: [8, 1]}\nrobot: " + urdf + "\n"));
  WorldMix mix;
  mix.kinds = {"rooms", "maze"};
  RobotEnv env([&](std::uint64_t s, int) { return Scenario{mix_world(mix, s, 0.16, 0.22, *like.world), like.robot, like.sensors}; },
               0, RobotEnvConfig{});
  Recorder rec(true);
  std::set<std::string> files;
  for (std::uint64_t seed = 0; seed < 2; ++seed) {
    env.reset(seed);
    rec.begin(env, static_cast<int>(seed), "train");
    rec.step(env, env.step(EnvAction{-1, {0.0f, 0.0f}}));
    const std::string out = (d / "rec" / ("train_" + std::to_string(seed) + ".json")).string();
    save_record(out, rec.record());
    const EpisodeRecord r = load_record(out);
    EXPECT_EQ(fs::path(r.world).parent_path(), d / "rec" / "worlds");
    const auto w = load_world(r.world);
    EXPECT_EQ(w->map.cells, env.world().map.cells);
    EXPECT_EQ(w->start, env.world().start);
    EXPECT_NE(read_text_file(r.world).find("# Generated: env.worlds.generate: "), std::string::npos);
    files.insert(r.world);
    // The recorded scan is the episode's world's: a cast on the written map gives the same ranges.
    ASSERT_TRUE(r.has_lidar);
    ASSERT_EQ(r.ranges.size(), 2u);
    EXPECT_EQ(r.ranges[0].size(), 360u);
    Recorder again(true);
    RobotEnv from_file({load_scenario(r.world)}, RobotEnvConfig{});
    from_file.place(env.sim().pose());
    again.begin(from_file, 0, "train");
    const auto& cast = again.record().ranges[0];
    const auto& recorded = rec.record().ranges[1];
    ASSERT_EQ(cast.size(), recorded.size());
    int returns = 0;
    for (std::size_t i = 0; i < cast.size(); ++i) {
      EXPECT_EQ(std::isfinite(cast[i]), std::isfinite(recorded[i])) << "beam " << i;
      if (!std::isfinite(cast[i]) || !std::isfinite(recorded[i])) continue;
      EXPECT_NEAR(cast[i], recorded[i], 1e-4) << "beam " << i;
      ++returns;
    }
    EXPECT_GT(returns, 30);
  }
  EXPECT_EQ(files.size(), 2u);
}

TEST_F(RecordingTest, RunsRecordTheEpisodesTheConfigSelects) {
  RunOptions o;
  o.out_dir = (d / "run").string();
  o.quiet = true;
  run_training(load_run_config(config(7, "record: {every: 3, last: true, eval: true}\n")), o);
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(d / "run" / "recordings")) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"eval_000003.json", "eval_000006.json", "eval_000007.json",
                                             "train_000003.json", "train_000006.json", "train_000007.json"}));
  const EpisodeRecord t = load_record((d / "run" / "recordings" / "train_000006.json").string());
  EXPECT_EQ(t.kind, "train");
  EXPECT_EQ(t.episode, 6);
  EXPECT_EQ(t.world, fs::path(world).lexically_normal().string());
  // The recorded return equals the one in episodes.csv's row 6.
  std::istringstream csv(read_text_file((d / "run" / "episodes.csv").string()));
  std::string line;
  std::getline(csv, line);
  const std::size_t col = [&] {
    std::stringstream hs(line);
    std::string h;
    std::size_t i = 0;
    while (std::getline(hs, h, ',')) {
      if (h == "return") return i;
      ++i;
    }
    return i;
  }();
  for (int i = 0; i < 6; ++i) std::getline(csv, line);
  std::stringstream ls(line);
  std::string v;
  for (std::size_t i = 0; i <= col; ++i) std::getline(ls, v, ',');
  EXPECT_NEAR(t.total_return(), std::stod(v), 1e-3);

  // Defaults: only the last episode and its evaluation; none at all when switched off.
  fs::remove_all(d / "run");
  run_training(load_run_config(config(4, "")), o);
  EXPECT_TRUE(fs::exists(d / "run" / "recordings" / "train_000004.json"));
  EXPECT_TRUE(fs::exists(d / "run" / "recordings" / "eval_000004.json"));
  fs::remove_all(d / "run");
  run_training(load_run_config(config(4, "record: {last: false}\n")), o);
  EXPECT_FALSE(fs::exists(d / "run" / "recordings"));
}

TEST_F(RecordingTest, GreedyEpisodeOfACheckpointReplaysTheLastEvaluation) {
  RunOptions o;
  o.out_dir = (d / "run").string();
  o.quiet = true;
  run_training(load_run_config(config(30, "")), o);
  const EpisodeRecord g = greedy_episode((d / "run" / "checkpoint.bin").string());
  const EpisodeRecord e = load_record((d / "run" / "recordings" / "eval_000030.json").string());
  EXPECT_EQ(g.kind, "policy");  // named by the episode whose policy it drives
  EXPECT_EQ(g.episode, 30);
  ASSERT_EQ(g.robot_poses.size(), e.robot_poses.size());
  for (std::size_t i = 0; i < g.robot_poses.size(); ++i) EXPECT_NEAR(g.robot_poses[i].x, e.robot_poses[i].x, 1e-4);
  EXPECT_EQ(g.outcome, e.outcome);
  EXPECT_THROW(greedy_episode((d / "missing.bin").string()), InputError);
  test::write(d / "lone" / "checkpoint.bin", "x");
  EXPECT_THROW(greedy_episode((d / "lone" / "checkpoint.bin").string()), InputError);
}

TEST_F(RecordingTest, BadRecordKeysAreInputErrors) {
  EXPECT_THROW(load_run_config(config(4, "record: {every: -1}\n")), InputError);
  EXPECT_THROW(load_run_config(config(4, "record: {evry: 2}\n")), InputError);
}

}  // namespace
}  // namespace rlnav::exp
