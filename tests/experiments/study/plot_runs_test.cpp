#include "experiments/study/plot_runs.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "core/error.hpp"
#include "core/fs.hpp"
#include "experiments/run/config.hpp"
#include "experiments/run/trainer.hpp"
#include "experiments/study/jobs.hpp"
#include "test_util.hpp"

namespace rlnav::exp {

namespace fs = std::filesystem;

// Two run folders, one of them copied elsewhere: their curves side by side in one figure, with
// the numbers it draws beside it.
TEST(PlotRuns, RunFoldersCopiedOrNotAreDrawnSideBySide) {
  const auto d = test::temp_dir();
  test::write(d / "maze.txt", "S.#....\n..#.##.\n..#..#.\n.....#G\n");
  test::write(d / "maze.yaml", "map: maze.txt\ncell_size: 0.25\nmax_steps: 60\n");
  const std::string cfg = test::write(d / "q.yaml", "world: maze.yaml\nagent: {type: q_learning, epsilon: {schedule: fixed, value: 0.1}}\n"
                                                    "train: {episodes: 12}\n");
  for (const char* r : {"a/run", "b/run"}) {
    RunOptions o;
    o.out_dir = (d / r).string();
    o.quiet = true;
    run_training(load_run_config(cfg), o);
  }
  fs::create_directories(d / "copied");
  fs::copy(d / "b" / "run", d / "copied" / "b", fs::copy_options::recursive);
  const std::string out = (d / "fig" / "curves.png").string();
  fs::create_directories(d / "fig");
  std::string csv_file;
  try {
    csv_file = plot_runs({(d / "a" / "run").string(), (d / "copied" / "b").string()}, out);
  } catch (const NoAnswer& e) {
    GTEST_SKIP() << e.what();  // no python3 with matplotlib here
  }
  EXPECT_TRUE(fs::exists(out));
  const std::string csv = read_text_file(csv_file);
  EXPECT_EQ(csv.rfind("run,episode,success,return,steps,wall_time_s\n", 0), 0u);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 2 * 12);
  EXPECT_NE(csv.find("\nrun,1,"), std::string::npos);
  EXPECT_NE(csv.find("\nb,12,"), std::string::npos);
  // Two folders both named run are told apart by their parents.
  plot_runs({(d / "a" / "run").string(), (d / "b" / "run").string()}, out);
  const std::string two = read_text_file(csv_file);
  EXPECT_NE(two.find("\na/run,1,"), std::string::npos) << two.substr(0, 200);
  EXPECT_NE(two.find("\nb/run,1,"), std::string::npos);
  EXPECT_THROW(plot_runs({(d / "nothing").string()}, out), InputError);
  EXPECT_THROW(plot_runs({(d / "fig").string()}, out), InputError);  // a folder without episodes.csv
  EXPECT_THROW(plot_runs({(d / "a" / "run").string()}, (d / "x.jpg").string()), InputError);
  EXPECT_THROW(plot_runs({}, out), InputError);
}

}  // namespace rlnav::exp
