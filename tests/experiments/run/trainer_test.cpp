#include "experiments/run/run.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <functional>
#include <thread>

#include <algorithm>
#include <set>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/error.hpp"
#include "core/fs.hpp"
#include "experiments/run/checkpoint.hpp"
#include "experiments/run/loop_state.hpp"
#include "experiments/run/results.hpp"
#include "test_util.hpp"

namespace rlnav::exp {

namespace fs = std::filesystem;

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
  EXPECT_FALSE(fs::exists(d / "run" / ".rlnav.lock"));  // a finished folder keeps no lock file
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
    EXPECT_EQ(test::untimed_text(ca), test::untimed_text(cb)) << agent;
    EXPECT_NE(ca, "");
  }
}

// checkpoint_every bounds the episodes between checkpoints, checkpoint_interval_s the rate:
// with a long interval only the start and the end are written, and the results are the same.
TEST_F(RunTest, CheckpointIntervalThinsCheckpointsWithoutChangingResults) {
  RunOptions a, b;
  a.quiet = b.quiet = true;
  a.out_dir = (d / "every").string();
  b.out_dir = (d / "thin").string();
  const auto ra = run_training(load_run_config(config(kQ, 30), {"train.checkpoint_every=5", "train.checkpoint_interval_s=0"}), a);
  const auto rb = run_training(load_run_config(config(kQ, 30), {"train.checkpoint_every=5", "train.checkpoint_interval_s=1e6"}), b);
  EXPECT_EQ(ra.checkpoints_written, 7);  // the start, after 5, 10, ..., 30
  EXPECT_EQ(rb.checkpoints_written, 2);  // the start and the end
  EXPECT_EQ(test::untimed(d / "every" / "episodes.csv"), test::untimed(d / "thin" / "episodes.csv"));
  EXPECT_THROW(load_run_config(config(kQ, 30), {"train.checkpoint_interval_s=-1"}), InputError);
  // summary.json splits the env steps: training, demonstrations, tests; steps to converge.
  const auto j = nlohmann::json::parse(read_text_file(d / "every" / "summary.json"));
  // The variant is named: the config and its overrides, kept in config.resolved.yaml's provenance.
  EXPECT_EQ(j["schema_version"], kResultsSchema);
  EXPECT_EQ(j["config_name"], "c");
  EXPECT_EQ(j["overrides"], (std::vector<std::string>{"train.checkpoint_every=5", "train.checkpoint_interval_s=0"}));
  EXPECT_NE(read_text_file(d / "every" / "config.resolved.yaml").find("train.checkpoint_every=5"), std::string::npos);
  EXPECT_EQ(j["demonstration_steps"], 0);
  EXPECT_EQ(j["test_steps"], 0);
  EXPECT_EQ(j["steps_to_converge"].get<long long>(), ra.metrics.steps_to_converge);
  EXPECT_LE(j["steps_to_converge"].get<long long>(), j["total_steps"].get<long long>());
}

