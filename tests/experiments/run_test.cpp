#include "experiments/run.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/error.hpp"
#include "core/fs.hpp"
#include "test_util.hpp"

namespace rlnav::exp {

namespace fs = std::filesystem;

// episodes.csv without its timing columns.
static std::string without_timing(const std::string& csv) {
  std::istringstream in(csv);
  std::string line, out;
  std::vector<bool> keep;
  bool header = true;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, ',')) f.push_back(c);
    if (header) {
      for (const auto& h : f) keep.push_back(!is_timing_column(h));
      header = false;
    }
    for (std::size_t i = 0; i < f.size(); ++i)
      if (i < keep.size() && keep[i]) out += f[i] + ",";
    out += "\n";
  }
  return out;
}

class RunTest : public ::testing::Test {
 protected:
  fs::path d;
  void SetUp() override {
    d = test::temp_dir();
    test::write(d / "maze.txt", "S.#....\n..#.##.\n..#..#.\n.....#G\n");
    test::write(d / "maze.yaml", "map: maze.txt\ncell_size: 0.25\nmax_steps: 60\n");
  }
  std::string config(const std::string& agent, int episodes, const std::string& extra = "") {
    return test::write(d / "c.yaml", "world: maze.yaml\nseed: 1\nagent:\n" + agent +
                                         "train:\n  episodes: " + std::to_string(episodes) + "\n" + extra);
  }
};

static const char* kQ = "  type: q_learning\n  alpha: 0.5\n  gamma: 0.95\n  epsilon: {schedule: fixed, value: 0.1}\n";

TEST_F(RunTest, WritesTheRunFolder) {
  RunOptions o;
  o.out_dir = (d / "run").string();
  o.quiet = true;
  const auto r = run_training(load_run_config(config(kQ, 25)), o);
  for (const char* f : {"config.resolved.yaml", "episodes.csv", "summary.json", "checkpoint.bin"})
    EXPECT_TRUE(fs::exists(d / "run" / f)) << f;
  const auto j = nlohmann::json::parse(read_text_file(d / "run" / "summary.json"));
  EXPECT_EQ(j["episodes"], 25);
  EXPECT_EQ(j["seed"], 1);
  EXPECT_TRUE(j.contains("git_revision"));
  const std::string csv = read_text_file(d / "run" / "episodes.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 26);
  EXPECT_EQ(csv.substr(0, csv.find('\n') + 1), csv_header());
  // The resolved config runs again as it is.
  const auto again = load_run_config((d / "run" / "config.resolved.yaml").string());
  EXPECT_EQ(again.seed, 1u);
  EXPECT_EQ(again.train.episodes, 25);
  // A run folder is never overwritten.
  EXPECT_THROW(run_training(load_run_config(config(kQ, 25)), o), InputError);
}

TEST_F(RunTest, SameConfigAndSeedGiveIdenticalEpisodes) {
  for (const std::string& agent :
       {std::string(kQ), std::string("  type: sarsa\n  epsilon: {schedule: fixed, value: 0.2}\n"),
        std::string("  type: dyna_q\n  planning_steps: 5\n  epsilon: {schedule: fixed, value: 0.2}\n"),
        std::string("  type: ddpg\n  hidden: 16\n  batch: 16\n  warmup: 32\n  replay: {kind: prioritized}\n"
                    "  noise: {kind: ou, sigma: 0.3}\n  epsilon: {schedule: adaptive, min: 0.0, max: 0.3}\n")}) {
    const std::string extra = "prior: {filter_illegal: true}\nreward: {shaping: true}\n";
    RunOptions a, b;
    a.quiet = b.quiet = true;
    a.out_dir = (d / "a").string();
    b.out_dir = (d / "b").string();
    fs::remove_all(d / "a");
    fs::remove_all(d / "b");
    run_training(load_run_config(config(agent, 12, extra)), a);
    run_training(load_run_config(config(agent, 12, extra)), b);
    const std::string ca = read_text_file(d / "a" / "episodes.csv"), cb = read_text_file(d / "b" / "episodes.csv");
    EXPECT_EQ(without_timing(ca), without_timing(cb)) << agent;
    EXPECT_NE(ca, "");
  }
}

TEST_F(RunTest, QLearningSolvesASmallMaze) {
  RunOptions o;
  o.quiet = true;
  o.out_dir = (d / "q").string();
  const auto r = run_training(load_run_config(config(kQ, 400)), o);
  EXPECT_TRUE(r.metrics.converged);
  EXPECT_DOUBLE_EQ(r.metrics.final_success, 1.0);
  EXPECT_NEAR(r.metrics.path_ratio, 1.0, 1e-9);  // the greedy path is the A* optimum
}

TEST_F(RunTest, FilterRemovesWallCollisionsAndIsCounted) {
  RunOptions o;
  o.quiet = true;
  o.out_dir = (d / "f").string();
  const auto r = run_training(
      load_run_config(config("  type: q_learning\n  epsilon: {schedule: fixed, value: 1.0}\n", 40,
                             "prior: {filter_illegal: true}\n")),
      o);
  int filtered = 0, illegal = 0;
  for (const auto& row : r.rows) {
    EXPECT_NE(row.collision, "wall");
    filtered += row.filtered_actions;
    illegal += row.illegal_actions;
  }
  EXPECT_GT(filtered, 0);
  EXPECT_EQ(filtered, illegal);
}

TEST_F(RunTest, DemonstrationsOnlyForContinuousAgents) {
  RunOptions o;
  o.quiet = true;
  o.out_dir = (d / "x").string();
  EXPECT_THROW(run_training(load_run_config(config(kQ, 2, "prior: {demonstrations: 2}\n")), o), InputError);
}

}  // namespace rlnav::exp

