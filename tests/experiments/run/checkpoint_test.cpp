#include "experiments/run/checkpoint.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <sstream>

#include "agent/tabular.hpp"
#include "core/error.hpp"
#include "core/fs.hpp"
#include "test_util.hpp"

namespace rlnav::exp {

namespace fs = std::filesystem;

namespace {

agent::TabularLearner learner(int visits) {
  agent::TabularConfig c;
  c.kind = agent::TabularConfig::Kind::DynaQ;
  agent::TabularLearner l(50, 4, c, 3);
  for (int i = 0; i < visits; ++i) {
    const agent::Observation o{i % 50, nullptr, 0}, o2{(i + 1) % 50, nullptr, 0};
    l.observe(o, l.act(o, true), -0.1, o2, false, false);
  }
  return l;
}

CheckpointSections sections() { return {"config: 1\n", "loop state", "times"}; }

std::string bytes(const fs::path& f) { return read_text_file(f); }

void expect_input_error(const std::string& file, const std::string& part) {
  try {
    read_checkpoint(file);
    FAIL() << "expected InputError containing '" << part << "'";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(file), std::string::npos) << e.what();
  }
}

}  // namespace

TEST(Checkpoint, RoundTripsSectionsAndLearnerState) {
  const auto d = test::temp_dir();
  const auto l = learner(300);
  const std::string f = (d / "checkpoint.bin").string();
  const auto st = write_checkpoint(f, sections(), l);
  EXPECT_EQ(st.bytes, fs::file_size(f));
  EXPECT_TRUE(is_full_checkpoint(f));
  const Checkpoint c = read_checkpoint(f);
  EXPECT_EQ(c.sections.config, "config: 1\n");
  EXPECT_EQ(c.sections.loop, "loop state");
  EXPECT_EQ(c.sections.times, "times");
  std::ostringstream want;
  l.save_state(want);
  EXPECT_EQ(std::string(c.learner()), want.str());
  // The state hash ignores `times`, which differs between identical runs.
  CheckpointSections other = sections();
  other.times = "other times, longer";
  write_checkpoint((d / "b.bin").string(), other, l);
  EXPECT_EQ(read_checkpoint((d / "b.bin").string()).state_hash, c.state_hash);
  other.loop = "other loop";
  write_checkpoint((d / "b.bin").string(), other, l);
  EXPECT_NE(read_checkpoint((d / "b.bin").string()).state_hash, c.state_hash);
  for (const auto& e : fs::directory_iterator(d)) EXPECT_EQ(e.path().string().find(".tmp"), std::string::npos);
}

TEST(Checkpoint, RefusesMissingTruncatedCorruptedAndOtherVersions) {
  const auto d = test::temp_dir();
  const std::string f = (d / "checkpoint.bin").string();
  expect_input_error(f, "not found");
  write_checkpoint(f, sections(), learner(100));
  const std::string good = bytes(f);
  test::write(f, good.substr(0, good.size() - 1));
  expect_input_error(f, "truncated");
  test::write(f, good.substr(0, 20));
  expect_input_error(f, "truncated");
  for (std::size_t at : {std::size_t{45}, good.size() / 2, good.size() - 1}) {
    std::string flipped = good;
    flipped[at] = static_cast<char>(flipped[at] ^ 0x10);
    test::write(f, flipped);
    expect_input_error(f, "corrupted");
  }
  std::string other = good;
  other[8] = static_cast<char>(kCheckpointVersion + 1);
  test::write(f, other);
  expect_input_error(f, "format version " + std::to_string(kCheckpointVersion + 1));
  other[8] = 1;  // format 1 had no demonstration and test step counts
  test::write(f, other);
  expect_input_error(f, "format version 1");
  test::write(f, "DDP2 a policy-only blob");
  expect_input_error(f, "not an rlnav full checkpoint");
  EXPECT_FALSE(is_full_checkpoint(f));
}

// The fuzzer's helper: sealing a written checkpoint's payload again gives the same file.
TEST(Checkpoint, SealingAPayloadReproducesTheFile) {
  const auto d = test::temp_dir();
  const auto l = learner(100);
  const std::string f = (d / "ck.bin").string();
  write_checkpoint(f, sections(), l);
  const std::string good = bytes(f);
  EXPECT_EQ(seal_checkpoint(std::string_view(good).substr(40)), good);
  test::write(d / "sealed.bin", seal_checkpoint("garbage that is no section"));
  expect_input_error((d / "sealed.bin").string(), "corrupted");
}

// A write that fails (here: the file-size limit a full disk or quota acts like) throws and
// leaves the previous checkpoint byte for byte, with no temp file.
TEST(Checkpoint, AFailedWriteLeavesThePreviousCheckpoint) {
  const auto d = test::temp_dir();
  const std::string f = (d / "checkpoint.bin").string();
  write_checkpoint(f, sections(), learner(10));
  const std::string before = bytes(f);
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::signal(SIGXFSZ, SIG_IGN);
    const rlimit lim{4096, 4096};
    ::setrlimit(RLIMIT_FSIZE, &lim);
    CheckpointSections big = sections();
    big.loop.assign(100000, 'x');
    try {
      write_checkpoint(f, big, learner(10));
    } catch (const std::runtime_error& e) {
      const std::string m = e.what();
      ::_exit(m.find("previous checkpoint is intact") != std::string::npos ? 42 : 43);
    }
    ::_exit(44);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 42);
  EXPECT_EQ(bytes(f), before);
  for (const auto& e : fs::directory_iterator(d)) EXPECT_EQ(e.path().string().find(".tmp"), std::string::npos);
}

}  // namespace rlnav::exp
