#include "experiments/study/sweep.hpp"

#include <gtest/gtest.h>

#include <map>
#include <stdlib.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "core/error.hpp"
#include "core/fs.hpp"
#include "experiments/study/summary.hpp"
#include "test_util.hpp"

namespace rlnav::exp {

namespace fs = std::filesystem;

namespace {

std::string paper(const std::string& f) { return test::source_dir() + "/experiments/paper/" + f; }

SweepOptions opts(const fs::path& out) {
  SweepOptions o;
  o.out = out.string();
  o.jobs = 2;
  o.rlnav_exe = std::string(RLNAV_BINARY_DIR) + "/bin/rlnav";
  return o;
}

nlohmann::json manifest(const fs::path& out) { return nlohmann::json::parse(read_text_file(out / "manifest.json")); }

}  // namespace

TEST(Sweep, AConfigurationThatDoesNotLoadFailsBeforeAnythingRuns) {
  const auto d = test::temp_dir();
  const std::string cfg = paper("grid_q_learning.yaml");
  // A configuration that does not load fails the sweep before anything runs, naming the trial.
  const std::string bad = test::write(d / "h.yaml", "configs: [" + cfg + "]\ngrid: {agent.alfa: [0.5]}\nseeds: [0]\n");
  try {
    run_sweep(bad, opts(d / "out"));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("alfa"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(d / "out"));
}

// A failing trial never stops the others; the sweep exits 1 and lists it; --retry-failed reruns
// it up to max_attempts; a different spec in the folder is refused.
TEST(Sweep, FailuresRetriesAndAForeignSpec) {
  if (test::under_sanitizer()) GTEST_SKIP() << "whole runs in child processes: in the Release pass only";
  const auto d = test::temp_dir();
  const std::string spec = test::write(d / "s.yaml", "configs: [" + paper("grid_ddpg.yaml") +
                                                         "]\nvariants:\n  ok: {train.episodes: 8}\n"
                                                         "  diverges: {train.episodes: 30, agent.critic_lr: 1.0e30, agent.actor_lr: 1.0e30}\n"
                                                         "seeds: [0, 1]\nmax_attempts: 2\n");
  EXPECT_EQ(run_sweep(spec, opts(d / "out")), 1);
  auto m = manifest(d / "out");
  ASSERT_EQ(m["trials"].size(), 4u);
  for (const auto& t : m["trials"]) {
    const bool bad = t["group"].get<std::string>().find("diverges") != std::string::npos;
    EXPECT_EQ(t["status"], bad ? "failed" : "done") << t.dump();
    EXPECT_EQ(t["attempts"], 1);
  }
  EXPECT_TRUE(fs::exists(d / "out" / "summary.md"));
  const std::string trials = read_text_file(d / "out" / "trials.csv");
  EXPECT_NE(trials.find(",failed,"), std::string::npos);
  // --resume alone leaves failures alone; --retry-failed reruns them, up to 2 attempts in all.
  EXPECT_EQ(run_sweep(spec, opts(d / "out")), 1);
  EXPECT_EQ(manifest(d / "out")["trials"][2]["attempts"], 1);
  SweepOptions r = opts(d / "out");
  r.retry_failed = true;
  EXPECT_EQ(run_sweep(spec, r), 1);
  EXPECT_EQ(manifest(d / "out")["trials"][2]["attempts"], 2);
  EXPECT_EQ(run_sweep(spec, r), 1);
  EXPECT_EQ(manifest(d / "out")["trials"][2]["attempts"], 2);
  const std::string other = test::write(d / "o.yaml", "configs: [" + paper("grid_ddpg.yaml") + "]\nseeds: [5]\n");
  EXPECT_THROW(run_sweep(other, opts(d / "out")), InputError);
  // A manifest whose trial folder was edited (inside trials/, so it reads) is not this spec's sweep.
  std::string text = read_text_file(d / "out" / "manifest.json");
  const std::string dir = m["trials"][0]["dir"].get<std::string>();
  text.replace(text.find(dir), dir.size(), "trials/elsewhere/seed0");
  write_file_atomic(d / "out" / "manifest.json", text);
  try {
    run_sweep(spec, opts(d / "out"));
    ADD_FAILURE() << "an edited manifest was run";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("the manifest was edited"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(d / "out" / "trials" / "elsewhere"));
}

// Every trial killed part way (SIGKILL from the fault hook, as a pre-empted node): the sweep
// reports them interrupted, and --resume finishes them with the results of an unbroken sweep.
TEST(Sweep, AKilledSweepResumesToTheSameResults) {
  if (test::under_sanitizer()) GTEST_SKIP() << "whole runs in child processes: in the Release pass only";
  const auto d = test::temp_dir();
  const std::string spec = test::write(d / "s.yaml", "configs: [" + paper("grid_improved_ddpg.yaml") +
                                                         "]\ngrid:\n  agent.actor_lr: [1.0e-5, 3.0e-5]\n  train.episodes: [30]\nseeds: [0, 1]\n");
  ASSERT_EQ(run_sweep(spec, opts(d / "clean")), 0);
  ::setenv("RLNAV_FAULT_KILL_AFTER_STEPS", "300", 1);
  EXPECT_EQ(run_sweep(spec, opts(d / "cut")), 1);
  ::unsetenv("RLNAV_FAULT_KILL_AFTER_STEPS");
  for (const auto& t : manifest(d / "cut")["trials"]) EXPECT_EQ(t["status"], "interrupted") << t.dump();
  SweepOptions r = opts(d / "cut");
  r.resume = true;
  ASSERT_EQ(run_sweep(spec, r), 0);
  for (const auto& t : manifest(d / "clean")["trials"]) {
    const std::string dir = t["dir"];
    EXPECT_EQ(test::untimed(d / "cut" / dir / "episodes.csv"), test::untimed(d / "clean" / dir / "episodes.csv")) << dir;
  }
  EXPECT_EQ(read_text_file(d / "cut" / "summary.csv"), read_text_file(d / "clean" / "summary.csv"));
  // summarize rebuilds the same summary from the folders.
  const std::string before = read_text_file(d / "cut" / "summary.md");
  fs::remove(d / "cut" / "summary.md");
  summarize_sweep((d / "cut").string());
  EXPECT_EQ(read_text_file(d / "cut" / "summary.md"), before);
  // Performance profiles: 21 thresholds per configuration, the fraction of seeds above each never
  // rising with tau, none above 1.
  const std::string prof = read_text_file(d / "cut" / "profiles.csv");
  EXPECT_EQ(prof, read_text_file(d / "clean" / "profiles.csv"));
  std::istringstream in(prof);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "group,tau,fraction_above,ci_low,ci_high");
  std::map<std::string, std::vector<double>> by_group;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) f.push_back(c);
    ASSERT_EQ(f.size(), 5u) << line;
    by_group[f[0]].push_back(std::stod(f[2]));
  }
  ASSERT_FALSE(by_group.empty());
  for (const auto& [g, v] : by_group) {
    ASSERT_EQ(v.size(), 21u) << g;
    for (std::size_t k = 1; k < v.size(); ++k) EXPECT_LE(v[k], v[k - 1]) << g;
    EXPECT_EQ(v.back(), 0.0) << g;
  }
}

}  // namespace rlnav::exp

