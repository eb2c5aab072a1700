#pragma once
// Parameter sweeps (README, "Sweeps"): a spec of base configs, a grid of --set keys, named
// variants, random search and seeds, expanded into trials that are ordinary run folders under
// one sweep folder with a manifest; run by a local process pool, resumed, summarized.
#include <csignal>
#include <cstdint>
#include <string>
#include <vector>

namespace rlnav::exp {

// One random-search parameter: uniform, log-uniform (both [lo, hi]) or a choice of YAML values.
struct RandomParam {
  std::string key;
  enum class Kind { Uniform, LogUniform, Choice } kind = Kind::Uniform;
  double lo = 0, hi = 0;
  std::vector<std::string> choices;
};

// The Slurm backend's sbatch options (spec key `slurm:`; flags override them).
struct SlurmConfig {
  std::string time;          // --time, e.g. "02:00:00"; empty: the partition's default
  int cpus_per_task = 1;
  std::string mem;           // --mem, e.g. "2G"; empty: the default
  std::string partition, account, qos;
  std::vector<std::string> extra;  // more "#SBATCH ..." lines, verbatim
  int pack = 1;              // trials per array task, run one after another
  int signal_s = 120;        // SIGUSR1 this long before the time limit: checkpoint and requeue
};

// A named set of overrides. With its own config it is a configuration of its own (crossed with
// the grid, random samples and seeds, not with `configs`): how a comparison of algorithms that
// need different base configs is written. `what` and `panel` are for reports and figures.
struct Variant {
  std::string name;
  std::vector<std::string> overrides;  // "key=value"
  std::string config;                  // absolute, or empty: every config of `configs`
  std::string what;                    // one line saying what it is
  std::string panel;                   // curves of one panel are drawn together
};

struct SweepSpec {
  std::string file;                  // the spec as given
  std::vector<std::string> configs;  // absolute
  // key -> values as YAML text; the grid is their cartesian product.
  std::vector<std::pair<std::string, std::vector<std::string>>> grid;
  std::vector<Variant> variants;
  std::vector<RandomParam> random;
  int random_samples = 0;
  std::uint64_t random_seed = 0;
  std::vector<std::uint64_t> seeds;
  int max_attempts = 3;              // --retry-failed reruns a failed trial up to this many attempts in all
  SlurmConfig slurm;
};

// InputError naming the spec file and key for anything malformed.
SweepSpec load_sweep_spec(const std::string& file);

// One configuration x one seed. `group` names the configuration (the trial without its seed);
// summaries aggregate over the seeds of a group.
struct Trial {
  int id = 0;
  std::string group;                   // readable, shortened with a stable hash when long
  std::string panel, what;             // from its variant
  std::string config;                  // absolute path of the base config
  std::vector<std::string> overrides;  // --set, in order: variant, grid, random
  std::uint64_t seed = 0;
  std::string dir;                     // relative to the sweep folder: trials/<group>/seed<N>
};

// configs x (variants, or none) x (grid product, or one empty point) x (random samples, or
// none), each with every seed; in that order, seeds innermost.
std::vector<Trial> expand(const SweepSpec& s);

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
// Waits until the sweep folder's last Slurm submission (array and summary job) has left the
// queue, polling squeue; false when `stop` was raised first.
bool wait_for_slurm(const std::string& dir, double poll_s, const volatile std::sig_atomic_t* stop);
// One Slurm array task (`rlnav sweep run-task`): its line of the submission's task file, run in
// this process one trial after another; `stop` (SIGTERM/SIGINT/SIGUSR1) makes the running trial
// checkpoint; after SIGUSR1 (the time-limit warning) the task requeues itself.
int run_sweep_task(const std::string& dir, const std::string& tasks_file, int index, const volatile std::sig_atomic_t* stop);
// The trials of a sweep folder, from its manifest.
std::vector<Trial> read_sweep_trials(const std::string& dir);
// Rebuilds trials.csv, summary.csv and summary.md from the trial folders (partial sweeps too).
void summarize_sweep(const std::string& dir);
// Per-trial state from the manifest and the folders, as a table on stdout.
int sweep_status(const std::string& dir);

}  // namespace rlnav::exp