// Learner sizes are checked before anything is allocated: a replay buffer of 1e8 transitions and a
// Q-table of cells x obstacle phases beyond the limits are exit-2 errors naming the key.
TEST_F(RunTest, LearnerSizesAreBoundedBeforeAllocating) {
  const auto big = load_run_config(config("  type: ddpg\n  buffer: 100000000\n", 2));
  try {
    make_learner(big, make_env(big)->spec());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("agent.buffer': 100000000 transitions"), std::string::npos) << e.what();
  }
  // Four looping obstacles whose periods (1000, 3000, 7000, 11000 steps) combine to 231,000 phases.
  std::string rows;
  for (int y = 0; y < 12; ++y) rows += std::string(12, '.') + "\n";
  test::write(d / "open.txt", rows);
  test::write(d / "slow.yaml", "map: open.txt\ncell_size: 0.25\nstart: {cell: [0, 0]}\ngoal: {cell: [11, 11]}\n"
                               "dynamic_obstacles:\n"
                               "  - {speed_ratio: 0.998, waypoints: [[5, 5], [6, 5]], loop: true}\n"
                               "  - {speed_ratio: 0.998, waypoints: [[1, 3], [4, 3]], loop: true}\n"
                               "  - {speed_ratio: 0.998, waypoints: [[2, 6], [9, 6]], loop: true}\n"
                               "  - {speed_ratio: 0.998, waypoints: [[0, 9], [11, 9]], loop: true}\n");
  const auto slow = load_run_config(test::write(d / "s.yaml", "world: slow.yaml\nseed: 1\nagent:\n" + std::string(kQ) +
                                                                  "train:\n  episodes: 2\n"));
  try {
    make_learner(slow, make_env(slow)->spec());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("env.tabular_state"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("exceed the Q-table limit of 200000000"), std::string::npos) << e.what();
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
 public:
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
    csv[i] = test::untimed(o.out_dir + "/episodes.csv");
    train[i] = read_text_file(o.out_dir + "/train.csv");
    eval[i] = read_text_file(o.out_dir + "/eval.csv");
    const auto j = nlohmann::json::parse(read_text_file(o.out_dir + "/summary.json"));
    EXPECT_EQ(j["tier"], "physics");
    EXPECT_GT(j["steps_per_second"].get<double>(), 0);
    EXPECT_GT(j["reference_length_m"].get<double>(), 1.5);
    // Every env step is counted once: training, greedy evaluations, the demonstration, tests.
    long long evals = 0;
    for (const auto& row : r.rows) evals += row.eval_steps;
    EXPECT_GT(j["demonstration_steps"].get<long long>(), 0);
    EXPECT_GT(j["test_steps"].get<long long>(), 0);
    EXPECT_EQ(j["env_steps"].get<long long>(), j["total_steps"].get<long long>() + evals +
                                                   j["demonstration_steps"].get<long long>() + j["test_steps"].get<long long>());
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

// ---- Resume: a run stopped anywhere and resumed ends exactly like the run that never stopped.

namespace {

// Runs `body` in a child process (with `var`=value in its environment when given) and returns
// its wait status; SIGKILL from a fault-injection hook ends the child like a real kill.
int in_child(const std::function<void()>& body, const char* var = nullptr, long long value = 0) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    if (var) ::setenv(var, std::to_string(value).c_str(), 1);
    try {
      body();
    } catch (const std::exception& e) {
      std::fprintf(stderr, "child: %s\n", e.what());
      ::_exit(1);
    }
    ::_exit(0);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  return status;
}

bool killed(int status) { return WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL; }

std::string file_or_empty(const fs::path& p) { return fs::exists(p) ? read_text_file(p) : std::string(); }

// Everything a resumed run must reproduce: the CSVs (timing columns aside), every recording and
// the final checkpoint's config, loop and learner state.
void expect_same_run(const fs::path& a, const fs::path& b) {
  EXPECT_EQ(test::untimed(a / "episodes.csv"), test::untimed(b / "episodes.csv"));
  EXPECT_EQ(read_text_file(a / "train.csv"), read_text_file(b / "train.csv"));
  EXPECT_EQ(file_or_empty(a / "eval.csv"), file_or_empty(b / "eval.csv"));
  // Recordings, and the generated worlds beside them (which name their folder: a's path read as b's).
  auto as_b = [&](std::string t) {
    const std::string from = a.string(), to = b.string();
    for (std::size_t at = t.find(from); at != std::string::npos; at = t.find(from, at + to.size())) t.replace(at, from.size(), to);
    return t;
  };
  int recordings = 0;
  if (fs::exists(a / "recordings"))
    for (const auto& e : fs::recursive_directory_iterator(a / "recordings")) {
      if (e.is_directory()) continue;
      ++recordings;
      const fs::path rel = fs::relative(e.path(), a);
      EXPECT_EQ(as_b(read_text_file(e.path())), file_or_empty(b / rel)) << e.path();
    }
  if (fs::exists(b / "recordings")) {
    int in_b = 0;
    for (const auto& e : fs::recursive_directory_iterator(b / "recordings")) in_b += !e.is_directory();
    EXPECT_EQ(in_b, recordings);
  }
  const Checkpoint ca = read_checkpoint((a / "checkpoint.bin").string()), cb = read_checkpoint((b / "checkpoint.bin").string());
  EXPECT_EQ(ca.sections.config, cb.sections.config);
  EXPECT_EQ(ca.sections.loop, cb.sections.loop);
  EXPECT_TRUE(ca.learner() == cb.learner());
  EXPECT_EQ(ca.state_hash, cb.state_hash);
  EXPECT_TRUE(fs::exists(b / "summary.json"));
  for (const auto& e : fs::directory_iterator(b)) EXPECT_EQ(e.path().string().find(".tmp"), std::string::npos);
}

RunOptions quiet_to(const fs::path& dir) {
  RunOptions o;
  o.quiet = true;
  o.out_dir = dir.string();
  return o;
}

// The uninterrupted run into `ref`, then the same run killed at `kills` (after N env steps, or
// inside the Nth checkpoint write of a process) and resumed after each kill, into `dir`.
struct Kill {
  const char* var;
  double at;  // steps: a fraction of the uninterrupted run's env steps; checkpoints: which one
};
const char* const kSteps = "RLNAV_FAULT_KILL_AFTER_STEPS";
const char* const kInCheckpoint = "RLNAV_FAULT_KILL_IN_CHECKPOINT";

void kill_and_resume(const std::string& config_file, const fs::path& ref, const fs::path& dir, const std::vector<Kill>& kills) {
  const RunConfig cfg = load_run_config(config_file);
  run_training(cfg, quiet_to(ref));
  const auto steps = nlohmann::json::parse(read_text_file(ref / "summary.json"))["env_steps"].get<double>();
  bool started = false;
  double done = 0;  // steps before the current process's start, roughly: kills must land ahead
  for (const Kill& k : kills) {
    const bool by_steps = std::string(k.var) == kSteps;
    const long long at = by_steps ? std::max(1LL, static_cast<long long>(k.at * steps - done)) : static_cast<long long>(k.at);
    const int st = in_child(
        [&] {
          if (!started) run_training(cfg, quiet_to(dir));
          else resume_training(dir.string(), {}, quiet_to(dir));
        },
        k.var, at);
    ASSERT_TRUE(killed(st)) << k.var << "=" << at << ": the run ended before the kill point (status " << st << ")";
    if (by_steps) done = k.at * steps * 0.5;
    started = true;
  }
  const RunResult r = resume_training(dir.string(), {}, quiet_to(dir));
  EXPECT_FALSE(r.already_finished);
  EXPECT_EQ(r.rows.size(), static_cast<std::size_t>(cfg.train.episodes));
  expect_same_run(ref, dir);
}

const char* kDdpgGrid =
    "  type: ddpg\n  hidden: 16\n  warmup: 50\n  batch: 16\n  buffer: 5000\n  replay: {kind: prioritized}\n"
    "  noise: {kind: ou, sigma: 0.3}\n  epsilon: {schedule: adaptive, min: 0.05, max: 0.3}\n";

}  // namespace