namespace rlnav::exp {

// A small physics-tier run: an open 12 x 8 room, 15 s episodes, a few updates.
class PhysicsRunTest : public ::testing::Test {
 protected:
  fs::path d;
  void SetUp() override {
    d = test::temp_dir();
    std::string rows;
    for (int y = 0; y < 8; ++y) rows += (y == 0 || y == 7) ? std::string(12, '#') + "\n" : "#" + std::string(10, '.') + "#\n";
    test::write(d / "room.txt", rows);
    test::write(d / "room.yaml", "map: room.txt\ncell_size: 0.25\nstart: {cell: [2, 3], yaw: 0}\ngoal: {cell: [9, 4]}\n"
                                 "time_limit_s: 15\nrobot: " + test::source_dir() +
                                     "/robots/turtlebot3_burger/turtlebot3_burger.urdf\n");
  }
  std::string config(int episodes, const std::string& extra = "") {
    return test::write(d / "p.yaml", "world: room.yaml\nseed: 2\nenv: {tier: physics}\nagent:\n  type: ddpg\n  hidden: 16\n"
                                     "  warmup: 100\n  batch: 16\n  replay: {kind: prioritized}\n  noise: {kind: ou, sigma: 0.2}\n"
                                     "reward: {progress: 0, shaping: true}\nprior: {filter_illegal: true, demonstrations: 1}\n"
                                     "train: {episodes: " + std::to_string(episodes) + ", test_every: 2, test_episodes: 2, stats_every: 50}\n" + extra);
  }
};

TEST_F(PhysicsRunTest, SameSeedSameEpisodesTrainAndEvalFiles) {
  std::string csv[2], train[2], eval[2];
  for (int i = 0; i < 2; ++i) {
    RunOptions o;
    o.quiet = true;
    o.out_dir = (d / ("r" + std::to_string(i))).string();
    const auto r = run_training(load_run_config(config(4)), o);
    EXPECT_EQ(r.rows.size(), 4u);
    csv[i] = without_timing(read_text_file(o.out_dir + "/episodes.csv"));
    train[i] = read_text_file(o.out_dir + "/train.csv");
    eval[i] = read_text_file(o.out_dir + "/eval.csv");
    const auto j = nlohmann::json::parse(read_text_file(o.out_dir + "/summary.json"));
    EXPECT_EQ(j["tier"], "physics");
    EXPECT_GT(j["steps_per_second"].get<double>(), 0);
    EXPECT_GT(j["reference_length_m"].get<double>(), 1.5);
  }
  EXPECT_EQ(csv[0], csv[1]);
  EXPECT_EQ(train[0], train[1]);
  EXPECT_EQ(eval[0], eval[1]);
  EXPECT_NE(train[0].find("critic_loss"), std::string::npos);
  EXPECT_GT(std::count(train[0].begin(), train[0].end(), '\n'), 2);
  EXPECT_EQ(std::count(eval[0].begin(), eval[0].end(), '\n'), 3);  // header + episodes 2 and 4
  EXPECT_NE(csv[0].find("time_limit"), std::string::npos);
}

TEST_F(PhysicsRunTest, EvaluatesACheckpointAndRefusesAMismatchedOne) {
  RunOptions o;
  o.quiet = true;
  o.out_dir = (d / "r").string();
  run_training(load_run_config(config(1)), o);
  LoadedRun r = load_checkpoint(o.out_dir + "/checkpoint.bin");
  const EvalSummary s = evaluate(*r.env, *r.learner, 3, 5, r.cfg, (d / "rec").string(), 1);
  EXPECT_EQ(s.episodes, 3);
  EXPECT_EQ(s.successes + s.wall + s.obstacle + s.time_limit + s.diverged, 3);
  EXPECT_LE(s.success_lo, s.success_rate);
  EXPECT_GE(s.success_hi, s.success_rate);
  EXPECT_TRUE(fs::exists(d / "rec" / "test_000000.json"));
  const EvalSummary again = evaluate(*r.env, *r.learner, 3, 5, r.cfg);
  EXPECT_EQ(again.steps, s.steps);
  // A world whose lidar has another sector count gives another observation size: exit 2 naming both.
  test::write(d / "other.yaml", read_text_file((d / "room.yaml").string()) + "sensors: {ultrasonic: {frames: []}}\n");
  try {
    load_checkpoint(o.out_dir + "/checkpoint.bin", {(d / "other.yaml").string()});
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("observation size"), std::string::npos) << e.what();
  }
}

}  // namespace rlnav::exp
