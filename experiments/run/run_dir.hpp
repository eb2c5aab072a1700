#pragma once
// A run folder (docs/run-folders.md): the only code that knows its file names and tells its
// state, and reads a finished run back for the sweep, the reports and Python.
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "experiments/run/metrics.hpp"

namespace rlnav::exp {

// A finished run as its files hold it.
struct FinishedRun {
  std::vector<EpisodeRow> rows;
  nlohmann::json summary;
  RunMetrics metrics;  // recomputed from the rows, against the summary's reference length
};

class RunDir {
 public:
  // Empty: nothing to resume (no checkpoint, or no folder); Started: a checkpoint, no summary;
  // Finished: summary.json, written last.
  enum class State { Empty, Started, Finished };

  explicit RunDir(std::filesystem::path dir) : dir_(std::move(dir)) {}
  const std::filesystem::path& path() const { return dir_; }
  std::string str() const { return dir_.string(); }

  State state() const;

  std::filesystem::path config() const { return dir_ / "config.resolved.yaml"; }
  std::filesystem::path checkpoint() const { return dir_ / "checkpoint.bin"; }
  std::filesystem::path summary() const { return dir_ / "summary.json"; }
  std::filesystem::path episodes() const { return dir_ / "episodes.csv"; }
  std::filesystem::path train() const { return dir_ / "train.csv"; }
  std::filesystem::path evals() const { return dir_ / "eval.csv"; }
  std::filesystem::path resume_log() const { return dir_ / "resume_changes.log"; }
  static const char* lock_name() { return ".rlnav.lock"; }
  // The files a run writes; a folder holding one of them is not started again.
  static const std::vector<std::string>& run_files();
  // The first run file the folder holds, or empty.
  std::string held_run_file() const;

  // Episode recordings of the run loop: recordings/KIND_NNNNNN.json (kind train or eval).
  std::filesystem::path recordings() const { return dir_ / "recordings"; }
  std::filesystem::path recording(const std::string& kind, long long episode) const;
  // The episodes recorded as `kind`, in order (files of other names are ignored).
  std::vector<std::uint64_t> recorded(const std::string& kind) const;
  // rlnav eval --record: eval_recordings/test_NNNNNN.json beside the checkpoint.
  std::filesystem::path eval_recordings() const { return dir_ / "eval_recordings"; }
  static std::string test_recording_name(int i);

  // InputError (naming the file) when the run has not finished or its files are malformed.
  FinishedRun read() const;
  void write_summary(const nlohmann::json& j) const;  // atomically
  // A folder killed before its first checkpoint holds nothing to resume: renamed to
  // DIR.incomplete[N] (never deleted) so the run can start afresh there.
  void move_aside_if_empty() const;

 private:
  std::filesystem::path dir_;
};

}  // namespace rlnav::exp