// train.keep_best: the final checkpoint holds the policy of the best test (success, then SPL; ties:
// the later), the very policy a run stopped after that episode ends with.
TEST_F(RunTest, KeepBestEndsWithTheBestTestedPolicy) {
  // An open room where small DDPGs learn and unlearn within 30 episodes: the first seed whose
  // best test is not the last one.
  test::write(d / "open.txt", "......\nS...G.\n......\n");
  test::write(d / "open.yaml", "map: open.txt\ncell_size: 0.25\nmax_steps: 20\n");
  auto cfg = [&](std::uint64_t seed, int episodes, bool keep) {
    return test::write(d / "k.yaml", "world: open.yaml\nseed: " + std::to_string(seed) + "\nagent:\n" + kDdpgGrid +
                                         "train:\n  episodes: " + std::to_string(episodes) +
                                         "\n  test_every: 2\n  test_episodes: 3\n  keep_best: " + (keep ? "true" : "false") + "\n");
  };
  int k = 0;
  std::uint64_t seed = 0;
  double bs = -1;
  for (seed = 1; seed <= 8; ++seed) {
    fs::remove_all(d / "a");
    run_training(load_run_config(cfg(seed, 30, true)), quiet_to(d / "a"));
    const auto j = nlohmann::json::parse(read_text_file(d / "a" / "summary.json"));
    k = j["kept_policy_episode"].get<int>();
    // The best row of eval.csv, the later of equals.
    std::istringstream in(read_text_file(d / "a" / "eval.csv"));
    std::string line;
    std::getline(in, line);
    int best = 0;
    double bspl = -1;
    bs = -1;
    while (std::getline(in, line)) {
      std::vector<std::string> f;
      std::stringstream ss(line);
      for (std::string c; std::getline(ss, c, ',');) f.push_back(c);
      const double sr = std::stod(f[2]), spl = f[9].empty() || f[9] == "nan" ? 0.0 : std::stod(f[9]);
      if (sr > bs || (sr == bs && spl >= bspl)) best = std::stoi(f[0]), bs = sr, bspl = spl;
    }
    EXPECT_EQ(k, best) << "seed " << seed;
    EXPECT_DOUBLE_EQ(j["kept_policy_test_success"].get<double>(), bs);
    if (k < 30) break;
  }
  ASSERT_LT(k, 30) << "no seed in 1..8 has a best test before the last: the test shows nothing";
  // The kept policy is the one a run of k episodes ends with.
  fs::remove_all(d / "b");
  run_training(load_run_config(cfg(seed, k, false)), quiet_to(d / "b"));
  std::ostringstream pa, pb;
  load_checkpoint((d / "a" / "checkpoint.bin").string()).learner->save(pa);
  load_checkpoint((d / "b" / "checkpoint.bin").string()).learner->save(pb);
  EXPECT_TRUE(pa.str() == pb.str());
  try {
    load_run_config(config(kDdpgGrid, 5, "  keep_best: true\n"));
    ADD_FAILURE() << "keep_best without tests accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("needs train.test_every"), std::string::npos) << e.what();
  }
}

