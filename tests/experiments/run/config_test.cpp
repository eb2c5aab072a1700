#include "experiments/run/config.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "core/error.hpp"
#include "core/fs.hpp"
#include "test_util.hpp"

namespace rlnav::exp {

namespace fs = std::filesystem;

static std::string paper(const std::string& f) { return test::source_dir() + "/experiments/paper/" + f; }

static std::string error_of(const std::string& file, const std::vector<std::string>& sets) {
  try {
    load_run_config(file, sets);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(RunConfig, PaperConfigsParseWithThePapersParameters) {
  const auto q = load_run_config(paper("grid_q_learning.yaml"));
  EXPECT_EQ(q.agent.type, "q_learning");
  EXPECT_DOUBLE_EQ(q.agent.tabular.alpha, 0.85);
  EXPECT_DOUBLE_EQ(q.agent.tabular.gamma, 0.8);
  EXPECT_DOUBLE_EQ(q.agent.tabular.epsilon.start, 0.2);
  const auto d = load_run_config(paper("grid_dyna_q.yaml"));
  EXPECT_EQ(d.agent.tabular.planning_steps, 25);
  for (const char* f : {"grid_sarsa.yaml", "grid_ddpg.yaml", "grid_td3.yaml", "grid_improved_ddpg.yaml"})
    EXPECT_NO_THROW(load_run_config(paper(f))) << f;
  const auto imp = load_run_config(paper("grid_improved_ddpg.yaml"));
  EXPECT_TRUE(imp.agent.ddpg.prioritized);
  EXPECT_TRUE(imp.agent.ddpg.ou_noise);
  EXPECT_EQ(imp.agent.ddpg.epsilon.kind, agent::EpsilonConfig::Kind::Adaptive);
  EXPECT_TRUE(imp.prior.filter_illegal);
  EXPECT_TRUE(imp.reward.shaping);
  EXPECT_DOUBLE_EQ(imp.reward.shaping_gamma, imp.agent.ddpg.gamma);
}

TEST(RunConfig, OverridesAreTypedAndValidated) {
  const auto c = load_run_config(paper("grid_q_learning.yaml"),
                                 {"agent.alpha=0.5", "train.episodes=7", "reward.shaping=true", "seed=3"});
  EXPECT_DOUBLE_EQ(c.agent.tabular.alpha, 0.5);
  EXPECT_EQ(c.train.episodes, 7);
  EXPECT_TRUE(c.reward.shaping);
  EXPECT_EQ(c.seed, 3u);
  EXPECT_NE(error_of(paper("grid_q_learning.yaml"), {"agent.alpha=abc"}).find("agent.alpha"), std::string::npos);
  EXPECT_NE(error_of(paper("grid_q_learning.yaml"), {"agent.alpha=1.5"}).find("[0, 1]"), std::string::npos);
  EXPECT_NE(error_of(paper("grid_q_learning.yaml"), {"agent.colour=red"}).find("unknown key 'agent.colour'"),
            std::string::npos);
  EXPECT_NE(error_of(paper("grid_q_learning.yaml"), {"noequals"}).find("key=value"), std::string::npos);
  EXPECT_NE(error_of(paper("grid_q_learning.yaml"), {"train.episodes=0"}).find("train.episodes"), std::string::npos);
  EXPECT_NE(error_of(paper("grid_q_learning.yaml"), {"agent.type=dqn"}).find("unknown agent"), std::string::npos);
  EXPECT_NE(error_of(paper("grid_q_learning.yaml"), {"agent=3"}).find("mapping"), std::string::npos);
  EXPECT_NE(error_of(paper("grid_improved_ddpg.yaml"), {"agent.noise.kind=pink"}).find("gaussian or ou"),
            std::string::npos);
  // A bad value from --set is reported as that override, not as a line of the file it is not on;
  // the file's own keys keep their lines.
  const std::string e = error_of(paper("grid_q_learning.yaml"), {"agent.alpha=0.5", "agent.gamma=abc"});
  EXPECT_NE(e.find("--set agent.gamma=abc: key 'agent.gamma'"), std::string::npos) << e;
  EXPECT_EQ(e.find(".yaml:1"), std::string::npos) << e;
  const std::string n = error_of(paper("grid_improved_ddpg.yaml"), {"agent.noise={kind: pink}"});
  EXPECT_NE(n.find("--set agent.noise={kind: pink}: key 'agent.noise.kind'"), std::string::npos) << n;
  // A flow mapping given to --set holds each key once, as a file must.
  const std::string dup = error_of(paper("grid_improved_ddpg.yaml"), {"agent.noise={kind: ou, kind: gaussian}"});
  EXPECT_NE(dup.find("--set agent.noise:1: duplicate key 'kind'"), std::string::npos) << dup;
  EXPECT_NE(error_of(paper("grid_q_learning.yaml"), {"agent.colour=red"}).find("--set agent.colour=red"), std::string::npos);
}

// `--set world=PATH` is a path the user typed: from the working directory (it was resolved against
// the config's folder, as the config's own `world:` is).
TEST(RunConfig, AWorldFromSetIsRelativeToTheWorkingDirectory) {
  const auto d = test::temp_dir();
  const fs::path was = fs::current_path();
  test::write(d / "here" / "w.txt", read_text_file(test::source_dir() + "/worlds/paper30.txt"));
  test::write(d / "here" / "w.yaml", "map: w.txt\ncell_size: 0.25\nstart: {cell: [2, 2]}\ngoal: {cell: [26, 2]}\n");
  fs::current_path(d / "here");
  const auto c = load_run_config(paper("grid_q_learning.yaml"), {"world=w.yaml"});
  EXPECT_EQ(c.world, (d / "here" / "w.yaml").string());
  const auto l = load_run_config(paper("physics_improved_ddpg.yaml"), {"env.worlds=[w.yaml, ./w.yaml]"});
  ASSERT_EQ(l.worlds.size(), 2u);
  EXPECT_EQ(l.worlds[1], (d / "here" / "w.yaml").string());
  fs::current_path(was);
  // The config's own world stays relative to its folder.
  EXPECT_EQ(load_run_config(paper("grid_q_learning.yaml")).world, fs::path(test::source_dir() + "/worlds/paper30.yaml").lexically_normal().string());
}

// A folder in env.worlds is its .yaml worlds in name order, named one by one from then on (so a
// run folder's config lists what it trained on); an empty folder is an error naming it.
TEST(RunConfig, AWorldsFolderIsItsWorldsInNameOrder) {
  const auto d = test::temp_dir();
  const std::string map = read_text_file(test::source_dir() + "/worlds/paper30.txt");
  for (const char* n : {"b", "a", "c"}) {
    test::write(d / "pool" / (std::string(n) + ".txt"), map);
    test::write(d / "pool" / (std::string(n) + ".yaml"),
                std::string("map: ") + n + ".txt\ncell_size: 0.25\nstart: {cell: [2, 2]}\ngoal: {cell: [26, 2]}\n");
  }
  test::write(d / "pool" / "worlds.csv", "file\n");
  const auto c = load_run_config(paper("physics_improved_ddpg.yaml"), {"env.worlds=[" + (d / "pool").string() + "]"});
  ASSERT_EQ(c.worlds.size(), 3u);
  EXPECT_EQ(c.worlds[0], (d / "pool" / "a.yaml").string());
  EXPECT_EQ(c.worlds[2], (d / "pool" / "c.yaml").string());
  ASSERT_EQ(c.worlds_text.size(), 3u);
  const YAML::Node y = to_yaml(c, true);
  ASSERT_EQ(y["env"]["worlds"].size(), 3u);
  EXPECT_EQ(y["env"]["worlds"][1].as<std::string>(), (d / "pool" / "b.yaml").string());
  fs::create_directories(d / "empty");
  const std::string e = error_of(paper("physics_improved_ddpg.yaml"), {"env.worlds=[" + (d / "empty").string() + "]"});
  EXPECT_NE(e.find("the folder " + (d / "empty").string() + " has no .yaml world files"), std::string::npos) << e;
}

// A world list (a BARN split, say) in env.worlds is its entries, relative to the list, in its
// order; a missing entry names the list and line.
TEST(RunConfig, AWorldListIsItsEntriesInItsOrder) {
  const auto d = test::temp_dir();
  const std::string map = read_text_file(test::source_dir() + "/worlds/paper30.txt");
  for (const char* n : {"w1", "w2"}) {
    test::write(d / "set" / (std::string(n) + ".txt"), map);
    test::write(d / "set" / (std::string(n) + ".yaml"),
                std::string("map: ") + n + ".txt\ncell_size: 0.25\nstart: {cell: [2, 2]}\ngoal: {cell: [26, 2]}\n");
  }
  test::write(d / "set" / "splits" / "s.txt", "# a split\n../w2.yaml\n\n  ../w1.yaml  \n");
  const auto c = load_run_config(paper("physics_improved_ddpg.yaml"), {"env.worlds=[" + (d / "set/splits/s.txt").string() + "]"});
  ASSERT_EQ(c.worlds.size(), 2u);
  EXPECT_EQ(c.worlds[0], (d / "set" / "w2.yaml").string());
  EXPECT_EQ(c.worlds[1], (d / "set" / "w1.yaml").string());
  test::write(d / "set" / "splits" / "bad.txt", "../w1.yaml\n../w3.yaml\n");
  const std::string e = error_of(paper("physics_improved_ddpg.yaml"), {"env.worlds=[" + (d / "set/splits/bad.txt").string() + "]"});
  EXPECT_NE(e.find((d / "set/splits/bad.txt").string() + ": line 2: file not found: "), std::string::npos) << e;
  test::write(d / "set" / "splits" / "empty.txt", "# nothing\n");
  EXPECT_NE(error_of(paper("physics_improved_ddpg.yaml"), {"env.worlds=[" + (d / "set/splits/empty.txt").string() + "]"})
                .find("the world list names no world"),
            std::string::npos);
}

// env.worlds: {generate: ...}: a world per episode from a mix of generators; written back as read;
// its mistakes named by key.
TEST(RunConfig, GeneratedWorldsAreAMixOfGenerators) {
  const std::string f = paper("physics_improved_ddpg.yaml");
  const auto c = load_run_config(
      f, {"env.worlds={generate: {kinds: [cave, maze], seed: 4, count: 12, size: [40, 32], cell: 0.2, "
          "params: {cave: {fill: [0.2, 0.3], smooth: 4}, maze: {corridor: [2, 3]}}, "
          "curriculum: {levels: 3, promote_at: 0.7, window: 20}}}"});
  ASSERT_TRUE(c.generate);
  EXPECT_TRUE(c.worlds.empty());
  const WorldMix& m = *c.generate;
  EXPECT_EQ(m.kinds, (std::vector<std::string>{"cave", "maze"}));
  EXPECT_EQ(m.seed, 4u);
  EXPECT_EQ(m.count, 12);
  EXPECT_EQ(m.width, 40);
  EXPECT_EQ(m.height, 32);
  EXPECT_EQ(m.cell_m, 0.2);
  EXPECT_EQ(m.params.at("cave").at("fill").lo, 0.2);
  EXPECT_EQ(m.params.at("cave").at("fill").hi, 0.3);
  EXPECT_EQ(m.params.at("cave").at("smooth").lo, 4);
  EXPECT_EQ(m.params.at("cave").at("smooth").hi, 4);
  EXPECT_EQ(m.curriculum.levels, 3);
  EXPECT_EQ(m.curriculum.promote_at, 0.7);
  EXPECT_EQ(m.curriculum.window, 20);
  const RunConfig back = parse_run_config(to_yaml(c), f);
  ASSERT_TRUE(back.generate);
  EXPECT_EQ(*back.generate, m);
  EXPECT_EQ(canonical_yaml(back), canonical_yaml(c));
  // --world on a checkpoint replaces the mix by the files given (load_checkpoint's override).
  const auto files = load_run_config(f, {"env.worlds=[" + test::source_dir() + "/worlds/paper30.yaml]"});
  EXPECT_FALSE(files.generate);
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"{generate: {kinds: [cave, cavern]}}", "key 'env.worlds.generate': kinds[1]: no world generator 'cavern'"},
      {"{generate: {kinds: cave}}", "key 'env.worlds.generate.kinds': expected a list of generators"},
      {"{generate: {kinds: [cave], params: {cave: {fil: 0.3}}}}", "params.cave.fil: cave has no such parameter (did you mean 'fill'?)"},
      {"{generate: {kinds: [cave], params: {cave: {fill: [0.3]}}}}", "key 'env.worlds.generate.params.cave.fill': expected a value or a range"},
      {"{generate: {kinds: [cave], params: {cave: {fill: [0.5, 0.7]}}}}", "fill = 0.7 is outside [0, 0.6]"},
      {"{generate: {kinds: [cave], size: [30, 7]}}", "key 'env.worlds.generate.size': expected [width, height], whole cells in 8..1000"},
      {"{generate: {kinds: [cave], sead: 3}}", "env.worlds.generate.sead"},
      {"{generate: {kinds: [cave]}, extra: 1}", "env.worlds.extra"},
      {"{make: {kinds: [cave]}}", "env.worlds.generate"},
      {"{generate: {kinds: [cave], curriculum: {levels: 1000}}}", "key 'env.worlds.generate.curriculum.levels': must be in 1..100"},
      {"{generate: {kinds: [cave], curriculum: {promote_at: 0}}}", "key 'env.worlds.generate.curriculum.promote_at': must be in (0, 1]"},
      {"{generate: {kinds: [cave], curriculum: {window: 0}}}", "curriculum.window"},
  };
  for (const auto& [value, want] : bad) {
    const std::string e = error_of(f, {"env.worlds=" + value});
    EXPECT_NE(e.find(want), std::string::npos) << value << ": " << e;
  }
}

TEST(RunConfig, RandomizationIsAPhysicsKeyThatRoundTrips) {
  const std::string f = test::source_dir() + "/experiments/robustness/physics_improved_ddpg_randomized.yaml";
  const auto c = load_run_config(f);
  const Randomization& r = c.robot.randomize;
  ASSERT_TRUE(r.any());
  EXPECT_EQ(*r[Knob::LatencyS], (Span{0, 0.06}));
  EXPECT_EQ(*r[Knob::ControlJitterS], (Span{0.005, 0.005}));
  EXPECT_EQ(r.lidar_models.size(), 2u);
  const RunConfig back = parse_run_config(to_yaml(c), f);
  EXPECT_EQ(back.robot.randomize, r);
  EXPECT_EQ(canonical_yaml(back), canonical_yaml(c));
  // Off by default: the paper's config randomizes nothing and writes no randomize key.
  const auto plain = load_run_config(paper("physics_improved_ddpg.yaml"));
  EXPECT_FALSE(plain.robot.randomize.any());
  EXPECT_FALSE(to_yaml(plain)["env"]["randomize"]);
  EXPECT_NE(error_of(paper("grid_improved_ddpg.yaml"), {"env.randomize={latency_s: 0.1}"}).find("only for the physics tier"),
            std::string::npos);
  EXPECT_NE(error_of(paper("physics_improved_ddpg.yaml"), {"env.randomize={latency_s: -1}"})
                .find("key 'env.randomize.latency_s': must be within [0, 10] s"),
            std::string::npos);
  EXPECT_NE(error_of(paper("physics_improved_ddpg.yaml"), {"env.randomize.mass_scal=2"}).find("unknown randomization 'mass_scal'"),
            std::string::npos);
}

TEST(RunConfig, LocalizationIsOdometryOrTheMap) {
  const std::string f = test::source_dir() + "/experiments/robustness/physics_improved_ddpg_randomized.yaml";
  const auto c = load_run_config(f);
  EXPECT_TRUE(c.robot.localization.map);
  const RunConfig back = parse_run_config(to_yaml(c), f);
  EXPECT_TRUE(back.robot.localization.map);
  EXPECT_EQ(canonical_yaml(back), canonical_yaml(c));
  // Odometry by default, and then no key is written (older runs' resolved configs stay as they were).
  const auto plain = load_run_config(paper("physics_improved_ddpg.yaml"));
  EXPECT_FALSE(plain.robot.localization.map);
  EXPECT_FALSE(to_yaml(plain)["env"]["localization"]);
  EXPECT_FALSE(load_run_config(f, {"env.localization=odometry"}).robot.localization.map);
  EXPECT_NE(error_of(paper("physics_improved_ddpg.yaml"), {"env.localization=amcl"})
                .find("key 'env.localization': expected odometry or map, got 'amcl'"),
            std::string::npos);
  EXPECT_NE(error_of(paper("grid_improved_ddpg.yaml"), {"env.localization=map"}).find("only for the physics tier"), std::string::npos);
}

TEST(RunConfig, BlindSectorsAreFarOrFromTheMap) {
  const std::string f = test::source_dir() + "/experiments/robustness/physics_improved_ddpg_randomized.yaml";
  const auto c = load_run_config(f);
  EXPECT_TRUE(c.robot.state.blind_from_map);
  const RunConfig back = parse_run_config(to_yaml(c), f);
  EXPECT_TRUE(back.robot.state.blind_from_map);
  EXPECT_EQ(canonical_yaml(back), canonical_yaml(c));
  // Far by default, and then no key is written (older runs' resolved configs stay as they were).
  const auto plain = load_run_config(paper("physics_improved_ddpg.yaml"));
  EXPECT_FALSE(plain.robot.state.blind_from_map);
  EXPECT_FALSE(to_yaml(plain)["env"]["blind_sectors"]);
  EXPECT_FALSE(load_run_config(f, {"env.blind_sectors=far"}).robot.state.blind_from_map);
  EXPECT_NE(error_of(paper("physics_improved_ddpg.yaml"), {"env.blind_sectors=zero"})
                .find("key 'env.blind_sectors': expected far or map, got 'zero'"),
            std::string::npos);
  EXPECT_NE(error_of(paper("grid_improved_ddpg.yaml"), {"env.blind_sectors=map"}).find("only for the physics tier"), std::string::npos);
}

TEST(RunConfig, ActorsAreForDeepLearnersAndWrittenWhenSet) {
  const auto two = load_run_config(paper("physics_improved_ddpg.yaml"), {"train.actors=2"});
  EXPECT_EQ(two.train.actors, 2);
  EXPECT_EQ(to_yaml(two)["train"]["actors"].as<int>(), 2);
  EXPECT_EQ(parse_run_config(to_yaml(two), two.file).train.actors, 2);
  const auto one = load_run_config(paper("physics_improved_ddpg.yaml"));
  EXPECT_EQ(one.train.actors, 1);
  EXPECT_FALSE(to_yaml(one)["train"]["actors"]);  // older runs' resolved configs stay as they were
  EXPECT_NE(error_of(paper("grid_q_learning.yaml"), {"train.actors=2"}).find("key 'train.actors': parallel actors need a ddpg or td3"),
            std::string::npos);
  EXPECT_NE(error_of(paper("physics_improved_ddpg.yaml"), {"train.actors=0"}).find("train.actors"), std::string::npos);
  EXPECT_NE(error_of(paper("physics_improved_ddpg.yaml"), {"train.actors=65"}).find("train.actors"), std::string::npos);
  EXPECT_NO_THROW(load_run_config(paper("grid_improved_ddpg.yaml"), {"train.actors=2"}));
}

// A changed agent.type is named as the mistake (it was "unknown key 'agent.hidden'"), and an
// unknown key gets the known key it is closest to.
TEST(RunConfig, AChangedAgentTypeAndTyposAreNamedForWhatTheyAre) {
  const std::string t = error_of(paper("grid_improved_ddpg.yaml"), {"agent.type=q_learning"});
  EXPECT_NE(t.find("--set agent.type=q_learning: key 'agent.type': 'q_learning' is tabular, but this agent section has DDPG/TD3 keys (hidden"),
            std::string::npos) << t;
  const std::string b = error_of(paper("grid_q_learning.yaml"), {"agent.type=ddpg"});
  EXPECT_NE(b.find("'ddpg' is a deep learner, but this agent section has tabular keys (alpha)"), std::string::npos) << b;
  EXPECT_NE(error_of(paper("grid_td3.yaml"), {"agent.type=ddpg"}).find("key 'agent.policy_noise': only for agent.type td3"),
            std::string::npos);
  const std::string typo = error_of(paper("grid_improved_ddpg.yaml"), {"agent.hiden=64"});
  EXPECT_NE(typo.find("unknown key 'agent.hiden' (did you mean 'agent.hidden'?)"), std::string::npos) << typo;
  const std::string far = error_of(paper("grid_improved_ddpg.yaml"), {"agent.colour=red"});
  EXPECT_EQ(far.find("did you mean"), std::string::npos) << far;
  EXPECT_NE(error_of(paper("grid_q_learning.yaml"), {"train.episods=3"}).find("(did you mean 'train.episodes'?)"), std::string::npos);
}

// Every learning key has a range, so that nothing accepted overflows: alpha 1000 made the replay's
// priorities infinite and aborted on an internal check.
TEST(RunConfig, LearningKeysAreBoundedSoNothingOverflows) {
  const std::string d = paper("grid_improved_ddpg.yaml");
  for (const char* bad : {"agent.replay.alpha=1000", "agent.replay.eps=1e-300",
                          "agent.action_l2=1e300", "agent.noise.sigma=1e300", "agent.noise.theta=1e300",
                          "agent.noise.mu=1e300", "agent.noise.dt=1e-300"}) {
    const std::string key = std::string(bad).substr(0, std::string(bad).find('='));
    const std::string e = error_of(d, {bad});
    EXPECT_NE(e.find("key '" + key + "'"), std::string::npos) << bad << ": " << e;
    EXPECT_NE(e.find("must be"), std::string::npos) << bad << ": " << e;
  }
  // The discretized OU process diverges for theta * dt >= 2: refused above 1.
  EXPECT_NE(error_of(d, {"agent.noise.theta=3"}).find("theta * dt must be at most 1"), std::string::npos);
  EXPECT_NE(error_of(paper("grid_q_learning.yaml"), {"agent.q_init=1e300"}).find("agent.q_init"), std::string::npos);
  EXPECT_NO_THROW(load_run_config(d, {"agent.replay.alpha=1", "agent.noise.theta=1"}));
}

// The physics filter's escape options: physics only, in range, and never a silent no-op.
TEST(RunConfig, FilterLeadAndReverseArePhysicsOptions) {
  const auto c = load_run_config(paper("physics_improved_ddpg.yaml"), {"prior.filter_lead_s=0.5", "prior.filter_reverse=true"});
  EXPECT_DOUBLE_EQ(c.robot.safety.lead_s, 0.5);
  EXPECT_TRUE(c.robot.filter_reverse);
  EXPECT_NE(error_of(paper("grid_improved_ddpg.yaml"), {"prior.filter_reverse=true"}).find("only for the physics tier"),
            std::string::npos);
  EXPECT_NE(error_of(paper("physics_improved_ddpg.yaml"), {"prior.filter_lead_s=-1"}).find("prior.filter_lead_s"),
            std::string::npos);
  EXPECT_NE(error_of(paper("physics_improved_ddpg.yaml"), {"env.reverse=true", "prior.filter_reverse=true"})
                .find("already reverses"),
            std::string::npos);
  // The delay the filter predicts through: none by default, and then not written.
  EXPECT_DOUBLE_EQ(c.robot.safety.delay_s, 0.0);
  EXPECT_FALSE(to_yaml(c)["prior"]["filter_delay_s"]);
  const auto late = load_run_config(paper("physics_improved_ddpg.yaml"), {"prior.filter_delay_s=0.2"});
  EXPECT_DOUBLE_EQ(late.robot.safety.delay_s, 0.2);
  EXPECT_DOUBLE_EQ(parse_run_config(to_yaml(late), paper("physics_improved_ddpg.yaml")).robot.safety.delay_s, 0.2);
  EXPECT_NE(error_of(paper("physics_improved_ddpg.yaml"), {"prior.filter_delay_s=3"}).find("must be in [0, 2] seconds"),
            std::string::npos);
  EXPECT_NE(error_of(paper("grid_improved_ddpg.yaml"), {"prior.filter_delay_s=0.1"}).find("only for the physics tier"),
            std::string::npos);
  // The obstacle speed the filter allows for: paper30's obstacle's by default, and then not written.
  EXPECT_DOUBLE_EQ(c.robot.safety.obstacle_speed, 0.11);
  EXPECT_FALSE(to_yaml(c)["prior"]["filter_obstacle_speed"]);
  const auto fast = load_run_config(paper("physics_improved_ddpg.yaml"), {"prior.filter_obstacle_speed=0.2"});
  EXPECT_DOUBLE_EQ(fast.robot.safety.obstacle_speed, 0.2);
  EXPECT_DOUBLE_EQ(parse_run_config(to_yaml(fast), paper("physics_improved_ddpg.yaml")).robot.safety.obstacle_speed, 0.2);
  EXPECT_NE(error_of(paper("physics_improved_ddpg.yaml"), {"prior.filter_obstacle_speed=-0.1"})
                .find("key 'prior.filter_obstacle_speed': must be in [0, 10] m/s"),
            std::string::npos);
  EXPECT_NE(error_of(paper("grid_improved_ddpg.yaml"), {"prior.filter_obstacle_speed=0.2"}).find("only for the physics tier"),
            std::string::npos);
}

// Seeds cover 0..2^64-1 exactly (a signed parse used to stop at 2^63-1 and fold every larger
// seed into one); anything else is refused.
TEST(RunConfig, SeedsUseTheWholeUint64Range) {
  for (const char* s : {"9223372036854775807", "9223372036854775808", "9223372036854775809", "18446744073709551615"})
    EXPECT_EQ(load_run_config(paper("grid_q_learning.yaml"), {std::string("seed=") + s}).seed, std::stoull(s)) << s;
  for (const char* s : {"18446744073709551616", "-1", "1.5", "0x10", "[1]"})
    EXPECT_NE(error_of(paper("grid_q_learning.yaml"), {std::string("seed=") + s}).find("0..18446744073709551615"),
              std::string::npos)
        << s;
}

TEST(RunConfig, MissingWorldAndBadFile) {
  const auto d = test::temp_dir();
  const std::string f = test::write(d / "c.yaml", "world: nowhere.yaml\nagent: {type: q_learning, epsilon: {value: 0.1}}\ntrain: {}\n");
  EXPECT_NE(error_of(f, {}).find("nowhere.yaml"), std::string::npos);
  const std::string g = test::write(d / "g.yaml", "world: [unclosed\n");
  EXPECT_NE(error_of(g, {}).find("g.yaml"), std::string::npos);
  EXPECT_NE(error_of((d / "absent.yaml").string(), {}).find("absent.yaml"), std::string::npos);
}

// fuzz_config's finding (tests/fuzz/regressions/config_long_world_path): a world path over the
// file system's name limit was filesystem_error (exit 1); now the key and the reason are named.
TEST(RunConfig, AWorldPathTheSystemCannotLookUpNamesTheKey) {
  const auto d = test::temp_dir();
  const std::string f = test::write(d / "c.yaml", "world: " + std::string(300, 'w') + ".yaml\nagent: {type: q_learning}\n");
  const std::string e = error_of(f, {});
  EXPECT_NE(e.find("world"), std::string::npos) << e;
  EXPECT_NE(e.find("File name too long"), std::string::npos) << e;
  const std::string found = read_text_file(test::source_dir() + "/tests/fuzz/regressions/config_long_world_path");
  const auto k = found.find("\n%%\n");
  ASSERT_NE(k, std::string::npos);
  const std::string g = test::write(d / "found.yaml", found.substr(k + 4));
  EXPECT_THROW(load_run_config(g, {found.substr(0, k)}), InputError);
}

// config.resolved.yaml is written from the structs: reading it back gives the same config, for
// every shipped config and for values that need all 17 digits.
TEST(RunConfig, ResolvedYamlRoundTripsEveryShippedConfig) {
  int n = 0;
  std::vector<std::filesystem::path> shipped;
  for (const char* dir : {"/experiments/paper", "/experiments/generalization"})
    for (const auto& e : std::filesystem::directory_iterator(test::source_dir() + dir))
      if (e.path().extension() == ".yaml" && e.path().filename() != "suites.yaml") shipped.push_back(e.path());
  // experiments/robustness also holds the perturbation grid, and experiments/generalization the
  // held-out suites, which are no run configs.
  shipped.push_back(test::source_dir() + "/experiments/robustness/physics_improved_ddpg_randomized.yaml");
  for (const std::filesystem::path& path : shipped) {
    for (const std::vector<std::string>& sets : {std::vector<std::string>{}, std::vector<std::string>{"seed=7"}}) {
      const RunConfig c = load_run_config(path.string(), sets);
      const std::string text = canonical_yaml(c);
      const auto d = test::temp_dir();
      const RunConfig back = load_run_config(test::write(d / "resolved.yaml", text));
      EXPECT_EQ(canonical_yaml(back), text) << path;
      EXPECT_EQ(back.seed, c.seed);
      EXPECT_EQ(back.agent.ddpg.actor_lr, c.agent.ddpg.actor_lr);
      EXPECT_EQ(back.robot.task.shaping_scale, c.robot.task.shaping_scale);
      EXPECT_EQ(back.worlds, c.worlds);
      EXPECT_EQ(back.generate, c.generate);
      EXPECT_EQ(back.robot.randomize, c.robot.randomize);
      ++n;
    }
  }
  EXPECT_GE(n, 20);
  const RunConfig c = load_run_config(paper("grid_improved_ddpg.yaml"), {"agent.actor_lr=0.1", "agent.tau=0.30000000000000004"});
  const auto d = test::temp_dir();
  const RunConfig back = load_run_config(test::write(d / "r.yaml", canonical_yaml(c)));
  EXPECT_EQ(back.agent.ddpg.actor_lr, 0.1);
  EXPECT_EQ(back.agent.ddpg.tau, 0.30000000000000004);
  // Defaults the user never wrote are spelled out.
  const std::string text = canonical_yaml(load_run_config(paper("grid_q_learning.yaml")));
  for (const char* k : {"checkpoint_every:", "stats_every:", "tabular_state:", "shaping_scale:", "lidar:"})
    EXPECT_NE(text.find(k), std::string::npos) << k;
}

TEST(RunConfig, DiffNamesChangedAddedAndRemovedKeys) {
  const auto d = config_diff("a: 1\nb: {c: 2, d: 3}\n", "a: 1\nb: {c: 5}\ne: [1]\n");
  ASSERT_EQ(d.size(), 3u);
  EXPECT_EQ(d[0], "b.c: 2 -> 5");
  EXPECT_EQ(d[1], "b.d: 3 -> (absent)");
  EXPECT_EQ(d[2], "e[0]: (absent) -> 1");
  EXPECT_TRUE(is_operational_key("train.checkpoint_every"));
  EXPECT_FALSE(is_operational_key("train.episodes"));
}

}  // namespace rlnav::exp
