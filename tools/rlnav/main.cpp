// rlnav: the command line (docs/cli.md). Exit status: 0 ok, 1 failure, 2 bad input, 3 no answer.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>

#include "core/error.hpp"
#include "experiments/run/trainer.hpp"
#include "tools/rlnav/commands.hpp"

int main(int argc, char** argv) {
  using namespace rlnav;
  CLI::App app{"rlnav: reinforcement-learning path planning testbed for mobile robots"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "rlnav 0.1.0 (git " + rlnav::exp::git_revision() + ")");
  int status = 0;

  std::vector<std::string> check_files, check_pkg;
  auto* check = app.add_subcommand("check", "Validate maps, worlds, run configs and robots and print a summary of each");
  check->add_option("files", check_files, "Files: ASCII maps (.txt), map_server maps, world files, run configs, URDFs")
      ->required();
  check->add_option("--package-path", check_pkg, "Folder containing ROS packages for package:// URIs (repeatable)");

  cli::RobotInfoArgs ri;
  auto* rinfo = app.add_subcommand("robot-info", "Links, joints, mass, drive wheels and sensor frames of a URDF");
  rinfo->add_option("urdf", ri.urdf, "URDF file")->required();
  rinfo->add_option("--package-path", ri.package_path,
                    "Folder containing ROS packages for package:// URIs (repeatable; also RLNAV_PACKAGE_PATH)");
  rinfo->add_flag("--json", ri.json, "Print JSON (keys wheel_radius, wheel_separation, mass, links, joints, ...)");

  cli::PlanArgs pa;
  auto* plan = app.add_subcommand("plan", "Shortest 8-connected path (A*, no corner cutting) between two cells");
  plan->add_option("--map", pa.map, "Map file (.txt or map_server .yaml) or world file")->required();
  plan->add_option("--start", pa.start, "Start cell X,Y (x column from the left, y row from the bottom)")->required();
  plan->add_option("--goal", pa.goal, "Goal cell X,Y")->required();
  plan->add_flag("--json", pa.json, "Print {length_cells, length_m, path} as JSON");

  cli::DriveArgs da;
  auto* drv = app.add_subcommand("drive", "Drive the physics robot with a constant command from the world's start");
  drv->add_option("--world", da.world, "World file (its robot: key names the URDF)")->required();
  drv->add_option("--cmd", da.cmd, "Command V,OMEGA (m/s, rad/s; clamped to the robot's limits)")->required();
  drv->add_option("--seconds", da.seconds, "Duration (rounded to whole control steps)")->required();
  drv->add_option("--robot", da.robot, "URDF instead of the world's robot");
  drv->add_option("--package-path", da.package_path, "Folder containing ROS packages for package:// URIs (repeatable)");
  drv->add_flag("--json", da.json, "Print JSON: x, y, yaw, contact (\"wall\", \"obstacle\" or null), ...");

  cli::SenseArgs sa;
  auto* sns = app.add_subcommand("sense", "One reading of every sensor and the state vector at a pose");
  sns->add_option("--world", sa.world, "World file (its robot: and sensors: keys)")->required();
  sns->add_option("--pose", sa.pose, "Robot pose X,Y,YAW (m, m, rad; default: the world's start)");
  sns->add_option("--noise", sa.noise, "Sensor noise: on or off")->check(CLI::IsMember({"on", "off"}));
  sns->add_option("--seed", sa.seed, "Seed of the noise streams (0..2^64-1)");
  sns->add_option("--robot", sa.robot, "URDF instead of the world's robot");
  sns->add_option("--package-path", sa.package_path, "Folder containing ROS packages for package:// URIs (repeatable)");
  sns->add_flag("--json", sa.json, "One line of JSON: lidar, ultrasonic, imu, encoders, pose, state");

  cli::RenderArgs rd;
  auto* rnd = app.add_subcommand("render", "Film an episode off-screen (OSMesa) to an H.264 MP4 and/or PNG frames");
  rnd->add_option("run_dir", rd.run_dir,
                  "Run folder whose recorded episode to film (with --episode), or a recording file (RUN/eval_recordings/test_NNNNNN.json)");
  rnd->add_option("--episode", rd.episode, "Recorded training episode number");
  rnd->add_flag("--eval", rd.eval, "The greedy evaluation recorded after that episode instead");
  rnd->add_option("--world", rd.world, "World file: with --cmd; or in place of the world of --checkpoint or of a recorded episode (a run folder whose world moved)");
  rnd->add_option("--cmd", rd.cmd, "Film the physics robot driving V,OMEGA (m/s, rad/s) from the world's start");
  rnd->add_option("--seconds", rd.seconds, "Duration with --cmd");
  rnd->add_option("--checkpoint", rd.checkpoint, "Film one greedy episode of a run's checkpoint.bin");
  rnd->add_option("--out", rd.out, "MP4 file to write");
  rnd->add_option("--frames", rd.frames, "Folder for PNG frames (frame_000000.png, ...)");
  rnd->add_option("--camera", rd.camera, "top (orthographic, whole map) or chase (behind the robot)");
  rnd->add_option("--width", rd.width, "Image width in pixels (even; default 640)");
  rnd->add_option("--height", rd.height, "Image height in pixels (even; default 480)");
  rnd->add_option("--fps", rd.fps, "Frames per second in [0.1, 1000] (default: one control step per frame in real time; grid 5)");
  rnd->add_flag("--lidar", rd.lidar, "Draw the lidar beams and hits (recorded with --cmd and --checkpoint)");
  rnd->add_flag("--no-overlay", rd.no_overlay, "No text overlay");
  rnd->add_option("--robot", rd.robot, "URDF instead of the world's robot (--cmd)");
  rnd->add_option("--package-path", rd.package_path, "Folder containing ROS packages for package:// URIs (repeatable)");

  cli::RunArgs ra;
  auto* run = app.add_subcommand("run", "Train one agent on one world and write a run folder");
  auto* run_config = run->add_option("config", ra.config, "Run config (YAML)");
  auto* run_resume = run->add_option("--resume", ra.resume,
                                     "Continue the run in this folder from its last checkpoint (after a kill, a signal or "
                                     "an error) exactly as if it had not stopped");
  run_config->excludes(run_resume);
  run->add_option("--out", ra.out, "Run folder (default runs/<config>__seed<N>__<time>)")->excludes(run_resume);
  run->add_option("--seed", ra.seed, "Seed (overrides the config's seed; 0..2^64-1)")->excludes(run_resume);
  run->add_option("--set", ra.sets, "Override a config key: key.path=value (repeatable)");
  run->add_flag("--allow-config-change", ra.allow_config_change,
                "With --resume and --set: continue with changed settings (recorded in resume_changes.log)");
  run->add_flag("--quiet", ra.quiet, "No progress on stderr");

  cli::EvalArgs ea;
  auto* evl = app.add_subcommand("eval", "Greedy episodes of a run's checkpoint, or of a classical planner, on a fixed seeded test set");
  evl->add_option("checkpoint", ea.checkpoint, "RUN_DIR/checkpoint.bin (read with the run folder's config)");
  evl->add_option("--planner", ea.planner, "Instead of a checkpoint: dwa or pure_pursuit (docs/planners.md)");
  evl->add_option("--config", ea.config, "With --planner: the run config whose env it drives (default the shipped physics_improved_ddpg.yaml)");
  evl->add_option("--world", ea.worlds, "Evaluate on these worlds instead of the run's: files, folders or .txt world lists (repeatable)");
  evl->add_option("--episodes", ea.episodes, "Test episodes (default 100)")->check(CLI::Range(1, 1000000));
  evl->add_option("--seed", ea.seed, "Test-set seed (default 0; 0..2^64-1)");
  evl->add_flag("--random-pairs", ea.random_pairs, "Random start/goal pairs (physics tier)");
  evl->add_option("--record", ea.record, "Record the first K episodes into RUN_DIR/eval_recordings/ (a planner's: ./eval_recordings/NAME/)")
      ->check(CLI::Range(0, 1000000));
  evl->add_flag("--mcap", ea.mcap, "With --record: each recorded physics episode also as an MCAP file beside it (docs/export.md)");
  evl->add_option("--perturb", ea.perturb,
                  "Evaluate under a perturbation: an env.randomize key=value (a number or [lo,hi]; repeatable; "
                  "docs/environments.md#domain-randomization)");
  evl->add_flag("--json", ea.json, "Print JSON (keys: docs/formats.md#eval-json)");

  cli::SoakArgs sk;
  auto* soak = app.add_subcommand("soak", "Random actions through many episodes; resident memory at start, after warm-up, at end");
  soak->add_option("config", sk.config, "Run config (its env: the world, tier, sensors)")->required();
  soak->add_option("--set", sk.sets, "Override a config key (repeatable)");
  soak->add_option("--steps", sk.steps, "Stop after this many steps (default 1000000)")->check(CLI::Range(1LL, 10000000000LL));
  soak->add_option("--episodes", sk.episodes, "... or this many episodes")->check(CLI::Range(1LL, 10000000000LL));
  soak->add_option("--seed", sk.seed, "Seed of the actions and episodes (default 0)");
  soak->add_flag("--json", sk.json, "Print JSON: steps, episodes, rss_start_mb, rss_warm_mb, rss_end_mb, seconds");

  cli::ReproduceArgs rp;
  auto* repro = app.add_subcommand("reproduce", "Regenerate a published comparison (report, table, plots)");
  repro->add_option("what", rp.what, "Which comparison: paper (the grid tier), physics, robustness (docs/results/robustness.md) or "
                 "generalization (docs/results/generalization.md)")
      ->check(CLI::IsMember({"paper", "physics", "robustness", "generalization"}));
  repro->add_option("--out", rp.out, "Report folder (default reproduce/WHAT)");
  repro->add_option("--backend", rp.backend, "paper: local (a process pool) or slurm (submits the sweep, waits, writes the report)")
      ->check(CLI::IsMember({"local", "slurm"}));
  repro->add_option("--spec", rp.spec, "paper: the sweep spec (default experiments/sweeps/paper_grid.yaml)");
  repro->add_option("--seeds", rp.seeds, "Seeds per algorithm (default: the spec's 10 on the grid, 5 on the physics tier)")
      ->check(CLI::Range(1, 1000));
  repro->add_option("--jobs", rp.jobs, "Parallel processes (default: the core count)")->check(CLI::Range(1, 1024));
  repro->add_option("--episodes", rp.episodes, "Override every config's train.episodes (quick looks)")
      ->check(CLI::Range(1, 100000000));
  repro->add_option("--only", rp.only, "Run only these algorithms (repeatable)");
  repro->add_option("--eval-episodes", rp.eval_episodes,
                    "physics: test episodes per run, paper start and random pairs (default 100); robustness: per cell "
                    "(default the grid's)")
      ->check(CLI::Range(1, 100000));
  repro->add_option("--suites", rp.suites,
                    "generalization: the held-out suites (default experiments/generalization/suites.yaml)");
  repro->add_option("--barn", rp.barn, "generalization: BARN's folder as published (default: the suites file's barn:)");
  repro->add_option("--perturbations", rp.perturbations,
                    "robustness: the perturbation grid (default experiments/robustness/perturbations.yaml)");

  std::vector<std::string> plot_runs;
  std::string plot_out = "curves.png";
  auto* plt = app.add_subcommand("plot", "Learning curves of run folders side by side (greedy success, return, steps)");
  plt->add_option("runs", plot_runs, "Run folders (any: copied or unfinished ones too)")->required();
  plt->add_option("--out", plot_out, "The figure (.png; its numbers beside it in .csv), default curves.png");

  cli::WorldsGenerateArgs wg;
  auto* wld = app.add_subcommand("worlds", "Procedural worlds (docs/worlds.md): generate them, list the generators");
  wld->require_subcommand(1);
  auto* wgen = wld->add_subcommand("generate", "Write K navigable worlds of a kind and their difficulty to DIR/worlds.csv");
  wgen->add_option("kind", wg.kind, "cave, rooms, maze, pillars or corridor")->required();
  wgen->add_option("params", wg.params, "Generator parameters key=value (rlnav worlds kinds lists them)");
  wgen->add_option("--seed", wg.seed, "Seed of the first world; world i has seed N + i (below 2^63, where runs' generated training worlds are; default 0)");
  wgen->add_option("--count", wg.count, "Worlds to write (default 1)")->check(CLI::Range(1, 100000));
  wgen->add_option("--out", wg.out, "Folder for KIND_SEED.yaml, KIND_SEED.txt and worlds.csv")->required();
  wgen->add_option("--size", wg.size, "Map size WxH in cells, border walls included (default 30x30)");
  wgen->add_option("--cell", wg.cell, "Metres per cell (default 0.25)");
  wgen->add_option("--robot", wg.robot, "URDF the worlds must admit and name (default: the TurtleBot3 Burger)");
  auto* wkinds = wld->add_subcommand("kinds", "Every generator's parameters with their ranges and defaults");

  cli::ImportBarnArgs ib;
  auto* imp = app.add_subcommand("import", "Benchmarks' worlds as rlnav worlds (docs/worlds.md#barn)");
  imp->require_subcommand(1);
  auto* ibarn = imp->add_subcommand("barn", "BARN's 300 worlds (SDF cylinders and .npy paths) with their difficulty and splits");
  ibarn->add_option("src", ib.src, "BARN's folder: worlds/world_N.world and path_files/path_N.npy")->required();
  ibarn->add_option("--out", ib.out, "Folder for world_N.yaml, maps/, splits/ and worlds.csv")->required();
  ibarn->add_option("--layout", ib.layout, "arena (BARN's task: the whole arena, its start and goal) or field (the 30 x 30 field, the path's ends)")
      ->check(CLI::IsMember({"arena", "field"}));
  ibarn->add_option("--robot", ib.robot, "URDF the worlds must admit and name (default: the TurtleBot3 Burger)");
  ibarn->add_option("--time-factor", ib.time_factor, "Time limit over the route's time at the robot's top speed (default 3)");

  cli::ExportArgs ex;
  auto* exp_cmd = app.add_subcommand("export", "Take a policy or an episode out of rlnav: ONNX actor, observation spec, MCAP for Foxglove (docs/export.md)");
  exp_cmd->add_option("source", ex.source, "RUN/checkpoint.bin (--onnx, --observation-spec), a run folder with --episode, or a recording .json (--mcap)")->required();
  exp_cmd->add_option("--onnx", ex.onnx, "Write the actor as an ONNX model (IR 8, opset 13) with its metadata");
  exp_cmd->add_option("--observation-spec", ex.spec, "Write what each observation element is, from which sensor, frame and unit (JSON)");
  exp_cmd->add_option("--mcap", ex.mcap, "Write a recorded physics episode as MCAP with Foxglove's schemas");
  exp_cmd->add_option("--episode", ex.episode, "The run folder's recorded episode (with --mcap)")->check(CLI::NonNegativeNumber);
  exp_cmd->add_flag("--eval", ex.eval, "The greedy evaluation recorded after that episode, not the training episode");

  cli::SweepArgs sw;
  auto* swp = app.add_subcommand("sweep", "Run a parameter sweep (grid, variants, random search, seeds) of run configs");
  swp->add_option("spec", sw.spec, "Sweep spec (YAML; docs/sweeps.md)");
  swp->add_option("--backend", sw.backend, "local (a process pool) or slurm (one sbatch job array)")
      ->check(CLI::IsMember({"local", "slurm"}));
  swp->add_option("--time", sw.time, "slurm: --time of each array task (over the spec's slurm.time)");
  swp->add_option("--cpus-per-task", sw.cpus_per_task, "slurm: --cpus-per-task")->check(CLI::Range(1, 1024));
  swp->add_option("--mem", sw.mem, "slurm: --mem");
  swp->add_option("--partition", sw.partition, "slurm: --partition");
  swp->add_option("--account", sw.account, "slurm: --account");
  swp->add_option("--qos", sw.qos, "slurm: --qos");
  swp->add_option("--pack", sw.pack, "slurm: trials per array task")->check(CLI::Range(1, 100000));
  swp->add_option("--jobs", sw.jobs, "Trials at a time (default: the core count)")->check(CLI::Range(1, 4096));
  swp->add_option("--out", sw.out, "Sweep folder (default sweeps/<spec>)");
  swp->add_flag("--dry-run", sw.dry_run, "List the trials and their state; run nothing");
  swp->add_flag("--resume", sw.resume, "Continue the sweep in --out: skip finished trials, resume interrupted ones");
  swp->add_flag("--retry-failed", sw.retry_failed, "Rerun failed trials (up to the spec's max_attempts in all)");
  auto* sw_status = swp->add_subcommand("status", "Per-trial state of a sweep folder");
  sw_status->add_option("dir", sw.dir, "Sweep folder")->required();
  auto* sw_sum = swp->add_subcommand("summarize", "Rebuild trials.csv, summary.csv and summary.md from the trial folders");
  sw_sum->add_option("dir", sw.dir, "Sweep folder")->required();
  auto* sw_task = swp->add_subcommand("run-task", "One Slurm array task of a sweep (what the sbatch script runs)");
  sw_task->add_option("dir", sw.dir, "Sweep folder")->required();
  sw_task->add_option("--tasks", sw.tasks, "The submission's task file")->required();
  sw_task->add_option("--index", sw.index, "The array task's index")->required()->check(CLI::NonNegativeNumber);
  swp->require_subcommand(0, 1);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  }
  try {
    if (*check) status = cli::check(check_files, check_pkg);
    else if (*rinfo) status = cli::robot_info(ri);
    else if (*plan) status = cli::plan(pa);
    else if (*drv) status = cli::drive(da);
    else if (*sns) status = cli::sense(sa);
    else if (*run) status = cli::run(ra);
    else if (*evl) status = cli::eval(ea);
    else if (*soak) status = cli::soak(sk);
    else if (*rnd) status = cli::render(rd);
    else if (*repro) status = cli::reproduce(rp, argv[0]);
    else if (*sw_status) status = cli::sweep_status(sw);
    else if (*sw_sum) status = cli::sweep_summarize(sw);
    else if (*sw_task) status = cli::sweep_run_task(sw);
    else if (*swp) status = cli::sweep(sw, argv[0]);
    else if (*plt) status = cli::plot(plot_runs, plot_out);
    else if (*wgen) status = cli::worlds_generate(wg);
    else if (*wkinds) status = cli::worlds_kinds();
    else if (*ibarn) status = cli::import_barn(ib);
    else if (*exp_cmd) status = cli::export_policy(ex);
  } catch (const InputError& e) {
    std::fprintf(stderr, "rlnav: error: %s\n", e.what());
    return 2;
  } catch (const NoAnswer& e) {
    std::fprintf(stderr, "rlnav: %s\n", e.what());
    return 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rlnav: failed: %s\n", e.what());
    return 1;
  }
  return status;
}