// A run folder whose world has moved (copied from a cluster): its checkpoint loads with --world.
TEST_F(RunTest, WorldRescuesACheckpointWhoseWorldMoved) {
  fs::create_directories(d / "w");
  test::write(d / "w" / "maze.txt", read_text_file(d / "maze.txt"));
  test::write(d / "w" / "maze.yaml", read_text_file(d / "maze.yaml"));
  const std::string c = test::write(d / "w" / "c.yaml", "world: maze.yaml\nseed: 1\nagent:\n" + std::string(kQ) + "train:\n  episodes: 5\n");
  run_training(load_run_config(c), quiet_to(d / "run"));
  fs::rename(d / "w", d / "moved");
  const std::string ck = (d / "run" / "checkpoint.bin").string();
  try {
    load_checkpoint(ck);
    ADD_FAILURE() << "a missing world was not noticed";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("maze.yaml"), std::string::npos) << e.what();
  }
  const LoadedRun r = load_checkpoint(ck, {(d / "moved" / "maze.yaml").string()});
  EXPECT_EQ(r.cfg.world, (d / "moved" / "maze.yaml").lexically_normal().string());
  const EvalSummary s = evaluate(*r.env, *r.learner, 2, 0, r.cfg);
  EXPECT_EQ(s.episodes, 2);
}

// A run folder names its world relative to itself inside the project (the working directory), the
// absolute path beside it: moved with the project, or alone, it resumes as if never moved.
TEST_F(RunTest, ARunFolderMovedAloneOrWithItsProjectResumesUnchanged) {
  const test::InFolder in_project(d);
  const fs::path p = d / "proj";
  fs::create_directories(p / "runs");
  test::write(p / "maze.txt", read_text_file(d / "maze.txt"));
  test::write(p / "maze.yaml", read_text_file(d / "maze.yaml"));
  const std::string c = test::write(p / "c.yaml", "world: maze.yaml\nseed: 1\nagent:\n" + std::string(kDdpgGrid) +
                                                      "train:\n  episodes: 12\n  checkpoint_every: 2\n  checkpoint_interval_s: 0\n"
                                                      // Recordings hold the absolute path they were written at.
                                                      "record: {last: false}\n");
  const RunConfig cfg = load_run_config(c);
  run_training(cfg, quiet_to(p / "runs" / "ref"));
  const auto steps = nlohmann::json::parse(read_text_file(p / "runs" / "ref" / "summary.json"))["env_steps"].get<long long>();
  ASSERT_TRUE(killed(in_child([&] { run_training(cfg, quiet_to(p / "runs" / "r")); }, kSteps, steps / 3)));
  const std::string resolved = read_text_file(p / "runs" / "r" / "config.resolved.yaml");
  EXPECT_NE(resolved.find("world: ../../maze.yaml"), std::string::npos) << resolved;
  EXPECT_NE(resolved.find("world_absolute: " + (p / "maze.yaml").string()), std::string::npos) << resolved;
  // Alone: the relative path finds nothing, the absolute one the world.
  fs::rename(p / "runs" / "r", d / "r");
  ASSERT_TRUE(killed(in_child([&] { resume_training((d / "r").string(), {}, quiet_to(d / "r")); }, kSteps, steps / 3)));
  // With the project: the relative path.
  fs::rename(d / "r", p / "runs" / "r");
  fs::rename(p, d / "proj2");
  const RunResult r = resume_training((d / "proj2" / "runs" / "r").string(), {}, quiet_to(d / "proj2" / "runs" / "r"));
  EXPECT_EQ(r.rows.size(), 12u);
  EXPECT_FALSE(fs::exists(d / "proj2" / "runs" / "r" / "resume_changes.log"));
  expect_same_run(d / "proj2" / "runs" / "ref", d / "proj2" / "runs" / "r");
  EXPECT_EQ(load_checkpoint((d / "proj2" / "runs" / "r" / "checkpoint.bin").string()).cfg.world, (d / "proj2" / "maze.yaml").string());
  // Neither there: both paths named.
  fs::rename(d / "proj2" / "maze.yaml", d / "proj2" / "gone.yaml");
  try {
    resume_training((d / "proj2" / "runs" / "r").string(), {}, quiet_to(d / "proj2" / "runs" / "r"));
    ADD_FAILURE() << "a missing world was not noticed";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find((d / "proj2" / "maze.yaml").string()), std::string::npos) << m;
    EXPECT_NE(m.find("nor at " + (p / "maze.yaml").string()), std::string::npos) << m;
  }
  // An override of the world is used as given, never replaced by the fallback (which is there), and
  // a relative one is the user's: from the working directory, not the run folder's config.
  test::write(p / "maze.txt", read_text_file(d / "maze.txt"));
  test::write(p / "maze.yaml", read_text_file(d / "maze.yaml"));
  ResumeOptions ro;
  ro.overrides = {"world=../../nothing.yaml"};
  try {
    resume_training((d / "proj2" / "runs" / "r").string(), ro, quiet_to(d / "proj2" / "runs" / "r"));
    ADD_FAILURE() << "the override was not used";
  } catch (const InputError& e) {
    const std::string from_cwd = (fs::current_path() / "../../nothing.yaml").lexically_normal().string();
    EXPECT_NE(std::string(e.what()).find("file not found: " + from_cwd), std::string::npos) << e.what();
  }
}

