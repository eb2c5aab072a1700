#include "experiments/reproduce.hpp"

#include <gtest/gtest.h>

#include <fstream>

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
  const auto d = test::temp_dir();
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
  // Running again into the same report folder replaces it.
  ASSERT_EQ(reproduce_paper(o), 0);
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
