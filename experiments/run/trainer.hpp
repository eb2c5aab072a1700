#pragma once
// The run loop: one env, one learner, one run folder (docs/run-folders.md), checkpointed so a
// run resumes bit-exactly after any kill.
#include <csignal>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "experiments/run/config.hpp"
#include "experiments/run/metrics.hpp"
#include "experiments/run/progress.hpp"

namespace rlnav::exp {

struct RunOptions {
  std::string out_dir;      // empty: runs/<config>__seed<N>__<time>
  bool quiet = false;       // no progress on stderr
  std::string label;        // progress label; default the config's stem
  // Polled after every env step: non-zero (the signal's number) makes the run finish the step,
  // write a checkpoint and return with `interrupted` set.
  const volatile std::sig_atomic_t* stop = nullptr;
  // Called after every training episode (Python's progress callback): the episode done, the
  // budget and what the progress line says.
  std::function<void(int episode, int episodes, const ProgressStatus&)> on_episode;
};

// `rlnav run --resume`: the run folder's own config, plus overrides only when allowed (and then
// recorded in the folder's resume_changes.log).
struct ResumeOptions {
  std::vector<std::string> overrides;
  bool allow_config_change = false;
};

struct RunResult {
  std::string dir;
  long long total_steps = 0;
  RunMetrics metrics;
  double reference_m = 0.0;  // the static map's shortest route from the start (m)
  std::vector<EpisodeRow> rows;
  int interrupted = 0;            // the signal that stopped the run, 0 when it finished
  bool already_finished = false;  // resume of a finished run: nothing done
  int episodes_done = 0;
  std::string stopped_at;         // where an interrupted run stopped ("episode 12, step 340")
  double checkpoint_seconds = 0;  // the last checkpoint's write time and size
  std::uint64_t checkpoint_bytes = 0;
  int checkpoints_written = 0;    // by this call (a resume counts its own)
  // train.keep_best: the kept policy the final checkpoint holds (0: none, the final policy).
  int kept_episode = 0;
  double kept_success = 0;
  int test_episodes = 0;
};

RunResult run_training(const RunConfig& cfg, const RunOptions& opt);
// Continues a run from its last checkpoint as if it had never stopped: the CSVs are cut back to
// the checkpoint and the rest is recomputed. InputError (exit 2) when the folder, checkpoint or
// config does not fit, naming what differs.
RunResult resume_training(const std::string& dir, const ResumeOptions& r, const RunOptions& opt);

std::string git_revision();

}  // namespace rlnav::exp