TEST_F(RunTest, ResumeAfterKillsIsBitExactTabular) {
  const char* dyna = "  type: dyna_q\n  alpha: 0.5\n  gamma: 0.95\n  planning_steps: 5\n  epsilon: {schedule: fixed, value: 0.2}\n";
  kill_and_resume(config(dyna, 30, "  checkpoint_every: 4\n  checkpoint_interval_s: 0\nrecord: {every: 7}\n"), d / "ref", d / "run",
                  {{kSteps, 0.3}, {kInCheckpoint, 2}, {kSteps, 0.5}});
}

TEST_F(RunTest, ResumeAfterKillsIsBitExactSarsaMidEpisode) {
  const char* sarsa = "  type: sarsa\n  alpha: 0.5\n  gamma: 0.95\n  epsilon: {schedule: fixed, value: 0.2}\n";
  kill_and_resume(config(sarsa, 20, "  checkpoint_every: 3\n  checkpoint_interval_s: 0\n"), d / "ref", d / "run", {{kSteps, 0.37}, {kSteps, 0.3}});
}

TEST_F(RunTest, ResumeAfterKillsIsBitExactGridDdpgPrioritized) {
  kill_and_resume(config(kDdpgGrid, 24, "  checkpoint_every: 5\n  checkpoint_interval_s: 0\n  test_every: 6\n  test_episodes: 2\n  keep_best: true\nrecord: {every: 5}\n"),
                  d / "ref", d / "run", {{kSteps, 0.2}, {kInCheckpoint, 2}, {kSteps, 0.3}, {kInCheckpoint, 1}});
}

TEST_F(PhysicsRunTest, ResumeAfterKillsIsBitExactImprovedDdpg) {
  // Demonstration, training episodes, the greedy and test evaluations: kills in each.
  std::string c = read_text_file(config(4, "record: {every: 2}\n"));
  c.replace(c.find("stats_every: 50}"), 16, "stats_every: 50, checkpoint_every: 1, checkpoint_interval_s: 0}");
  kill_and_resume(test::write(d / "p.yaml", c), d / "ref", d / "run",
                  {{kSteps, 0.05}, {kSteps, 0.2}, {kInCheckpoint, 2}, {kSteps, 0.3}});
}

// On generated worlds (a fresh world per episode, built in memory): the same seed gives the same
// run, a kill anywhere resumes bit-exact, and recorded episodes bring their worlds along.
TEST_F(PhysicsRunTest, ResumeAfterKillsIsBitExactOnGeneratedWorlds) {
  std::string c = read_text_file(config(4, "record: {every: 2}\n"));
  c.replace(c.find("env: {tier: physics}"), 20,
            "env: {tier: physics, worlds: {generate: {kinds: [pillars, rooms, corridor], seed: 3, size: [16, 12]}}}");
  c.replace(c.find("stats_every: 50}"), 16, "stats_every: 50, checkpoint_every: 1, checkpoint_interval_s: 0}");
  kill_and_resume(test::write(d / "g.yaml", c), d / "ref", d / "run", {{kSteps, 0.1}, {kInCheckpoint, 2}, {kSteps, 0.4}});
  std::set<std::string> maps;
  for (const auto& e : fs::directory_iterator(d / "run" / "recordings" / "worlds"))
    if (e.path().extension() == ".txt") maps.insert(read_text_file(e.path()));
  EXPECT_GE(maps.size(), 2u);  // episodes 2 and 4, trained and evaluated: each episode seed its own world
  // Evaluated on files (rlnav eval --world): the files replace the mix; without, fresh worlds.
  const LoadedRun on_file = load_checkpoint((d / "run" / "checkpoint.bin").string(), {(d / "room.yaml").string()});
  EXPECT_FALSE(on_file.cfg.generate);
  EXPECT_EQ(on_file.env->scene_info().world->file, (d / "room.yaml").string());
  EXPECT_TRUE(load_checkpoint((d / "run" / "checkpoint.bin").string()).cfg.generate);
}

