#pragma once
// The rlnav subcommands; each returns the process exit status and throws InputError (2) or NoAnswer (3).
#include <string>
#include <vector>

namespace rlnav::cli {

int check(const std::vector<std::string>& files, const std::vector<std::string>& package_path = {});
struct RobotInfoArgs {
  std::string urdf;
  std::vector<std::string> package_path;
  bool json = false;
};
int robot_info(const RobotInfoArgs& a);
struct PlanArgs {
  std::string map, start, goal;
  bool json = false;
};
int plan(const PlanArgs& a);
struct RunArgs {
  std::string config, out, resume;
  std::string seed;  // empty: the config's; parsed by seed_arg (0..2^64-1)
  std::vector<std::string> sets;
  bool quiet = false, allow_config_change = false;
};
int run(const RunArgs& a);
struct EvalArgs {
  std::string checkpoint, planner, config;
  std::vector<std::string> worlds;
  int episodes = 100, record = 0;
  std::string seed = "0";
  bool random_pairs = false, json = false, mcap = false;
  std::vector<std::string> perturb;  // key=value of env.randomize, fixed
};
int eval(const EvalArgs& a);
struct SoakArgs {
  std::string config;
  std::vector<std::string> sets;
  long long steps = 1000000, episodes = 1000000000;
  std::string seed = "0";
  bool json = false;
};
int soak(const SoakArgs& a);
struct ReproduceArgs {
  std::string what = "paper", out, backend = "local", spec;
  int seeds = 0, jobs = 0, episodes = 0, eval_episodes = 0;
  std::string perturbations, suites, barn;
  std::vector<std::string> only;
};
int reproduce(const ReproduceArgs& a, const std::string& self_exe);
struct SweepArgs {
  std::string spec, backend = "local", out, dir, tasks;
  int jobs = 0, index = -1;
  bool dry_run = false, resume = false, retry_failed = false;
  // Slurm options over the spec's `slurm:` (unset: the spec's)
  std::string time, mem, partition, account, qos;
  int cpus_per_task = 0, pack = 0;
};
int sweep(const SweepArgs& a, const std::string& self_exe);
// rlnav worlds generate KIND [key=value...] --seed N --count K --out DIR [--size WxH] [--cell M] [--robot URDF]
struct WorldsGenerateArgs {
  std::string kind, out, size = "30x30", cell = "0.25", robot, seed = "0";
  int count = 1;
  std::vector<std::string> params;
};
int worlds_generate(const WorldsGenerateArgs& a);
int worlds_kinds();
// rlnav import barn SRC --out DIR: BARN's 300 worlds as rlnav worlds, their difficulty and splits.
struct ImportBarnArgs {
  std::string src, out, layout = "arena", robot, time_factor = "3";
};
int import_barn(const ImportBarnArgs& a);
struct ExportArgs {
  std::string source, onnx, spec, mcap;
  int episode = -1;
  bool eval = false;
};
// rlnav export CKPT [--onnx FILE] [--observation-spec FILE]; rlnav export RUN --episode N [--eval]
// --mcap FILE, or RECORDING.json --mcap FILE (docs/export.md)
int export_policy(const ExportArgs& a);  // every generator's parameters, ranges and defaults
// rlnav plot RUN... --out FILE.png
int plot(const std::vector<std::string>& runs, const std::string& out);
int sweep_status(const SweepArgs& a);
int sweep_summarize(const SweepArgs& a);
int sweep_run_task(const SweepArgs& a);

struct DriveArgs {
  std::string world, cmd, robot;
  std::vector<std::string> package_path;
  double seconds = 0;
  bool json = false;
};
int drive(const DriveArgs& a);

struct SenseArgs {
  std::string world, pose, noise = "on", robot;
  std::vector<std::string> package_path;
  std::string seed = "0";
  bool json = false;
};
int sense(const SenseArgs& a);

struct RenderArgs {
  std::string run_dir, world, cmd, checkpoint, out, frames, camera = "top", robot;
  std::vector<std::string> package_path;
  std::string episode;  // empty: not given; parsed by render (0..1,000,000,000)
  bool eval = false, lidar = false, no_overlay = false;
  double seconds = 0, fps = 0;
  int width = 640, height = 480;
};
int render(const RenderArgs& a);

// "X,Y" as two integers; InputError naming the option otherwise.
std::pair<int, int> parse_int_pair(const std::string& s, const std::string& option);
std::pair<double, double> parse_double_pair(const std::string& s, const std::string& option);
std::vector<double> parse_doubles(const std::string& s, const std::string& option, std::size_t n);

}  // namespace rlnav::cli
