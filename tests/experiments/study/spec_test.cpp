#include "experiments/study/spec.hpp"

#include <gtest/gtest.h>

#include <set>

#include "core/error.hpp"
#include "core/fs.hpp"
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

}  // namespace

// The minimal form, exactly as written (its config path relative to the repository).
TEST(SweepSpec, TheMinimalSpecExpandsToConfigurationsTimesSeeds) {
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

TEST(SweepSpec, VariantsGridAndRandomSearchCombineAndLongNamesAreHashed) {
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
TEST(SweepSpec, VariantsWithTheirOwnConfigs) {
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

// A variant may be drawn in several panels (the full method beside its ablations).
TEST(SweepSpec, AVariantMayBeInSeveralPanels) {
  const auto d = test::temp_dir();
  test::write(d / "c.yaml", "x\n");
  const auto s = load_sweep_spec(test::write(d / "s.yaml", "seeds: [0]\nvariants:\n  full: {config: c.yaml, set: {a.b: 1}, panel: [main, ablations]}\n"
                                                          "  part: {config: c.yaml, set: {a.b: 2}, panel: ablations}\n"));
  EXPECT_EQ(s.variants[0].panel, "main; ablations");
  EXPECT_EQ(split_panels(s.variants[0].panel), (std::vector<std::string>{"main", "ablations"}));
  EXPECT_EQ(split_panels(s.variants[1].panel), (std::vector<std::string>{"ablations"}));
  EXPECT_NE(error_of(test::write(d / "b.yaml", "seeds: [0]\nvariants:\n  v: {config: c.yaml, set: {a.b: 1}, panel: [\"a;b\"]}\n")).find("no ';'"),
            std::string::npos);
  EXPECT_NE(error_of(test::write(d / "m.yaml", "seeds: [0]\nvariants:\n  v: {config: c.yaml, set: {a.b: 1}, panel: {x: 1}}\n")).find("variants.v.panel"),
            std::string::npos);
}

TEST(SweepSpec, BadSpecsNameTheKey) {
  const auto d = test::temp_dir();
  const std::string cfg = paper("grid_q_learning.yaml");
  // fuzz_sweep_spec's finding: a key that is not plain text escaped as yaml-cpp's "bad conversion" (exit 1).
  test::write(d / "c.yaml", "x\n");
  const std::string list_key =
      error_of(test::write(d / "k.yaml", read_text_file(test::source_dir() + "/tests/fuzz/regressions/sweep_spec_list_key.yaml")));
  EXPECT_NE(list_key.find("key 'variants': a key must be plain text (line 4)"), std::string::npos) << list_key;
  for (const char* spec : {"configs: [c.yaml]\ngrid: {? [x] : [1]}\n", "configs: [c.yaml]\nvariants: {a: {? {b: 1} : 2}}\n",
                           "configs: [c.yaml]\nrandom: {samples: 1, params: {a: {? [u] : [0, 1]}}}\n",
                           "configs: [c.yaml]\nrandom: {samples: 1, params: {a: {uniform: [0x10, 1]}}}\n"})
    EXPECT_NE(error_of(test::write(d / "k2.yaml", spec)), "") << spec;
  EXPECT_NE(error_of(test::write(d / "a.yaml", "seeds: [0]\n")).find("configs"), std::string::npos);
  EXPECT_NE(error_of(test::write(d / "b.yaml", "configs: [nope.yaml]\nseeds: [0]\n")).find("file not found"), std::string::npos);
  // A device is named for what it is (it was "file not found").
  const std::string dev = error_of(test::write(d / "dev.yaml", "configs: [/dev/zero]\nseeds: [0]\n"));
  EXPECT_EQ(dev.find("file not found"), std::string::npos) << dev;
  EXPECT_NE(dev.find("/dev/zero"), std::string::npos) << dev;
  EXPECT_NE(error_of(test::write(d / "c.yaml", "configs: [" + cfg + "]\ngrid: {agent.alpha: 0.5}\nseeds: [0]\n")).find("grid.agent.alpha"),
            std::string::npos);
  EXPECT_NE(error_of(test::write(d / "e.yaml", "configs: [" + cfg + "]\nseeds: [0, 0]\n")).find("duplicates"), std::string::npos);
  EXPECT_NE(error_of(test::write(d / "f.yaml", "configs: [" + cfg + "]\nseeds: [0]\nbogus: 1\n")).find("bogus"), std::string::npos);
  EXPECT_NE(error_of(test::write(d / "g.yaml", "configs: [" + cfg + "]\nseeds: [0]\nrandom: {samples: 2, params: {agent.alpha: {normal: [0, 1]}}}\n"))
                .find("unknown distribution"),
            std::string::npos);
}

// Found by a probe: equal grid values put two trials into one folder, and 8 keys of 10 values
// expanded to 10^8 trials before anything said no.
TEST(SweepSpec, GridValuesAreDistinctAndTheProductIsBounded) {
  const auto d = test::temp_dir();
  const std::string cfg = paper("grid_q_learning.yaml");
  const std::string dup = error_of(test::write(d / "a.yaml", "configs: [" + cfg + "]\ngrid: {agent.alpha: [0.5, 0.2, 0.5]}\nseeds: [0]\n"));
  EXPECT_NE(dup.find("grid.agent.alpha[2]"), std::string::npos) << dup;
  EXPECT_NE(dup.find("listed twice"), std::string::npos) << dup;
  std::string grid = "grid:\n";
  for (int k = 0; k < 8; ++k) grid += "  k" + std::to_string(k) + ".x: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]\n";
  const std::string big = error_of(test::write(d / "b.yaml", "configs: [" + cfg + "]\n" + grid + "seeds: [0]\n"));
  EXPECT_NE(big.find("'grid'"), std::string::npos) << big;
  EXPECT_NE(big.find("100000000 points"), std::string::npos) << big;
}

// `slurm: {partition: "p\nx"}` was reported as key 'slurm.slurm'; each key is named.
TEST(SweepSpec, SlurmValuesAreSingleLinesNamedByTheirKey) {
  const auto d = test::temp_dir();
  const std::string cfg = paper("grid_q_learning.yaml");
  const std::string e = error_of(test::write(d / "s.yaml", "configs: [" + cfg + "]\nseeds: [0]\nslurm: {partition: \"p\\nx\"}\n"));
  EXPECT_NE(e.find("key 'slurm.partition'"), std::string::npos) << e;
  const std::string x = error_of(test::write(d / "t.yaml", "configs: [" + cfg + "]\nseeds: [0]\nslurm: {extra: [\"--a\", \"--b\\tc\"]}\n"));
  EXPECT_NE(x.find("slurm.extra[1]"), std::string::npos) << x;
  EXPECT_TRUE(has_control_character("a\x7f"));
  EXPECT_FALSE(has_control_character("a b'c"));
}

TEST(SweepSpec, NamesAreFolderFriendly) {
  EXPECT_EQ(sanitize_name("a b/c:{d}=1.5e-3"), "a_b_c__d_=1.5e-3");
  EXPECT_EQ(hex8(0x123456789abcdefULL), "89abcdef");
}

}  // namespace rlnav::exp
