#include "experiments/reproduce.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "core/error.hpp"
#include "core/fs.hpp"
#include "test_util.hpp"

namespace rlnav::exp {

namespace fs = std::filesystem;

static bool have_matplotlib() {
  return std::system("/usr/bin/python3 -c 'import matplotlib' > /dev/null 2>&1") == 0 ||
         std::system("python3 -c 'import matplotlib' > /dev/null 2>&1") == 0;
}

TEST(Reproduce, SmallComparisonWritesTableReportAndPlot) {
  if (!have_matplotlib()) GTEST_SKIP() << "python3-matplotlib not installed";
  const auto d = test::temp_dir() / "it's a folder; echo oops";  // quotes and shell words reach no shell
  ReproduceOptions o;
  o.out = (d / "rep").string();
  o.seeds = 2;
  o.jobs = 2;
  o.episodes = 25;
  o.only = {"q_learning", "dyna_q"};
  o.rlnav_exe = std::string(RLNAV_BINARY_DIR) + "/bin/rlnav";
  ASSERT_EQ(reproduce_paper(o), 0);
  const std::string csv = read_text_file(d / "rep" / "summary.csv");
  EXPECT_EQ(csv.rfind("algorithm,seeds,final_success,", 0), 0u);
  for (const char* col : {"episodes_to_converge_ci_low", "episodes_to_converge_ci_high", "path_ratio",
                          "cpu_s_to_converge", "illegal_action_rate"})
    EXPECT_NE(csv.find(col), std::string::npos) << col;
  EXPECT_NE(csv.find("\nq_learning,2,"), std::string::npos);
  EXPECT_NE(csv.find("\ndyna_q,2,"), std::string::npos);
  const std::string md = read_text_file(d / "rep" / "report.md");
  EXPECT_NE(md.find("episodes_to_converge"), std::string::npos);
  EXPECT_NE(md.find("learning_curves.png"), std::string::npos);
  EXPECT_GT(fs::file_size(d / "rep" / "learning_curves.png"), 1000u);
  EXPECT_TRUE(fs::exists(d / "rep" / "runs" / "q_learning" / "seed1" / "episodes.csv"));
  // Running again into the same report folder reuses the finished runs (never deletes them)
  // and writes the same table.
  const std::string summary = read_text_file(d / "rep" / "summary.csv");
  const auto stamp = fs::last_write_time(d / "rep" / "runs" / "q_learning" / "seed1" / "summary.json");
  ASSERT_EQ(reproduce_paper(o), 0);
  EXPECT_EQ(read_text_file(d / "rep" / "summary.csv"), summary);
  EXPECT_EQ(fs::last_write_time(d / "rep" / "runs" / "q_learning" / "seed1" / "summary.json"), stamp);
  // Other arguments would mix two studies in one folder: refused.
  o.episodes = 30;
  EXPECT_THROW(reproduce_paper(o), InputError);
}

// summary.csv without its CPU-time columns, which differ between any two runs.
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
      for (const auto& h : f) keep.push_back(h.rfind("cpu_s", 0) != 0);
    for (std::size_t i = 0; i < f.size(); ++i)
      if (i < keep.size() && keep[i]) out += f[i] + ",";
    out += "\n";
  }
  return out;
}

TEST(Reproduce, AnInterruptedStudyResumesItsRunsToTheSameReport) {
  if (test::under_sanitizer()) GTEST_SKIP() << "two whole studies: in the Release pass only";
  if (!have_matplotlib()) GTEST_SKIP() << "python3-matplotlib not installed";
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
  EXPECT_FALSE(fs::exists(d / "cut" / "runs" / "improved_ddpg" / "seed0" / "summary.json"));
  EXPECT_TRUE(fs::exists(d / "cut" / "runs" / "improved_ddpg" / "seed0" / "checkpoint.bin"));
  // ...and started again with the same arguments resumes them to the same table and curves.
  ASSERT_EQ(reproduce_paper(o), 0);
  EXPECT_EQ(without_cpu(read_text_file(d / "cut" / "summary.csv")), without_cpu(read_text_file(d / "clean" / "summary.csv")));
  EXPECT_EQ(read_text_file(d / "cut" / "curves.csv"), read_text_file(d / "clean" / "curves.csv"));
}

TEST(Reproduce, RefusesAForeignFolderAndUnknownAlgorithms) {
  const auto d = test::temp_dir();
  test::write(d / "rep" / "notes.txt", "mine");
  ReproduceOptions o;
  o.out = (d / "rep").string();
  o.seeds = 1;
  if (!have_matplotlib()) GTEST_SKIP() << "python3-matplotlib not installed";
  o.only = {"q_learning"};
  EXPECT_THROW(reproduce_paper(o), InputError);
  o.only = {"dqn"};
  EXPECT_THROW(reproduce_paper(o), InputError);
}

}  // namespace rlnav::exp
