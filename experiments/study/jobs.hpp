#pragma once
// The process pool studies run on (docs/sweeps.md#backends): each job is a forked child of this
// process that runs a function (a trial, an evaluation) or a program (a plot script), at most J
// at a time, with its output in a log.
#include <csignal>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace rlnav::exp {

struct Job {
  std::string label;
  std::uint64_t seed = 0;
  std::string dir, log;
  // What the child does: `body` returns its exit status (InputError: 2, NoAnswer: 3, any other
  // error: 1); `stop` is raised by SIGINT/SIGTERM in the child, as in `rlnav run`. Or, without a
  // body, argv: a program (argv[0] an executable, no shell).
  std::function<int(const volatile std::sig_atomic_t* stop)> body;
  std::vector<std::string> argv;
  bool skip = false;          // already finished (a rerun of an interrupted study)
  bool truncate_log = false;  // the log is the job's whole output, not appended to
  // Set by run_jobs: running while its process lives, then its exit status (128 + signal when killed).
  bool running = false;
  int exit_status = -1;
};

// Runs the jobs, at most `jobs` at a time, with progress on stderr (`what`: its label); returns
// the failures. on_change, when given, is called as each job starts and ends. Stdout and stderr
// of a job go to `log` (default dir + ".log"), appended unless truncate_log.
std::vector<std::string> run_jobs(std::vector<Job>& todo, int jobs, const std::string& what = "jobs",
                                  const std::function<void(const Job&)>& on_change = {});

// A python3 with matplotlib ($RLNAV_PYTHON, /usr/bin/python3, python3), or empty.
std::string find_python();

}  // namespace rlnav::exp
