#include "experiments/run/run_dir.hpp"

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "core/fs.hpp"
#include "experiments/run/trainer.hpp"
#include "experiments/run/config.hpp"
#include "test_util.hpp"

namespace rlnav::exp {

namespace fs = std::filesystem;

TEST(RunDir, StateFollowsTheFilesARunWrites) {
  const auto d = test::temp_dir();
  const RunDir r(d / "run");
  EXPECT_EQ(r.state(), RunDir::State::Empty);  // no folder
  fs::create_directories(r.path());
  EXPECT_EQ(r.state(), RunDir::State::Empty);
  EXPECT_EQ(r.held_run_file(), "");
  test::write(r.config(), "x");
  EXPECT_EQ(r.held_run_file(), "config.resolved.yaml");
  EXPECT_EQ(r.state(), RunDir::State::Empty);  // no checkpoint: nothing to resume
  test::write(r.checkpoint(), "x");
  EXPECT_EQ(r.state(), RunDir::State::Started);
  test::write(r.summary(), "{}");
  EXPECT_EQ(r.state(), RunDir::State::Finished);
}

TEST(RunDir, RecordingsAreNamedAndListedByKind) {
  const auto d = test::temp_dir();
  const RunDir r(d);
  EXPECT_EQ(r.recording("train", 12).filename(), "train_000012.json");
  EXPECT_EQ(RunDir::test_recording_name(3), "test_000003.json");
  EXPECT_TRUE(r.recorded("train").empty());
  for (const char* f : {"train_000050.json", "train_000007.json", "eval_000007.json", "train_x.json", "notes.txt"})
    test::write(r.recordings() / f, "{}");
  EXPECT_EQ(r.recorded("train"), (std::vector<std::uint64_t>{7, 50}));
  EXPECT_EQ(r.recorded("eval"), (std::vector<std::uint64_t>{7}));
}

TEST(RunDir, AFinishedRunIsReadBackOnce) {
  const auto d = test::temp_dir();
  test::write(d / "maze.txt", "S.#....\n..#.##.\n..#..#.\n.....#G\n");
  test::write(d / "maze.yaml", "map: maze.txt\ncell_size: 0.25\nmax_steps: 60\n");
  const std::string cfg = test::write(d / "c.yaml", "world: maze.yaml\nseed: 1\nagent:\n  type: q_learning\n"
                                                     "  epsilon: {schedule: fixed, value: 0.1}\ntrain: {episodes: 12}\n");
  RunOptions o;
  o.out_dir = (d / "run").string();
  o.quiet = true;
  const RunResult res = run_training(load_run_config(cfg), o);
  const FinishedRun f = RunDir(d / "run").read();
  ASSERT_EQ(f.rows.size(), 12u);
  EXPECT_EQ(f.metrics.episodes_to_converge, res.metrics.episodes_to_converge);
  EXPECT_EQ(f.summary.at("episodes"), 12);
  EXPECT_THROW(RunDir(d / "nothing").read(), InputError);
  test::write(d / "broken" / "summary.json", "{not json");
  EXPECT_THROW(RunDir(d / "broken").read(), InputError);
}

TEST(RunDir, AFolderKilledBeforeItsFirstCheckpointIsMovedAsideNeverDeleted) {
  const auto d = test::temp_dir();
  const RunDir r(d / "run");
  test::write(r.config(), "started");
  r.move_aside_if_empty();
  EXPECT_FALSE(fs::exists(r.path()));
  EXPECT_EQ(read_text_file(d / "run.incomplete" / "config.resolved.yaml"), "started");
  test::write(r.config(), "again");
  r.move_aside_if_empty();
  EXPECT_TRUE(fs::exists(d / "run.incomplete2"));
  test::write(r.checkpoint(), "x");  // something to resume: left alone
  r.move_aside_if_empty();
  EXPECT_TRUE(fs::exists(r.checkpoint()));
}

}  // namespace rlnav::exp
