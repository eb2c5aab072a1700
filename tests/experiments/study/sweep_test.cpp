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

std::string error_of(const std::string& spec) {
  try {
    load_sweep_spec(spec);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

SweepOptions opts(const fs::path& out) {
  SweepOptions o;
  o.out = out.string();
  o.jobs = 2;
  o.rlnav_exe = std::string(RLNAV_BINARY_DIR) + "/bin/rlnav";
  return o;
}

nlohmann::json manifest(const fs::path& out) { return nlohmann::json::parse(read_text_file(out / "manifest.json")); }

}  // namespace

// The minimal form, exactly as written (its config path relative to the repository).
TEST(Sweep, TheMinimalSpecExpandsToConfigurationsTimesSeeds) {
  const auto d = test::temp_dir();
  const std::string spec = test::write(d / "spec.yaml",
                                       "configs: [" + paper("grid_improved_ddpg.yaml") +
                                           "]\ngrid:\n  agent.actor_lr: [1.0e-5, 3.0e-5]\n  train.episodes: [200]\nseeds: [0, 1, 2]\n");
  const SweepSpec s = load_sweep_spec(spec);
  const auto t = expand(s);
  ASSERT_EQ(t.size(), 6u);
  EXPECT_EQ(t[0].group, "grid_improved_ddpg__actor_lr=1.0e-5__episodes=200");
  EXPECT_EQ(t[0].overrides, (std::vector<std::string>{"agent.actor_lr=1.0e-5", "train.episodes=200"}));
  EXPECT_EQ(t[2].seed, 2u);
  EXPECT_EQ(t[3].group, "grid_improved_ddpg__actor_lr=3.0e-5__episodes=200");
  EXPECT_EQ(t[5].dir, "trials/grid_improved_ddpg__actor_lr=3.0e-5__episodes=200/seed2");
  // Relative config paths are relative to the spec file.
  fs::create_directories(d / "sub");
  fs::copy_file(paper("grid_q_learning.yaml"), d / "sub" / "q.yaml");
  const SweepSpec r = load_sweep_spec(test::write(d / "rel.yaml", "configs: [sub/q.yaml]\nseeds: {count: 2}\n"));
  EXPECT_EQ(r.configs[0], (d / "sub" / "q.yaml").string());
  EXPECT_EQ(expand(r).size(), 2u);
}

TEST(Sweep, VariantsGridAndRandomSearchCombineAndLongNamesAreHashed) {
  const auto d = test::temp_dir();
  const std::string spec = test::write(
      d / "s.yaml", "configs: [" + paper("grid_ddpg.yaml") + ", " + paper("grid_td3.yaml") +
                        "]\nvariants:\n  a: {agent.tau: 0.01}\n  b: {agent.tau: 0.02, agent.batch: 32}\n"
                        "grid:\n  agent.gamma: [0.9, 0.95, 0.99]\n"
                        "random:\n  samples: 4\n  seed: 7\n  params:\n    agent.actor_lr: {log_uniform: [1.0e-5, 1.0e-3]}\n"
                        "    agent.hidden: {choice: [32, 64]}\nseeds: [3, 4]\n");
  const auto t = expand(load_sweep_spec(spec));
  EXPECT_EQ(t.size(), 2u * 2 * 3 * 4 * 2);
  std::set<std::string> groups, dirs;
  for (const auto& x : t) {
    groups.insert(x.group);
    dirs.insert(x.dir);
    EXPECT_LE(x.group.size(), 80u);
    for (const auto& o : x.overrides)
      if (o.rfind("agent.actor_lr=", 0) == 0) {
        const double v = std::stod(o.substr(15));
        EXPECT_GE(v, 1e-5);
        EXPECT_LE(v, 1e-3);
      }
  }
  EXPECT_EQ(groups.size(), t.size() / 2);
  EXPECT_EQ(dirs.size(), t.size());
  // The random draws come from the spec's own seed: the same spec expands the same way.
  const auto again = expand(load_sweep_spec(spec));
  for (std::size_t i = 0; i < t.size(); ++i) EXPECT_EQ(t[i].overrides, again[i].overrides);
  // A long name keeps its start and gains a stable hash.
  const auto l = expand(load_sweep_spec(test::write(
      d / "l.yaml", "configs: [" + paper("grid_ddpg.yaml") +
                        "]\ngrid:\n  agent.noise: ['{kind: ou, sigma: 0.3, theta: 0.15, mu: 0.0, dt: 1.0, extra_words_here: 1}']\nseeds: [0]\n")));
  EXPECT_NE(l[0].group.find("__h"), std::string::npos) << l[0].group;
  EXPECT_EQ(l[0].group.rfind("grid_ddpg__noise=", 0), 0u) << l[0].group;
}

// A comparison of algorithms: variants that name their own configs (no `configs` list), crossed
// with the grid and the seeds only, named by themselves, carrying `what` and `panel`.
TEST(Sweep, VariantsWithTheirOwnConfigs) {
  const auto d = test::temp_dir();
  fs::copy_file(paper("grid_q_learning.yaml"), d / "q.yaml");
  const SweepSpec s = load_sweep_spec(test::write(
      d / "s.yaml", "variants:\n  q: {config: q.yaml, set: {agent.alpha: 0.5}, what: tabular, panel: baselines}\n"
                    "  imp: {config: " + paper("grid_improved_ddpg.yaml") + ", panel: ours}\n"
                    "  plain: {config: " + paper("grid_ddpg.yaml") + "}\n"
                    "grid:\n  train.episodes: [5, 6]\nseeds: [0, 1]\n"));
  EXPECT_TRUE(s.configs.empty());
  ASSERT_EQ(s.variants.size(), 3u);
  EXPECT_EQ(s.variants[0].config, (d / "q.yaml").string());
  EXPECT_EQ(s.variants[0].overrides, std::vector<std::string>{"agent.alpha=0.5"});
  const auto t = expand(s);
  ASSERT_EQ(t.size(), 3u * 2 * 2);
  EXPECT_EQ(t[0].group, "q__episodes=5");
  EXPECT_EQ(t[0].config, (d / "q.yaml").string());
  EXPECT_EQ(t[0].overrides, (std::vector<std::string>{"agent.alpha=0.5", "train.episodes=5"}));
  EXPECT_EQ(t[0].panel, "baselines");
  EXPECT_EQ(t[0].what, "tabular");
  EXPECT_EQ(t[4].group, "imp__episodes=5");
  EXPECT_EQ(t[4].panel, "ours");
  EXPECT_EQ(t[8].dir, "trials/plain__episodes=5/seed0");
  // Variants without a config still cross every config of `configs`; both kinds mix.
  const auto m = expand(load_sweep_spec(test::write(
      d / "m.yaml", "configs: [q.yaml]\nvariants:\n  a: {agent.alpha: 0.3}\n  own: {config: q.yaml}\nseeds: [0]\n")));
  ASSERT_EQ(m.size(), 2u);
  EXPECT_EQ(m[0].group, "q__a");
  EXPECT_EQ(m[1].group, "own");
  // Without `configs`, every variant needs its own; the long form's keys are checked.
  EXPECT_NE(error_of(test::write(d / "x.yaml", "variants:\n  a: {agent.alpha: 0.3}\nseeds: [0]\n")).find("configs"),
            std::string::npos);
  EXPECT_NE(error_of(test::write(d / "y.yaml", "variants:\n  a: {config: q.yaml, sett: {}}\nseeds: [0]\n")).find("sett"),
            std::string::npos);
  EXPECT_NE(error_of(test::write(d / "z.yaml", "variants:\n  a: {config: nope.yaml}\nseeds: [0]\n")).find("variants.a.config"),
            std::string::npos);
}

TEST(Sweep, BadSpecsNameTheKey) {
  const auto d = test::temp_dir();
  const std::string cfg = paper("grid_q_learning.yaml");
  EXPECT_NE(error_of(test::write(d / "a.yaml", "seeds: [0]\n")).find("configs"), std::string::npos);
  EXPECT_NE(error_of(test::write(d / "b.yaml", "configs: [nope.yaml]\nseeds: [0]\n")).find("file not found"), std::string::npos);
  EXPECT_NE(error_of(test::write(d / "c.yaml", "configs: [" + cfg + "]\ngrid: {agent.alpha: 0.5}\nseeds: [0]\n")).find("grid.agent.alpha"),
            std::string::npos);
  EXPECT_NE(error_of(test::write(d / "e.yaml", "configs: [" + cfg + "]\nseeds: [0, 0]\n")).find("duplicates"), std::string::npos);
  EXPECT_NE(error_of(test::write(d / "f.yaml", "configs: [" + cfg + "]\nseeds: [0]\nbogus: 1\n")).find("bogus"), std::string::npos);
  EXPECT_NE(error_of(test::write(d / "g.yaml", "configs: [" + cfg + "]\nseeds: [0]\nrandom: {samples: 2, params: {agent.alpha: {normal: [0, 1]}}}\n"))
                .find("unknown distribution"),
            std::string::npos);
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