// train.actors: 2: two envs on two threads feed one learner on a fixed schedule. The same run
// every time, in this process or another, and bit-exact after kills anywhere (the demonstration,
// both actors' episodes in flight, a checkpoint's write).
// A corridor 0.75 m wide without the filter: exploring episodes end on a wall after different
// numbers of steps, so one actor's episode is in flight when the other's ends.
static std::string two_actors(PhysicsRunTest& t, const fs::path& d, int episodes, const std::string& train, const std::string& extra = "") {
  std::string rows = std::string(12, '#') + "\n";
  for (int y = 1; y < 4; ++y) rows += "#" + std::string(10, '.') + "#\n";
  test::write(d / "narrow.txt", rows + std::string(12, '#') + "\n");
  std::string w = read_text_file(d / "room.yaml");
  w.replace(w.find("room.txt"), 8, "narrow.txt");
  w.replace(w.find("[2, 3]"), 6, "[2, 2]");
  w.replace(w.find("[9, 4]"), 6, "[9, 2]");
  test::write(d / "narrow.yaml", w);
  std::string c = read_text_file(t.config(episodes, extra));
  c.replace(c.find("room.yaml"), 9, "narrow.yaml");
  c.replace(c.find("filter_illegal: true"), 20, "filter_illegal: false");
  c.replace(c.find("stats_every: 50}"), 16, "stats_every: 50, " + train + "actors: 2}");
  return c;
}

TEST_F(PhysicsRunTest, TwoActorsAreTheSameRunToRunAndResumeBitExact) {
  std::string c = two_actors(*this, d, 8, "checkpoint_every: 1, checkpoint_interval_s: 0, ", "record: {every: 2}\n");
  const std::string f = test::write(d / "a.yaml", c);
  kill_and_resume(f, d / "ref", d / "run", {{kSteps, 0.05}, {kSteps, 0.3}, {kInCheckpoint, 3}, {kSteps, 0.2}});
  run_training(load_run_config(f), quiet_to(d / "again"));
  expect_same_run(d / "ref", d / "again");
  EXPECT_NE(read_text_file(d / "ref" / "config.resolved.yaml").find("actors: 2"), std::string::npos);
  // The rows are the episodes in order, and every step is counted once.
  const auto j = nlohmann::json::parse(read_text_file(d / "ref" / "summary.json"));
  const std::string csv = test::untimed(d / "ref" / "episodes.csv");
  std::istringstream rows(csv);
  std::string line;
  std::getline(rows, line);
  long long steps = 0;
  for (int ep = 1; std::getline(rows, line); ++ep) {
    EXPECT_EQ(line.substr(0, line.find(',')), std::to_string(ep));
    const std::size_t a = line.find(',') + 1;
    steps += std::stoll(line.substr(a, line.find(',', a) - a));
  }
  ASSERT_EQ(csv_header().substr(0, csv_header().find(',', csv_header().find(',') + 1)), "episode,steps");
  EXPECT_EQ(j["total_steps"].get<long long>(), steps);
  // The serial loop is another schedule, so another run (here: other episodes).
  c.replace(c.find(", actors: 2"), 11, "");
  run_training(load_run_config(test::write(d / "s.yaml", c)), quiet_to(d / "serial"));
  EXPECT_NE(test::untimed(d / "serial" / "episodes.csv"), csv);
}

// A stop (SIGINT) between ticks checkpoints both actors' episodes in flight; the resumed run is
// the uninterrupted one.
TEST_F(PhysicsRunTest, TwoActorsStopWithBothEpisodesInFlightAndResume) {
  const std::string c = two_actors(*this, d, 6, "checkpoint_every: 100, ");
  const RunConfig cfg = load_run_config(test::write(d / "a.yaml", c));
  run_training(cfg, quiet_to(d / "ref"));
  volatile std::sig_atomic_t stop = 0;
  RunOptions o = quiet_to(d / "run");
  o.stop = &stop;
  o.on_episode = [&](int ep, int, const ProgressStatus&) {
    if (ep == 2) stop = SIGINT;
  };
  const RunResult r = run_training(cfg, o);
  EXPECT_EQ(r.interrupted, SIGINT);
  EXPECT_EQ(r.episodes_done, 2);
  EXPECT_NE(r.stopped_at.find("in flight"), std::string::npos) << r.stopped_at;
  const Checkpoint ck = read_checkpoint((d / "run" / "checkpoint.bin").string());
  const LoopState L = decode_loop(ck.sections.loop, cfg);
  ASSERT_EQ(L.slots.size(), 2u);
  EXPECT_GT(L.slots[0].episode, 2);
  EXPECT_GT(L.slots[1].episode, 2);
  EXPECT_GT(L.slots[0].actions.size() + L.slots[1].actions.size(), 0u);
  resume_training((d / "run").string(), {}, quiet_to(d / "run"));
  expect_same_run(d / "ref", d / "run");
  // Another number of actors cannot take these episodes over.
  RunConfig three = cfg;
  three.train.actors = 3;
  EXPECT_THROW(decode_loop(ck.sections.loop, three), InputError);
}

