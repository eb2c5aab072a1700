#pragma once
// Full checkpoints (docs/run-folders.md#checkpoints): one file holding the resolved config, the
// run loop's state and the learner's whole training state, behind a header with the format
// version, the payload's length and a checksum. Written atomically and streamed, so a
// million-transition replay buffer is not copied in memory first.
#include <cstdint>
#include <streambuf>
#include <string>
#include <string_view>

#include "agent/learner.hpp"

namespace rlnav::exp {

// 2: the loop state counts demonstration and test steps; 3: it holds the kept policy
// (train.keep_best); 4: its rows in the field table's order (results.hpp).
inline constexpr std::uint32_t kCheckpointVersion = 4;

// The small sections; the learner's state is streamed after them.
struct CheckpointSections {
  std::string config;  // canonical_yaml of the run's config
  std::string loop;    // the run loop's deterministic state
  std::string times;   // what differs between identical runs: elapsed times, CSV byte sizes
};

struct CheckpointWriteStats {
  std::uint64_t bytes = 0;
  double seconds = 0;
};

// Atomically (temp file, fsync, rename, fsync of the folder). On failure (disk full, an
// unwritable folder) throws std::runtime_error and leaves the previous file untouched.
// kill_after_bytes > 0 is fault injection for tests: SIGKILL once that much is written.
CheckpointWriteStats write_checkpoint(const std::string& file, const CheckpointSections& s, const agent::Learner& learner,
                                      std::uint64_t kill_after_bytes = 0);

struct Checkpoint {
  CheckpointSections sections;
  std::string data;                 // the whole file
  std::size_t learner_offset = 0;   // the learner's state: data[learner_offset, end)
  std::uint64_t state_hash = 0;     // over config, loop and learner: equal for identical runs
  std::string_view learner() const { return std::string_view(data).substr(learner_offset); }
};

// True when the file starts like a full checkpoint (older runs hold a bare policy blob).
bool is_full_checkpoint(const std::string& file);
// InputError naming the file when it is missing, truncated, fails its checksum or has another
// format version (policy_only, for evaluation and films: versions 2 and 3 too, whose learner
// state is laid out as this one's).
Checkpoint read_checkpoint(const std::string& file, bool policy_only = false);
// An input stream over bytes already in memory (a checkpoint's learner section), without a copy.
struct MemBuf : std::streambuf {
  MemBuf(const char* p, std::size_t n) {
    char* b = const_cast<char*>(p);
    setg(b, b, b + n);
  }
};
// A checkpoint file around any payload (sections then learner state) with a header whose
// lengths and checksums match it: for the fuzzer, which must get past the checksum to reach the
// parsers behind it.
std::string seal_checkpoint(std::string_view payload);

}  // namespace rlnav::exp