namespace rlnav::exp {

// A finished sweep run again with a spec whose panels changed (and nothing else) reports with the
// new panels: the manifest kept the old ones and curves.csv drew them.
TEST(Sweep, APanelChangedInTheSpecReachesTheReports) {
  const auto d = test::temp_dir();
  test::write(d / "maze.txt", "S.#....\n..#.##.\n..#..#.\n.....#G\n");
  test::write(d / "maze.yaml", "map: maze.txt\ncell_size: 0.25\nmax_steps: 60\n");
  test::write(d / "q.yaml", "world: maze.yaml\nagent: {type: q_learning, epsilon: {schedule: fixed, value: 0.1}}\ntrain: {episodes: 3}\n");
  const auto spec = [&](const char* panel) {
    return test::write(d / "s.yaml", std::string("seeds: [0]\nvariants:\n  a: {config: q.yaml, set: {agent.alpha: 0.5}, panel: ") + panel +
                                         "}\n");
  };
  ASSERT_EQ(run_sweep(spec("one"), opts(d / "sw")), 0);
  EXPECT_EQ(manifest(d / "sw")["trials"][0]["panel"], "one");
  ASSERT_EQ(run_sweep(spec("[one, two]"), opts(d / "sw")), 0);
  EXPECT_EQ(manifest(d / "sw")["trials"][0]["panel"], "one; two");
  EXPECT_NE(read_text_file(d / "sw" / "curves.csv").find(",one; two,"), std::string::npos);
}

}  // namespace rlnav::exp
