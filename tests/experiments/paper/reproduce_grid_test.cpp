#include "experiments/paper/reproduce.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/error.hpp"
#include "core/fs.hpp"
#include "test_util.hpp"

namespace rlnav::exp {

namespace fs = std::filesystem;

TEST(Reproduce, SmallComparisonWritesTableReportAndPlot) {
  if (!test::have_matplotlib()) GTEST_SKIP() << "python3-matplotlib not installed";
  const auto d = test::temp_dir() / "it's a folder; echo oops";  // quotes and shell words reach no shell
  ReproduceOptions o;
  o.out = (d / "rep").string();
  o.seeds = 2;
  o.jobs = 2;
  o.episodes = 25;
  o.only = {"q_learning", "dyna_q"};
  o.rlnav_exe = std::string(RLNAV_BINARY_DIR) + "/bin/rlnav";
  ASSERT_EQ(reproduce_paper(o), 0);
  const std::string csv = read_text_file(d / "rep" / "comparison.csv");
  EXPECT_EQ(csv.rfind("algorithm,panel,budget,seeds,converged,", 0), 0u);
  for (const char* col : {"episodes_to_converge_iqm_ci_low", "episodes_to_converge_mean_ci_high", "steps_to_converge_mean",
                          "path_ratio", "cpu_s_to_converge_mean", "illegal_action_rate", "final_success_ci_low"})
    EXPECT_NE(csv.find(col), std::string::npos) << col;
  EXPECT_NE(csv.find("\nq_learning,the paper's algorithms,25,2,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("\ndyna_q,the paper's algorithms,25,2,"), std::string::npos) << csv;
  const std::string md = read_text_file(d / "rep" / "report.md");
  EXPECT_NE(md.find("episodes to converge"), std::string::npos);
  EXPECT_NE(md.find("curves.png"), std::string::npos);
  EXPECT_EQ(md.find("improved_ddpg_no_"), std::string::npos);  // the report describes what ran, nothing else
  EXPECT_GT(fs::file_size(d / "rep" / "curves.png"), 1000u);
  EXPECT_TRUE(fs::exists(d / "rep" / "trials" / "q_learning" / "seed1" / "episodes.csv"));
  EXPECT_TRUE(fs::exists(d / "rep" / "manifest.json"));  // an ordinary sweep folder
  // Running again into the same report folder reuses the finished runs (never deletes them)
  // and writes the same table.
  const auto stamp = fs::last_write_time(d / "rep" / "trials" / "q_learning" / "seed1" / "summary.json");
  ASSERT_EQ(reproduce_paper(o), 0);
  EXPECT_EQ(read_text_file(d / "rep" / "comparison.csv"), csv);
  EXPECT_EQ(fs::last_write_time(d / "rep" / "trials" / "q_learning" / "seed1" / "summary.json"), stamp);
  // Other arguments would mix two studies in one folder: refused.
  o.episodes = 30;
  EXPECT_THROW(reproduce_paper(o), InputError);
}

// A CSV without its CPU and wall-time columns, which differ between any two runs.
static std::string without_cpu(const std::string& csv) {
  std::istringstream in(csv);
  std::string line, out;
  std::vector<bool> keep;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, ',')) f.push_back(c);
    if (keep.empty())
      for (const auto& h : f) keep.push_back(h.rfind("cpu_s", 0) != 0 && h != "wall_time_s");
    for (std::size_t i = 0; i < f.size(); ++i)
      if (i < keep.size() && keep[i]) out += f[i] + ",";
    out += "\n";
  }
  return out;
}

