#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "core/fs.hpp"
#include "experiments/paper/reproduce.hpp"
#include "test_util.hpp"

namespace rlnav::exp {

namespace fs = std::filesystem;

namespace {

std::string grid_text(const std::string& perturbations, const std::string& planners = "pure_pursuit, pure_pursuit@randomized") {
  const std::string w = test::source_dir() + "/worlds/paper30.yaml";
  return "episodes: 2\nplanners: [" + planners + "]\ntasks:\n  paper: {worlds: [" + w + "]}\nperturbations:\n" + perturbations;
}

std::string error_of(const std::string& text) {
  const auto d = test::temp_dir();
  try {
    load_perturbation_grid(test::write(d / "grid.yaml", text));
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(ReproduceRobustness, TheShippedGridLoadsAndMistakesAreNamed) {
  const PerturbationGrid g = load_perturbation_grid(test::source_dir() + "/experiments/robustness/perturbations.yaml");
  EXPECT_EQ(g.tasks.size(), 2u);
  EXPECT_TRUE(g.tasks[1].random_pairs);
  EXPECT_GE(g.cells.size(), 30u);
  for (const auto& c : g.cells) {
    EXPECT_TRUE(c.perturb.any()) << c.key;
    EXPECT_LE(c.strength, c.strengths);
  }
  EXPECT_NE(error_of(grid_text("  latency_s: 0.1\n")).find("expected a list of 1 to 5 strengths"), std::string::npos);
  EXPECT_NE(error_of(grid_text("  latncy_s: [0.1]\n")).find("unknown randomization 'latncy_s'"), std::string::npos);
  EXPECT_NE(error_of(grid_text("  latency_s: [0.1, 20]\n")).find("perturbations.latency_s'[1]: must be within [0, 10] s"),
            std::string::npos);
  EXPECT_NE(error_of("episodes: 2\ntasks: {paper: {worlds: [nowhere.yaml]}}\nperturbations: {latency_s: [0.1]}\n")
                .find("file not found"),
            std::string::npos);
  EXPECT_NE(error_of("planners: [astar]\ntasks: {}\n").find("expected one of the planners"), std::string::npos);
  EXPECT_NE(error_of("planners: [astar@randomized]\ntasks: {}\n").find("expected one of the planners"), std::string::npos);
  EXPECT_NE(error_of("planners: [dwa@]\ntasks: {}\n").find("'dwa@' names no variant after '@'"), std::string::npos);
  EXPECT_NE(error_of("planners: [dwa, dwa]\ntasks: {}\n").find("'dwa' is listed twice"), std::string::npos);
  EXPECT_EQ(load_perturbation_grid(test::write(test::temp_dir() / "g.yaml", grid_text("  latency_s: [0.1]\n"))).planners,
            (std::vector<std::string>{"pure_pursuit", "pure_pursuit@randomized"}));
  EXPECT_NE(error_of(grid_text("  latency_s: [0.1]\nextra: 1\n")).find("extra"), std::string::npos);
}

TEST(ReproduceRobustness, PoliciesAndAPlannerAreEvaluatedUnderEachCell) {
  if (test::under_sanitizer()) GTEST_SKIP() << "physics runs in child processes: in the Release pass only";
  if (!test::have_matplotlib()) GTEST_SKIP() << "python3-matplotlib not installed";
  const auto d = test::temp_dir();
  ReproduceOptions o;
  o.seeds = 1;
  o.jobs = 2;
  o.episodes = 2;
  o.rlnav_exe = std::string(RLNAV_BINARY_DIR) + "/bin/rlnav";
  o.perturbations = test::write(d / "grid.yaml", grid_text("  action_delay_steps: [1, 3]\n  lidar_range_offset_m: [0.05]\n"));
  o.out = (d / "rob").string();
  ASSERT_EQ(reproduce_robustness(o), 0);
  for (const char* f : {"report.md", "robustness.csv", "robustness_runs.csv", "robustness.png",
                        "trials/randomized/seed0/robustness/paper__action_delay_steps_2.json",
                        "planners/pure_pursuit/paper__nominal.json", "planners/pure_pursuit@randomized/paper__nominal.json"})
    EXPECT_TRUE(fs::exists(d / "rob" / f)) << f;
  const auto ev = nlohmann::json::parse(read_text_file(d / "rob" / "trials" / "nominal" / "seed0" / "robustness" /
                                                       "paper__action_delay_steps_2.json"));
  EXPECT_EQ(ev.at("episodes"), 2);
  EXPECT_EQ(ev.at("perturb").at("action_delay_steps"), 3);
  const std::string csv = read_text_file(d / "rob" / "robustness.csv");
  // nominal + 3 cells for each of nominal, randomized and the two planners.
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 4 * 4) << csv;
  EXPECT_NE(csv.find("paper,pure_pursuit@randomized,action_delay_steps,2,\"3\""), std::string::npos) << csv;
  EXPECT_NE(csv.find("paper,pure_pursuit,action_delay_steps,2,\"3\""), std::string::npos) << csv;
  const std::string md = read_text_file(d / "rob" / "report.md");
  EXPECT_NE(md.find("## At the middle strength"), std::string::npos);
  EXPECT_NE(md.find("`action_delay_steps=3`"), std::string::npos) << md;
  EXPECT_NE(md.find("- `pure_pursuit`: the classical planner (docs/planners.md) on the env of `physics_improved_ddpg_random.yaml`"),
            std::string::npos) << md;
  EXPECT_NE(md.find("- `pure_pursuit@randomized`: the classical planner (docs/planners.md) on the env of "
                    "`physics_improved_ddpg_randomized.yaml`"),
            std::string::npos) << md;
  // Run again: every evaluation is found finished and kept.
  const auto before = fs::last_write_time(d / "rob" / "planners" / "pure_pursuit" / "paper__nominal.json");
  ASSERT_EQ(reproduce_robustness(o), 0);
  EXPECT_EQ(fs::last_write_time(d / "rob" / "planners" / "pure_pursuit" / "paper__nominal.json"), before);
  // A changed strength is evaluated again, not taken for the old one's result.
  test::write(o.perturbations, grid_text("  action_delay_steps: [1, 2]\n  lidar_range_offset_m: [0.05]\n"));
  ASSERT_EQ(reproduce_robustness(o), 0);
  EXPECT_EQ(fs::last_write_time(d / "rob" / "planners" / "pure_pursuit" / "paper__nominal.json"), before);
  const auto again = nlohmann::json::parse(read_text_file(d / "rob" / "planners" / "pure_pursuit" / "paper__action_delay_steps_2.json"));
  EXPECT_EQ(again.at("perturb").at("action_delay_steps"), 2);
}

TEST(ReproduceRobustness, APlannerOnAVariantThatIsNotThereIsRefusedBeforeTraining) {
  if (!test::have_matplotlib()) GTEST_SKIP() << "python3-matplotlib not installed (checked first)";
  const auto d = test::temp_dir();
  ReproduceOptions o;
  o.seeds = 1;
  o.episodes = 2;
  o.rlnav_exe = std::string(RLNAV_BINARY_DIR) + "/bin/rlnav";
  o.perturbations = test::write(d / "grid.yaml", grid_text("  latency_s: [0.1]\n", "pure_pursuit@randomised"));
  o.out = (d / "rob").string();
  try {
    reproduce_robustness(o);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("planners: 'pure_pursuit@randomised': "), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("has no variant 'randomised' (its variants: nominal, randomized)"), std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(fs::exists(d / "rob" / "trials"));
}

}  // namespace rlnav::exp
