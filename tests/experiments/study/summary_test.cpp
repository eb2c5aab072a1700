#include "experiments/study/summary.hpp"

#include <gtest/gtest.h>

#include <cstdio>

#include "core/error.hpp"
#include "core/fs.hpp"
#include "experiments/study/sweep.hpp"
#include "test_util.hpp"

namespace rlnav::exp {

namespace fs = std::filesystem;

// Two configurations x two seeds of a small Q-learning sweep: one row per trial and per
// configuration, curves, profiles, the probability of improvement between the two.
TEST(Summary, TrialsConfigurationsCurvesAndProfiles) {
  const auto d = test::temp_dir();
  test::write(d / "maze.txt", "S.#....\n..#.##.\n..#..#.\n.....#G\n");
  test::write(d / "maze.yaml", "map: maze.txt\ncell_size: 0.25\nmax_steps: 60\n");
  test::write(d / "q.yaml", "world: maze.yaml\nagent:\n  type: q_learning\n  epsilon: {schedule: fixed, value: 0.1}\n"
                            "train: {episodes: 25}\n");
  const std::string spec = test::write(d / "s.yaml", "configs: [q.yaml]\ngrid: {agent.alpha: [0.1, 0.5]}\nseeds: [0, 1]\n");
  SweepOptions o;
  o.out = (d / "sw").string();
  o.jobs = 2;
  ASSERT_EQ(run_sweep(spec, o), 0);
  fs::remove(d / "sw" / "summary.md");
  summarize_sweep(o.out);
  const std::string trials = read_text_file(d / "sw" / "trials.csv");
  EXPECT_EQ(std::count(trials.begin(), trials.end(), '\n'), 5);  // header + 4 trials
  EXPECT_NE(trials.find(",done,"), std::string::npos);
  const std::string summary = read_text_file(d / "sw" / "summary.csv");
  EXPECT_EQ(std::count(summary.begin(), summary.end(), '\n'), 3);
  EXPECT_NE(read_text_file(d / "sw" / "summary.md").find("Probability of improvement"), std::string::npos);
  // Two seeds give no interval, and a 25-episode budget is named against the 50-episode window
  // (summary.md said "1 [1, 1]" and "last 50 episodes" for such runs).
  const std::string md = read_text_file(d / "sw" / "summary.md");
  EXPECT_NE(md.find("(2 seeds: no interval)"), std::string::npos) << md;
  EXPECT_EQ(md.find(" [0"), std::string::npos) << md;
  EXPECT_NE(md.find("these configurations ran fewer, so their success is that of every evaluation of the run: "
                    "q__alpha=0.1 (25) q__alpha=0.5 (25) episodes."),
            std::string::npos) << md;
  EXPECT_NE(md.find("(too few seeds)"), std::string::npos) << md;
  EXPECT_NE(summary.find(",,"), std::string::npos) << summary;  // empty interval columns
  EXPECT_NE(read_text_file(d / "sw" / "profiles.csv").find("\nq__alpha=0.5,"), std::string::npos);
  const std::string curves = read_text_file(d / "sw" / "curves.csv");
  EXPECT_GT(curves.size(), 100u);
  // Every curve starts at episode 1 and says whether its return is shaped (q.yaml: no).
  EXPECT_NE(curves.find(",wall_time_s,shaped\n"), std::string::npos);
  EXPECT_NE(curves.find("\nq__alpha=0.1,,1,2,"), std::string::npos) << curves;
  EXPECT_NE(curves.find(",0\n"), std::string::npos);
  // sweep status: one line per trial, then the counts.
  std::fflush(stdout);
  testing::internal::CaptureStdout();
  EXPECT_EQ(sweep_status(o.out), 0);
  const std::string out = testing::internal::GetCapturedStdout();
  EXPECT_NE(out.find("4 trials: 4 done"), std::string::npos) << out;
  EXPECT_THROW(sweep_status((d / "nothing").string()), InputError);
}

}  // namespace rlnav::exp
