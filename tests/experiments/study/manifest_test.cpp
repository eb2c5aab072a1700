#include "experiments/study/manifest.hpp"

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "core/fs.hpp"
#include "test_util.hpp"

namespace rlnav::exp {

namespace fs = std::filesystem;

namespace {
Manifest two_trials() {
  Manifest m;
  m.spec = "/x/spec.yaml";
  m.spec_hash = 0x0123456789abcdefULL;
  for (int k = 0; k < 2; ++k) {
    Entry e;
    e.t.id = k;
    e.t.group = "g";
    e.t.config = "/x/c.yaml";
    e.t.overrides = {"agent.alpha=0.5"};
    e.t.seed = static_cast<std::uint64_t>(k);
    e.t.dir = "trials/g/seed" + std::to_string(k);
    m.entries.push_back(e);
  }
  return m;
}
}  // namespace

TEST(Manifest, RoundTripsWithStatusesSpelledOneWay) {
  const auto d = test::temp_dir();
  Manifest m = two_trials();
  m.entries[1].status = TrialStatus::Failed;
  m.entries[1].attempts = 2;
  m.entries[1].exit_status = 1;
  write_manifest(d.string(), m);
  const Manifest b = read_manifest(d.string());
  EXPECT_EQ(b.spec_hash, m.spec_hash);
  ASSERT_EQ(b.entries.size(), 2u);
  EXPECT_EQ(b.entries[1].status, TrialStatus::Failed);
  EXPECT_EQ(b.entries[1].attempts, 2);
  EXPECT_EQ(b.entries[0].t.overrides, m.entries[0].t.overrides);
  EXPECT_NE(read_text_file(d / "manifest.json").find("\"status\": \"failed\""), std::string::npos);
  for (TrialStatus s : {TrialStatus::Pending, TrialStatus::Running, TrialStatus::Done, TrialStatus::Failed,
                        TrialStatus::Interrupted}) {
    TrialStatus t = TrialStatus::Pending;
    EXPECT_TRUE(parse_trial_status(to_string(s), t));
    EXPECT_EQ(t, s);
  }
  TrialStatus t;
  EXPECT_FALSE(parse_trial_status("finished", t));
  test::write(d / "manifest.json", "{\"format\": \"other\"}");
  EXPECT_THROW(read_manifest(d.string()), InputError);
  // A damaged manifest is bad input naming the file, never the JSON library's bare exception.
  for (const char* text : {"{\"format\": \"rlnav-sweep-manifest\", \"trials\": [{\"group\": \"g\"}]}",
                           "{\"format\": \"rlnav-sweep-manifest\", \"spec_hash\": \"zz\", \"trials\": []}",
                           "{\"format\": \"rlnav-sweep-manifest\", \"trials\": [{\"id\": \"one\"}]}",
                           "{\"format\": \"rlnav-sweep-manifest\", \"trials\": {\"id\": 0}}", "[1, 2]", "\"text\"",
                           // fuzz_manifest's finding: no trials key read through [] of a const json, a use after free.
                           "@tests/fuzz/regressions/manifest_no_trials.json"}) {
    const std::string body = text[0] == '@' ? read_text_file(test::source_dir() + "/" + (text + 1)) : text;
    test::write(d / "manifest.json", body);
    try {
      read_manifest(d.string());
      ADD_FAILURE() << text;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("manifest.json"), std::string::npos) << e.what();
    }
  }
}

// Found by a probe: `id: 1e30` printed -2147483648, and `dir: ../outside/seed0` trained and read
// outside the sweep folder.
TEST(Manifest, IdsAreTheTrialsIndexAndFoldersLieUnderTrials) {
  const auto d = test::temp_dir();
  write_manifest(d.string(), two_trials());
  const std::string good = read_text_file(d / "manifest.json");
  auto expect_refused = [&](const std::string& from, const std::string& to, const std::string& what) {
    std::string text = good;
    const auto at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
    test::write(d / "manifest.json", text);
    try {
      read_manifest(d.string());
      ADD_FAILURE() << to;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  expect_refused("\"id\": 0", "\"id\": 1e30", "key 'id'");
  expect_refused("\"id\": 1", "\"id\": 5", "expected 1");
  expect_refused("\"dir\": \"trials/g/seed0\"", "\"dir\": \"../outside/seed0\"", "not under trials/");
  expect_refused("\"dir\": \"trials/g/seed0\"", "\"dir\": \"/tmp/seed0\"", "not under trials/");
  expect_refused("\"dir\": \"trials/g/seed0\"", "\"dir\": \"trials/../../x\"", "not under trials/");
}

TEST(Manifest, ATrialsStateComesFromItsFolderFirst) {
  const auto d = test::temp_dir();
  Manifest m = two_trials();
  const Entry& e = m.entries[0];
  EXPECT_EQ(trial_status(d.string(), e), TrialStatus::Pending);
  test::write(d / e.t.dir / "checkpoint.bin", "x");
  EXPECT_EQ(trial_status(d.string(), e), TrialStatus::Interrupted);
  // A Slurm task's word counts while the folder has not finished.
  test::write(status_file(d.string(), 0), "{\"status\": \"running\", \"attempts\": 1}\n");
  EXPECT_EQ(trial_status(d.string(), e), TrialStatus::Running);
  EXPECT_EQ(read_status(d.string(), 0).value("attempts", 0), 1);
  test::write(d / e.t.dir / "summary.json", "{}");
  EXPECT_EQ(trial_status(d.string(), e), TrialStatus::Done);
  Entry f = m.entries[1];
  f.status = TrialStatus::Failed;
  EXPECT_EQ(trial_status(d.string(), f), TrialStatus::Failed);
}

// What Slurm tasks recorded reaches the manifest (it said pending, 0 attempts, exit -1 after a
// finished Slurm sweep).
TEST(Manifest, RefreshingTakesTheTasksRecordsAndTheFolders) {
  const auto d = test::temp_dir();
  write_manifest(d.string(), two_trials());
  test::write(status_file(d.string(), 0), "{\"status\": \"done\", \"attempts\": 2, \"exit_status\": 0}\n");
  test::write(d / "trials/g/seed0/summary.json", "{}");
  test::write(status_file(d.string(), 1), "{\"status\": \"failed\", \"attempts\": 3, \"exit_status\": 2}\n");
  const Manifest m = refresh_manifest(d.string());
  EXPECT_EQ(m.entries[0].status, TrialStatus::Done);
  EXPECT_EQ(m.entries[0].attempts, 2);
  EXPECT_EQ(m.entries[0].exit_status, 0);
  EXPECT_EQ(m.entries[1].status, TrialStatus::Failed);
  EXPECT_EQ(m.entries[1].attempts, 3);
  EXPECT_EQ(m.entries[1].exit_status, 2);
  const Manifest again = read_manifest(d.string());  // written back
  EXPECT_EQ(again.entries[0].attempts, 2);
  EXPECT_EQ(again.entries[1].status, TrialStatus::Failed);
}

TEST(Manifest, TheSweepsIdentityIsItsExpandedTrials) {
  Manifest m = two_trials();
  std::vector<Trial> t = {m.entries[0].t, m.entries[1].t};
  const std::uint64_t h = trials_hash(t);
  t[1].overrides = {"agent.alpha=0.6"};
  EXPECT_NE(trials_hash(t), h);
  SweepSpec s;
  s.file = "spec.yaml";
  EXPECT_NE(expanded_yaml(s, t).find("agent.alpha=0.6"), std::string::npos);
}

}  // namespace rlnav::exp