TEST_F(RunTest, ResumingAFinishedRunDoesNothing) {
  const auto cfg = load_run_config(config(kQ, 5));
  run_training(cfg, quiet_to(d / "run"));
  const std::string before = read_text_file(d / "run" / "episodes.csv");
  const auto r = resume_training((d / "run").string(), {}, quiet_to(d / "run"));
  EXPECT_TRUE(r.already_finished);
  EXPECT_EQ(r.episodes_done, 5);
  EXPECT_EQ(read_text_file(d / "run" / "episodes.csv"), before);
  EXPECT_FALSE(fs::exists(d / "run" / ".rlnav.lock"));  // the resume's lock is gone too
}

TEST_F(RunTest, RefusesFoldersHoldingRunFilesAndBadResumes) {
  const auto cfg = load_run_config(config(kQ, 5));
  run_training(cfg, quiet_to(d / "run"));
  EXPECT_THROW(run_training(cfg, quiet_to(d / "run")), InputError);
  test::write(d / "other" / "summary.json", "{}");  // any run file, not only episodes.csv
  EXPECT_THROW(run_training(cfg, quiet_to(d / "other")), InputError);
  EXPECT_THROW(resume_training((d / "nowhere").string(), {}, quiet_to(d / "nowhere")), InputError);
  test::write(d / "half" / "config.resolved.yaml", read_text_file(d / "run" / "config.resolved.yaml"));
  try {
    resume_training((d / "half").string(), {}, quiet_to(d / "half"));
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no checkpoint.bin"), std::string::npos) << e.what();
  }
  // A cut CSV means the folder changed under the checkpoint.
  const std::string csv = read_text_file(d / "run" / "episodes.csv");
  test::write(d / "run" / "episodes.csv", csv.substr(0, csv.size() / 2));
  EXPECT_THROW(resume_training((d / "run").string(), {}, quiet_to(d / "run")), InputError);
}

TEST_F(RunTest, ChangedConfigNeedsTheFlagAndIsRecorded) {
  const auto cfg = load_run_config(config(kDdpgGrid, 40, "  checkpoint_every: 3\n  checkpoint_interval_s: 0\n"));
  const int st = in_child([&] { run_training(cfg, quiet_to(d / "run")); }, kSteps, 60);
  ASSERT_TRUE(killed(st));
  ResumeOptions ro;
  ro.overrides = {"agent.critic_lr=0.0005"};
  try {
    resume_training((d / "run").string(), ro, quiet_to(d / "run"));
    ADD_FAILURE();
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("agent.critic_lr: 0.001 -> 0.0005"), std::string::npos) << m;
    EXPECT_NE(m.find("--allow-config-change"), std::string::npos) << m;
  }
  // How often to checkpoint does not change results: no flag needed.
  ResumeOptions op;
  op.overrides = {"train.checkpoint_every=2", "train.checkpoint_interval_s=0"};
  const int st2 = in_child([&] { resume_training((d / "run").string(), op, quiet_to(d / "run")); }, kSteps, 20);
  ASSERT_TRUE(killed(st2));
  ro.allow_config_change = true;
  const auto r = resume_training((d / "run").string(), ro, quiet_to(d / "run"));
  EXPECT_EQ(r.rows.size(), 40u);
  const std::string log = read_text_file(d / "run" / "resume_changes.log");
  EXPECT_NE(log.find("agent.critic_lr: 0.001 -> 0.0005"), std::string::npos) << log;
  EXPECT_NE(read_text_file(d / "run" / "config.resolved.yaml").find("critic_lr: 0.0005"), std::string::npos);
}

// A lowered budget names train.episodes (it blamed checkpoint.bin), and an episodes.csv cut inside
// its header says so (it said the run was started by another version).
TEST_F(RunTest, ALoweredBudgetAndACutHeaderAreNamedForWhatTheyAre) {
  RunOptions o = quiet_to(d / "run");
  run_training(load_run_config(config(kQ, 10)), o);
  ResumeOptions ro;
  ro.overrides = {"train.episodes=3"};
  ro.allow_config_change = true;
  try {
    resume_training((d / "run").string(), ro, o);
    ADD_FAILURE() << "a run was shortened";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("key 'train.episodes': 3 is fewer than the 10 episodes"), std::string::npos) << m;
    EXPECT_EQ(m.find("checkpoint.bin"), std::string::npos) << m;
  }
  run_training(load_run_config(config(kQ, 20, "  checkpoint_every: 5\n  checkpoint_interval_s: 0\n")), quiet_to(d / "cut"));
  fs::resize_file(d / "cut" / "episodes.csv", 30);
  fs::remove(d / "cut" / "summary.json");
  try {
    resume_training((d / "cut").string(), {}, quiet_to(d / "cut"));
    ADD_FAILURE() << "resumed on a cut header";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cut short inside its header"), std::string::npos) << e.what();
  }
}

