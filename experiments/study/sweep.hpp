#pragma once
// Parameter sweeps (docs/sweeps.md): a spec's trials, each an ordinary run folder under one sweep
// folder with a manifest, run by a local process pool or a Slurm array, resumed, summarized.
#include <csignal>
#include <string>
#include <vector>

#include "experiments/run/trainer.hpp"
#include "experiments/study/manifest.hpp"
#include "experiments/study/spec.hpp"

namespace rlnav::exp {

struct SweepOptions {
  std::string out;        // default sweeps/<spec stem>
  int jobs = 0;           // 0: the core count
  bool dry_run = false;   // print the trials (and what would be run), run nothing
  bool resume = false;    // accepted for clarity: a sweep folder is always continued
  bool retry_failed = false;
  std::string rlnav_exe;  // the binary each trial runs
  std::string backend = "local";  // local | slurm
  SlurmConfig slurm;              // with backend slurm: the spec's, with the flags' changes
  bool slurm_set = false;         // `slurm` was filled from flags on top of the spec's
};

// Runs the sweep; returns the exit status (0 when every trial finished, 1 otherwise). With the
// Slurm backend it returns after submitting.
int run_sweep(const std::string& spec_file, const SweepOptions& o);
int run_sweep(const SweepSpec& spec, const SweepOptions& o);  // a spec changed in memory (reproduce)

// One trial, the one way both backends run it (a forked child of the local pool, or a Slurm
// array task): its folder continued from the checkpoint, or started afresh (a folder killed
// before its first checkpoint is moved aside first).
RunResult run_trial(const std::string& sweep_dir, const Trial& t, const volatile std::sig_atomic_t* stop);

}  // namespace rlnav::exp
