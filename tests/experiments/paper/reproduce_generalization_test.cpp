#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "core/fs.hpp"
#include "experiments/paper/reproduce.hpp"
#include "test_util.hpp"

namespace rlnav::exp {

namespace fs = std::filesystem;

namespace {

std::string suites_text(const std::string& suites) {
  return "planners: [pure_pursuit]\nsuites:\n  paper30: {worlds: [" + test::source_dir() + "/worlds/paper30.yaml], episodes: 1}\n" +
         suites;
}

std::string error_of(const std::string& text) {
  const auto d = test::temp_dir();
  try {
    load_generalization_suites(test::write(d / "suites.yaml", text));
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

void expect_error(const std::string& text, const std::string& part) {
  const std::string e = error_of(text);
  EXPECT_NE(e.find(part), std::string::npos) << "expected '" << part << "' in: " << e;
}

}  // namespace

TEST(ReproduceGeneralization, TheShippedSuitesLoadAndMistakesAreNamed) {
  const GeneralizationSuites g = load_generalization_suites(test::source_dir() + "/experiments/generalization/suites.yaml");
  EXPECT_EQ(g.planners, (std::vector<std::string>{"dwa", "pure_pursuit"}));
  EXPECT_EQ(fs::path(g.barn).filename(), "barn");
  EXPECT_EQ(g.suites.size(), 10u);
  int barn = 0, generated = 0, pairs = 0;
  for (const auto& s : g.suites) {
    barn += !s.barn_split.empty();
    generated += !s.kinds.empty();
    pairs += s.random_pairs;
    if (!s.kinds.empty()) {
      EXPECT_EQ(s.kinds.size(), 5u);
      EXPECT_EQ(s.gen_seed, 5000000u);
      EXPECT_EQ(s.gen_params, (std::vector<std::string>{"moving=1"}));
    }
  }
  EXPECT_EQ(barn, 4);
  EXPECT_EQ(generated, 1);
  EXPECT_EQ(pairs, 2);
  EXPECT_EQ(g.anchors.size(), 6u);

  EXPECT_EQ(error_of(suites_text("")), "");
  expect_error(suites_text("  x: {worlds: [a.yaml], barn: {split: challenge_50}}\n"), "give exactly one of worlds, barn or generate");
  expect_error(suites_text("  x: {barn: {split: challenge_5}}\n"), "expected challenge_50, ros_jackal_test_50 or ros_jackal_train_250");
  expect_error(suites_text("  x: {barn: {split: challenge_50, robot: nowhere.urdf}}\n"), "file not found");
  expect_error(suites_text("  x: {worlds: [nowhere.yaml]}\n"), "'suites.x.worlds[0]': file not found");
  expect_error(suites_text("  x: {generate: {kinds: [cavern]}}\n"), "suites.x.generate.kinds[0]");
  expect_error(suites_text("  x: {generate: {kinds: [cave], seed: 9223372036854775807, count: 2}}\n"), "below 2^63");
  expect_error(suites_text("  x: {generate: {kinds: [cave], params: {moving: 99}}}\n"), "moving");
  expect_error(suites_text("  x: {generate: {kinds: [cave], params: {mving: 1}}}\n"), "mving");
  expect_error(suites_text("  x: {worlds: [" + test::source_dir() + "/worlds/paper30.yaml], episodes: 0}\n"), "episodes");
  expect_error(suites_text("  Bad-Name: {worlds: [" + test::source_dir() + "/worlds/paper30.yaml]}\n"), "lower-case letters");
  expect_error(suites_text("  x: {worlds: [" + test::source_dir() + "/worlds/paper30.yaml], extra: 1}\n"), "extra");
  expect_error(suites_text("anchors: [{method: TD3, success: 1.5}]\n"), "'anchors[0].success': is required");
  expect_error("planners: [astar]\nsuites: {}\n", "expected one of the planners");
}

TEST(ReproduceGeneralization, PoliciesAndAPlannerAreEvaluatedOnEverySuite) {
  if (test::under_sanitizer()) GTEST_SKIP() << "physics runs in child processes: in the Release pass only";
  if (!test::have_matplotlib()) GTEST_SKIP() << "python3-matplotlib not installed";
  const std::string barn = test::testdata_dir() + "/barn";
  const bool have_barn = fs::is_directory(barn + "/worlds");
  const auto d = test::temp_dir();
  ReproduceOptions o;
  o.seeds = 1;
  o.jobs = 2;
  o.episodes = 2;
  o.rlnav_exe = std::string(RLNAV_BINARY_DIR) + "/bin/rlnav";
  o.barn = barn;
  std::string extra = "  generated: {generate: {kinds: [pillars, rooms], seed: 5000000, count: 2, params: {moving: 1}}, episodes: 1}\n";
  if (have_barn) extra += "  barn_challenge: {barn: {split: challenge_50}, episodes: 1, limit: 3}\n";
  o.suites = test::write(d / "suites.yaml", suites_text(extra));
  o.out = (d / "gen").string();
  ASSERT_EQ(reproduce_generalization(o), 0);
  for (const char* f : {"report.md", "generalization.csv", "generalization_worlds.csv", "trials/generalist/seed0/generalization/paper30.json",
                        "trials/paper_trained/seed0/generalization/generated.json", "planners/pure_pursuit/generated.json",
                        "worlds/generated/pillars_5000001.yaml", "worlds/generated/rooms_5000000.yaml"})
    EXPECT_TRUE(fs::exists(d / "gen" / f)) << f;
  const auto ev = nlohmann::json::parse(read_text_file(d / "gen" / "planners" / "pure_pursuit" / "generated.json"));
  EXPECT_EQ(ev.at("episodes"), 4);
  EXPECT_EQ(ev.at("per_world").size(), 4u);
  EXPECT_TRUE(ev.contains("mean_time_ratio"));
  const std::string csv = read_text_file(d / "gen" / "generalization.csv");
  // Three methods on each suite.
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 3 * (have_barn ? 3 : 2)) << csv;
  const std::string rows = read_text_file(d / "gen" / "generalization_worlds.csv");
  // Generated worlds carry their kind and difficulty.
  EXPECT_NE(rows.find("generated,,pure_pursuit,0,pillars_5000000.yaml,pillars,"), std::string::npos) << rows;
  const std::string md = read_text_file(d / "gen" / "report.md");
  for (const char* s : {"### paper30", "### generated", "By kind", "| pure_pursuit | 1 |", "## Training", "time ratio"})
    EXPECT_NE(md.find(s), std::string::npos) << s << "\n" << md;
  if (have_barn) {
    EXPECT_TRUE(fs::exists(d / "gen" / "barn_difficulty.png"));
    EXPECT_TRUE(fs::exists(d / "gen" / "worlds" / "barn_burger" / "splits" / "challenge_50.txt"));
    EXPECT_NE(rows.find("barn_challenge,burger,generalist,0,world_0.yaml,barn,"), std::string::npos) << rows;
    EXPECT_NE(md.find("3 worlds, 1 episode each"), std::string::npos) << md;
  }
  // Run again: the worlds and every evaluation are found finished and kept.
  const auto before = fs::last_write_time(d / "gen" / "planners" / "pure_pursuit" / "generated.json");
  const auto world = fs::last_write_time(d / "gen" / "worlds" / "generated" / "rooms_5000001.yaml");
  ASSERT_EQ(reproduce_generalization(o), 0);
  EXPECT_EQ(fs::last_write_time(d / "gen" / "planners" / "pure_pursuit" / "generated.json"), before);
  EXPECT_EQ(fs::last_write_time(d / "gen" / "worlds" / "generated" / "rooms_5000001.yaml"), world);
  // More episodes per world are evaluated again, not taken for the old result.
  test::write(o.suites, suites_text(std::string(extra).replace(extra.find("episodes: 1"), 11, "episodes: 2")));
  ASSERT_EQ(reproduce_generalization(o), 0);
  EXPECT_EQ(nlohmann::json::parse(read_text_file(d / "gen" / "planners" / "pure_pursuit" / "generated.json")).at("episodes"), 8);
}

TEST(ReproduceGeneralization, BarnSuitesWithoutBarnAreRefusedBeforeTraining) {
  const auto d = test::temp_dir();
  ReproduceOptions o;
  o.barn = (d / "nowhere").string();
  o.suites = test::write(d / "suites.yaml", suites_text("  b: {barn: {split: challenge_50}}\n"));
  o.out = (d / "gen").string();
  try {
    reproduce_generalization(o);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("need BARN's files"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(d / "gen"));
}

}  // namespace rlnav::exp
