#pragma once
// The sweep's Slurm backend (docs/sweeps.md#slurm): trials as array tasks that each run
// `rlnav sweep run-task` (run_trial in the task's process), a summary job after them, waiting,
// and the scheduler's word on a sweep's jobs.
#include <csignal>
#include <string>
#include <vector>

#include "experiments/study/manifest.hpp"
#include "experiments/study/sweep.hpp"

namespace rlnav::exp {

// The array job's batch script for `n_tasks` lines of the tasks file.
std::string sbatch_script(const std::string& dir, const SlurmConfig& c, const SweepOptions& o, const std::string& tasks,
                          std::size_t n_tasks, const std::string& exe);
// InputError naming the option when a value that reaches the batch script holds a control character.
void check_script_values(const std::string& out, const SlurmConfig& c);
// Submits the trials not done (failed ones with --retry-failed) as an array job and the
// summary job after it; returns at once.
int submit_slurm(const std::string& out, const SweepSpec& spec, Manifest& m, const SweepOptions& o);
// One Slurm array task (`rlnav sweep run-task`): its line of the submission's task file, run in
// this process one trial after another; `stop` (SIGTERM/SIGINT/SIGUSR1) makes the running trial
// checkpoint; after SIGUSR1 (the time-limit warning) the task requeues itself.
int run_sweep_task(const std::string& dir, const std::string& tasks_file, int index, const volatile std::sig_atomic_t* stop);
// Waits until the sweep folder's last Slurm submission (array and summary job) has left the
// queue, polling squeue; false when `stop` was raised first.
bool wait_for_slurm(const std::string& dir, double poll_s, const volatile std::sig_atomic_t* stop);
// What squeue says of the folder's submissions (sweep status).
void print_slurm_jobs(const std::string& dir);
// Runs a program (no shell) and returns its stdout; throws with its output when it fails.
std::string capture(const std::vector<std::string>& argv);

}  // namespace rlnav::exp