TEST_F(RunTest, NonFiniteLearningStopsNamingItAndKeepsTheLastCheckpoint) {
  const auto cfg = load_run_config(config(kDdpgGrid, 40, "  checkpoint_every: 1\n  checkpoint_interval_s: 0\n"), {"agent.critic_lr=1e30", "agent.actor_lr=1e30"});
  try {
    run_training(cfg, quiet_to(d / "run"));
    FAIL() << "expected divergence";
  } catch (const InputError&) {
    FAIL() << "a divergence is not bad input";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("episode "), std::string::npos) << m;
    EXPECT_NE(m.find("not finite"), std::string::npos) << m;
    EXPECT_NE(m.find("is intact"), std::string::npos) << m;
  }
  const Checkpoint c = read_checkpoint((d / "run" / "checkpoint.bin").string());  // intact and valid
  EXPECT_GT(c.data.size(), 0u);
  ResumeOptions ro;
  ro.overrides = {"agent.critic_lr=0.001", "agent.actor_lr=0.001"};
  ro.allow_config_change = true;
  EXPECT_NO_THROW(resume_training((d / "run").string(), ro, quiet_to(d / "run")));
}

TEST_F(RunTest, AFullDiskStopsTheRunAndItResumesExactly) {
  const std::string file = config(kDdpgGrid, 16, "  checkpoint_every: 1\n  checkpoint_interval_s: 0\n");
  const auto cfg = load_run_config(file);
  run_training(cfg, quiet_to(d / "ref"));
  RunConfig one = cfg;
  one.train.episodes = 1;
  run_training(one, quiet_to(d / "one"));
  const auto small = fs::file_size(d / "one" / "checkpoint.bin"), big = fs::file_size(d / "ref" / "checkpoint.bin");
  ASSERT_LT(small + 1000, big);
  // The file-size limit acts like a full disk for every file the run writes.
  const int st = in_child([&] {
    ::signal(SIGXFSZ, SIG_IGN);
    const rlim_t lim = (small + big) / 2;
    const rlimit r{lim, lim};
    ::setrlimit(RLIMIT_FSIZE, &r);
    try {
      run_training(cfg, quiet_to(d / "run"));
    } catch (const std::runtime_error& e) {
      const std::string m = e.what();
      ::_exit(m.find("is intact") != std::string::npos ? 42 : 43);
    }
    ::_exit(44);
  });
  ASSERT_TRUE(WIFEXITED(st));
  ASSERT_EQ(WEXITSTATUS(st), 42);
  EXPECT_NO_THROW(read_checkpoint((d / "run" / "checkpoint.bin").string()));
  resume_training((d / "run").string(), {}, quiet_to(d / "run"));
  expect_same_run(d / "ref", d / "run");
}

TEST_F(RunTest, OneWriterPerFolderAndAStaleLockDoesNotBlockResume) {
  const auto cfg = load_run_config(config(kDdpgGrid, 100000));
  const pid_t pid = ::fork();
  if (pid == 0) {
    try {
      run_training(cfg, quiet_to(d / "run"));
    } catch (...) {
    }
    ::_exit(0);
  }
  // The child holds the lock once its first checkpoint exists.
  const auto t0 = std::chrono::steady_clock::now();
  while (!fs::exists(d / "run" / "checkpoint.bin") && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(60))
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_TRUE(fs::exists(d / "run" / "checkpoint.bin"));
  try {
    resume_training((d / "run").string(), {}, quiet_to(d / "run"));
    ADD_FAILURE() << "a second writer was let in";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("in use by another rlnav process (pid " + std::to_string(pid)), std::string::npos)
        << e.what();
  }
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ResumeOptions ro;
  ro.overrides = {"train.episodes=3"};
  ro.allow_config_change = true;
  // The dead process's lock file is still there; it does not block.
  EXPECT_TRUE(fs::exists(d / "run" / ".rlnav.lock"));
  try {
    resume_training((d / "run").string(), ro, quiet_to(d / "run"));
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).find("in use"), std::string::npos) << e.what();
  }
}

}  // namespace rlnav::exp
