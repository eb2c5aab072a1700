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

TEST(ReproducePhysics, TheComparisonRunsAsASweepWithEvaluationsInChildren) {
  if (test::under_sanitizer()) GTEST_SKIP() << "physics runs in child processes: in the Release pass only";
  if (!test::have_matplotlib()) GTEST_SKIP() << "python3-matplotlib not installed";
  const auto d = test::temp_dir();
  ReproduceOptions o;
  o.seeds = 1;
  o.jobs = 2;
  o.episodes = 2;
  o.eval_episodes = 2;
  o.only = {"ddpg", "td3"};
  o.rlnav_exe = std::string(RLNAV_BINARY_DIR) + "/bin/rlnav";
  o.out = (d / "phys").string();
  ASSERT_EQ(reproduce_physics(o), 0);
  for (const char* f : {"manifest.json", "report.md", "comparison.csv", "trials/ddpg/seed0/summary.json",
                        "trials/td3/seed0/eval_paper.json", "trials.csv"})
    EXPECT_TRUE(fs::exists(d / "phys" / f)) << f;
  // Each evaluation ran in a child of this process and wrote the eval JSON's keys (not a log to parse).
  const auto ev = nlohmann::json::parse(read_text_file(d / "phys" / "trials" / "td3" / "seed0" / "eval_random.json"));
  EXPECT_EQ(ev.at("episodes"), 2);
  EXPECT_EQ(ev.at("random_pairs"), true);
  EXPECT_TRUE(ev.contains("success_ci95") && ev.contains("wall_time_s"));
  const std::string csv = read_text_file(d / "phys" / "comparison.csv");
  EXPECT_NE(csv.find("\nddpg,1,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("\ntd3,1,"), std::string::npos) << csv;
  EXPECT_EQ(read_text_file(d / "phys" / "report.md").find("improved_ddpg_no_"), std::string::npos);
}

}  // namespace rlnav::exp
