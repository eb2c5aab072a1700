#pragma once
// `rlnav reproduce paper`: every algorithm of the comparison, N seeds each, as parallel
// `rlnav run` processes; then summary.csv, report.md and learning_curves.png.
#include <functional>
#include <string>
#include <vector>

#include "experiments/metrics.hpp"

namespace rlnav::exp {

struct ReproduceOptions {
  std::string out = "reproduce/paper";
  int seeds = 10;
  int jobs = 0;        // 0: the core count
  int episodes = 0;    // 0: each config's own budget
  int eval_episodes = 100;  // physics: test episodes per run and start kind
  std::vector<std::string> only;
  std::string rlnav_exe;    // the rlnav binary that runs each `rlnav run` (absolute path)
  std::string configs_dir;  // default: the source tree's experiments/paper
};

int reproduce_paper(const ReproduceOptions& o);
// `rlnav reproduce physics`: DDPG, TD3, the improved DDPG and its ablations on the physics tier,
// each run then evaluated on 100 episodes of the world's start and goal and 100 random pairs.
int reproduce_physics(const ReproduceOptions& o);

// One algorithm of a comparison: a config of the configs folder plus --set overrides.
struct Algorithm {
  std::string name;
  std::string config;                  // file in the configs folder
  std::vector<std::string> overrides;  // --set for ablations
  std::string what;                    // one line for the report
};

// One child process of a study: argv[0] is an executable; stdout and stderr go to `log`
// (default dir + ".log").
struct Job {
  std::string label;
  int seed = 0;
  std::string dir, log;
  std::vector<std::string> argv;
  bool skip = false;  // already finished (a rerun of an interrupted study)
  bool truncate_log = false;  // the log is the job's whole output (an eval's JSON), not appended to
  // Set by run_jobs: running while its process lives, then its exit status (128 + signal when killed).
  bool running = false;
  int exit_status = -1;
};
// Runs the jobs, at most `jobs` at a time, with progress on stderr (`what`: its label); returns
// the failures. on_change, when given, is called as each job starts and ends.
std::vector<std::string> run_jobs(std::vector<Job>& todo, int jobs, const std::string& what = "reproduce",
                                  const std::function<void(const Job&)>& on_change = {});
// `rlnav run` jobs for every algorithm and seed 0..seeds-1, into out/runs/<algorithm>/seed<N>:
// finished runs (summary.json) are skipped, interrupted ones resumed from their checkpoints.
// InputError when a run there was started with another config.
std::vector<Job> training_jobs(const std::vector<Algorithm>& algos, const ReproduceOptions& o, const std::string& configs);
std::vector<EpisodeRow> read_episodes(const std::string& file);
// A run folder killed before its first checkpoint holds nothing to resume: renamed to
// DIR.incomplete[N] (never deleted) so the run can start afresh there.
void move_aside_unstarted(const std::string& dir);
// A python3 with matplotlib ($RLNAV_PYTHON, /usr/bin/python3, python3), or empty.
std::string find_python();

}  // namespace rlnav::exp