TEST(Reproduce, AnInterruptedStudyResumesItsRunsToTheSameReport) {
  if (test::under_sanitizer()) GTEST_SKIP() << "two whole studies: in the Release pass only";
  if (!test::have_matplotlib()) GTEST_SKIP() << "python3-matplotlib not installed";
  const auto d = test::temp_dir();
  ReproduceOptions o;
  o.seeds = 2;
  o.jobs = 2;
  o.episodes = 30;
  o.only = {"sarsa", "improved_ddpg"};
  o.rlnav_exe = std::string(RLNAV_BINARY_DIR) + "/bin/rlnav";
  o.out = (d / "clean").string();
  ASSERT_EQ(reproduce_paper(o), 0);
  // Every run killed part way (SIGKILL from the fault-injection hook): the study fails...
  o.out = (d / "cut").string();
  ::setenv("RLNAV_FAULT_KILL_AFTER_STEPS", "400", 1);
  EXPECT_THROW(reproduce_paper(o), std::runtime_error);
  ::unsetenv("RLNAV_FAULT_KILL_AFTER_STEPS");
  EXPECT_FALSE(fs::exists(d / "cut" / "trials" / "improved_ddpg" / "seed0" / "summary.json"));
  EXPECT_TRUE(fs::exists(d / "cut" / "trials" / "improved_ddpg" / "seed0" / "checkpoint.bin"));
  // ...and started again with the same arguments resumes them to the same table and curves.
  ASSERT_EQ(reproduce_paper(o), 0);
  EXPECT_EQ(without_cpu(read_text_file(d / "cut" / "comparison.csv")), without_cpu(read_text_file(d / "clean" / "comparison.csv")));
  EXPECT_EQ(without_cpu(read_text_file(d / "cut" / "curves.csv")), without_cpu(read_text_file(d / "clean" / "curves.csv")));
}

// docs/results/paper.md's numbers come from `rlnav reproduce paper`; a slice of it (every algorithm, 2 seeds,
// 40 episodes) is compared with a stored table, so a change of learning results is noticed.
// After an intended change: RLNAV_UPDATE_GOLDEN=1 rewrites the file (then regenerate docs/results/paper.md's
// numbers with the full command).
TEST(Reproduce, ASliceOfThePaperComparisonMatchesItsGoldenTable) {
  if (test::under_sanitizer()) GTEST_SKIP() << "30 runs: in the Release pass only";
  if (!test::have_matplotlib()) GTEST_SKIP() << "python3-matplotlib not installed";
#ifndef RLNAV_X86_64_V3
  GTEST_SKIP() << "the golden table is for the default x86-64-v3 build (docs/determinism.md)";
#endif
  const auto d = test::temp_dir();
  ReproduceOptions o;
  o.seeds = 2;
  o.jobs = 2;
  o.episodes = 40;
  o.rlnav_exe = std::string(RLNAV_BINARY_DIR) + "/bin/rlnav";
  o.out = (d / "slice").string();
  ASSERT_EQ(reproduce_paper(o), 0);
  const std::string got = without_cpu(read_text_file(d / "slice" / "comparison.csv"));
  const fs::path golden = fs::path(test::source_dir()) / "tests" / "experiments" / "golden" / "paper_grid_seeds2_episodes40.csv";
  if (std::getenv("RLNAV_UPDATE_GOLDEN")) write_file_atomic(golden, got);
  EXPECT_EQ(got, read_text_file(golden)) << "learning results changed: if intended, rerun with RLNAV_UPDATE_GOLDEN=1 and "
                                            "regenerate docs/results/paper.md's numbers";
}

// The physics comparison is the shipped sweep experiments/sweeps/paper_physics.yaml too: a slice
// (two algorithms, one seed, two episodes, two test episodes) gives a sweep folder and the report.
TEST(Reproduce, RefusesAForeignFolderAndUnknownAlgorithms) {
  const auto d = test::temp_dir();
  test::write(d / "rep" / "notes.txt", "mine");
  ReproduceOptions o;
  o.out = (d / "rep").string();
  o.seeds = 1;
  if (!test::have_matplotlib()) GTEST_SKIP() << "python3-matplotlib not installed";
  o.only = {"q_learning"};
  EXPECT_THROW(reproduce_paper(o), InputError);
  o.only = {"dqn"};
  EXPECT_THROW(reproduce_paper(o), InputError);
}

}  // namespace rlnav::exp
