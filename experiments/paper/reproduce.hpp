#pragma once
// `rlnav reproduce paper|physics` (docs/results/): the paper's comparison as a shipped sweep
// (experiments/sweeps/paper_*.yaml) run on either backend, then its report.
#include <csignal>
#include <filesystem>
#include <string>
#include <vector>

#include <map>

#include "experiments/run/config.hpp"
#include "experiments/run/metrics.hpp"
#include "experiments/study/jobs.hpp"
#include "experiments/study/spec.hpp"
#include "sim/world/yaml_reader.hpp"

namespace rlnav::exp {

struct ReproduceOptions {
  std::string out = "reproduce/paper";
  int seeds = 0;       // 0: the spec's seeds
  int jobs = 0;        // 0: the core count
  int episodes = 0;    // 0: each config's own budget
  int eval_episodes = 0;    // physics: test episodes per run and start kind (0: 100); robustness: per cell (0: the grid's)
  std::string perturbations;  // robustness: the grid (default experiments/robustness/perturbations.yaml)
  std::string suites;         // generalization: the held-out suites (default experiments/generalization/suites.yaml)
  std::string barn;           // generalization: BARN's folder (default: the suites file's `barn`)
  std::vector<std::string> only;
  std::string rlnav_exe;    // the rlnav binary Slurm's array tasks run (absolute path)
  std::string spec;         // the sweep spec (default experiments/sweeps/paper_{grid,physics}.yaml)
  std::string backend = "local";  // local | slurm (the sweep's backends)
  const volatile std::sig_atomic_t* stop = nullptr;  // slurm: stops the wait for the jobs
};

// `rlnav reproduce paper`: the sweep experiments/sweeps/paper_grid.yaml (with --only, --seeds and
// --episodes applied to it) on either backend into `out`, then report.md, comparison.csv, the
// sweep's summaries and curves, and the video of the best improved-DDPG run.
int reproduce_paper(const ReproduceOptions& o);
// `rlnav reproduce physics`: the sweep experiments/sweeps/paper_physics.yaml, each final checkpoint
// then evaluated on 100 episodes of the world's start and goal and 100 random pairs.
int reproduce_physics(const ReproduceOptions& o);

// The perturbations a robustness study crosses its policies with (docs/results/robustness.md):
// each env.randomize key with one to five strengths, weakest first (acceptance looks at the
// middle one), the tasks (world sets, own starts or random pairs) and the planners beside.
struct PerturbationGrid {
  std::string file;
  int episodes = 50;
  std::vector<std::string> planners;
  struct Task {
    std::string name;
    std::vector<std::string> worlds;  // absolute
    bool random_pairs = false;
  };
  std::vector<Task> tasks;
  struct Cell {
    std::string key, value;  // value as a report shows it
    int strength = 1, strengths = 1;
    Randomization perturb;
  };
  std::vector<Cell> cells;
};
PerturbationGrid load_perturbation_grid(const std::string& file);
// `rlnav reproduce robustness`: the sweep experiments/sweeps/robustness.yaml (its variants are the
// policies), then every final checkpoint and each planner evaluated on every task, unperturbed and
// under each cell, in child processes (an interrupted study resumes); report.md, robustness.csv
// (per policy, task and cell: mean success over seeds, interval, the share kept),
// robustness_runs.csv (every evaluation) and robustness.png.
int reproduce_robustness(const ReproduceOptions& o);

// The held-out suites of a generalization study (docs/results/generalization.md): world files,
// a BARN split imported for a robot, or worlds generated from evaluation seeds; the planners
// beside the policies and the published numbers quoted beside BARN's suites.
struct GeneralizationSuites {
  std::string file;
  std::vector<std::string> planners;
  std::string barn;  // BARN's folder (absolute; empty: none given)
  struct Suite {
    std::string name, what;
    int episodes = 10;  // per world
    int limit = 0;      // > 0: only the first `limit` worlds of the list (quick looks)
    bool random_pairs = false;
    std::vector<std::string> worlds;  // given files (absolute)
    std::string barn_split, robot;    // or a BARN split imported for `robot` (absolute URDF; empty: the Burger)
    std::vector<std::string> kinds;   // or generated: kinds, each with seeds gen_seed.., gen_count of them
    std::uint64_t gen_seed = 0;
    int gen_count = 0;
    std::vector<std::string> gen_params;  // key=value, every kind
  };
  std::vector<Suite> suites;
  struct Anchor {
    std::string method, on;
    double success = 0;
  };
  std::vector<Anchor> anchors;
};
GeneralizationSuites load_generalization_suites(const std::string& file);
// `rlnav reproduce generalization`: the sweep experiments/sweeps/generalization.yaml, then every
// final checkpoint and each planner evaluated on every suite in child processes (resumable);
// report.md (a table per suite: success with intervals over seeds x worlds, collisions, time-outs,
// SPL, time ratio; the published BARN numbers; training cost), generalization.csv,
// generalization_worlds.csv (every world's success and difficulty), barn_difficulty.png and a
// film of the first variant on the hardest BARN world it solved.
int reproduce_generalization(const ReproduceOptions& o);

// A policy a study evaluates: a finished run's final checkpoint, or a planner (empty checkpoint).
struct StudyPolicy {
  std::string name;  // the run's variant (its group) or the planner
  std::uint64_t seed = 0;
  std::string checkpoint;
  std::string run_dir;  // the run's folder (empty for a planner)
  std::string dir;      // where its evaluations go
};
// Every trial of the sweep in `out` (each must be finished: a runtime_error says to run the command
// again), evaluated into <trial>/<sub>; then each planner, into out/planners/<name>.
std::vector<StudyPolicy> study_policies(const std::string& out, const std::string& sub, const std::vector<std::string>& planners);
// The planners a study file lists under `planners` (InputError naming the entry). With
// env_suffix, an entry may be NAME@VARIANT: the planner on that variant's env.
std::vector<std::string> read_planner_list(const YamlReader& y, bool env_suffix = false);
// An entry's planner: NAME of NAME@VARIANT.
std::string planner_of(const std::string& entry);
// A study file's non-empty list of world files under `key`, relative to `base` (the file's
// folder), each checked to exist; absolute and normal.
std::vector<std::string> read_world_files(const YamlReader& y, const std::string& key, const std::filesystem::path& base);
// One evaluation of a study as a job: `p` on `worlds` (episodes each, start kind, perturbation)
// into the eval JSON `result` (`rlnav eval --json`'s), skipped when an earlier run of the study
// left one there with the same worlds, episodes, start kind and perturbation. Planners drive the
// env of `planner_config` (empty: their default).
Job evaluation_job(const StudyPolicy& p, const std::string& label, const std::string& result, const std::vector<std::string>& worlds,
                   int episodes, bool random_pairs, const Randomization& perturb, const std::string& planner_config);
// run_jobs over the evaluations; a runtime_error naming every failure.
void run_evaluations(std::vector<Job>& jobs, int parallel);

// A comparison sweep (experiments/sweeps/paper_*.yaml) with the command's --only (names checked),
// --seeds and --episodes applied and its variants' configs loaded (errors name the spec and the
// variant); run_comparison runs it on o's backend (Slurm: waits for the jobs) and throws when
// trials did not finish.
struct Comparison {
  SweepSpec spec;
  std::map<std::string, RunConfig> cfgs;  // by variant name
};
Comparison load_comparison(const std::string& spec_file, const ReproduceOptions& o);
void run_comparison(const Comparison& c, const ReproduceOptions& o);

// v with `prec` decimals for the reports: "-" when missing in Markdown, empty in CSV.
std::string md_fixed(double v, int prec);
std::string csv_fixed(double v, int prec);

// One algorithm of a comparison: a config plus --set overrides.
struct Algorithm {
  std::string name;
  std::string config;                  // absolute
  std::vector<std::string> overrides;  // --set for ablations
  std::string what;                    // one line for the report
};

}  // namespace rlnav::exp
