#include "experiments/reproduce.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "core/error.hpp"
#include "core/text.hpp"
#include "core/fs.hpp"
#include "experiments/config.hpp"
#include "experiments/film.hpp"
#include "experiments/metrics.hpp"
#include "experiments/run.hpp"
#include "experiments/stats.hpp"
#include "experiments/sweep.hpp"
#include "sim/plan/astar.hpp"
#include "sim/render/video.hpp"
#include "sim/world/world.hpp"

extern char** environ;

namespace rlnav::exp {

namespace fs = std::filesystem;

std::vector<EpisodeRow> read_episodes(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error(file + ": cannot open");
  std::string line;
  std::getline(in, line);
  std::vector<std::string> head;
  {
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, ',')) head.push_back(c);
  }
  // Schema 1 had no schema_version column; its other columns are the same.
  std::vector<std::string> v1 = episode_columns();
  v1.pop_back();
  if (head != episode_columns() && head != v1)
    throw InputError(file + ": line 1: not the columns of an rlnav episodes.csv (schema_version 1 or " +
                     std::to_string(kResultsSchema) + ")");
  std::map<std::string, std::size_t> col;
  for (std::size_t i = 0; i < head.size(); ++i) col[head[i]] = i;
  std::vector<EpisodeRow> rows;
  for (long long n = 2; std::getline(in, line); ++n) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, ',')) f.push_back(c);
    while (f.size() < head.size()) f.emplace_back();
    auto num = [&](const char* k) {
      const std::string& v = f[col.at(k)];
      double x = 0;
      std::string why;
      if (!v.empty() && !parse_double(v, x, why))
        throw InputError(file + ": line " + std::to_string(n) + ": column " + k + ": '" + v + "' " + why);
      return x;
    };
    if (head.size() == episode_columns().size() && num("schema_version") != kResultsSchema)
      throw InputError(file + ": line " + std::to_string(n) + ": schema_version " + f[col.at("schema_version")] +
                       ", this rlnav reads " + std::to_string(kResultsSchema));
    EpisodeRow r;
    r.episode = static_cast<int>(num("episode"));
    r.steps = static_cast<int>(num("steps"));
    r.ret = num("return");
    r.success = num("success") != 0;
    r.collision = f[col.at("collision")];
    r.illegal_actions = static_cast<int>(num("illegal_actions"));
    r.filtered_actions = static_cast<int>(num("filtered_actions"));
    r.path_length = num("path_length");
    r.epsilon = num("epsilon");
    r.evaluated = !f[col.at("eval_success")].empty();
    r.eval_success = num("eval_success") != 0;
    r.eval_path_length = num("eval_path_length");
    r.eval_return = num("eval_return");
    r.eval_steps = static_cast<int>(num("eval_steps"));
    r.eval_collision = f[col.at("eval_collision")];
    r.outcome = f[col.at("outcome")];
    r.path_m = num("path_m");
    r.time_s = num("time_s");
    r.spl = num("spl");
    r.eval_outcome = f[col.at("eval_outcome")];
    r.eval_path_m = num("eval_path_m");
    r.eval_time_s = num("eval_time_s");
    r.eval_spl = num("eval_spl");
    r.eval_reference_m = num("eval_reference_m");
    r.wall_time_s = num("wall_time_s");
    r.cpu_time_s = num("cpu_time_s");
    rows.push_back(r);
  }
  return rows;
}

static std::string fixed_format(int prec) {
  char f[16];
  std::snprintf(f, sizeof f, "%%.%df", prec);
  return f;
}
std::string md_fixed(double v, int prec) { return md_number(v, fixed_format(prec).c_str()); }
std::string csv_fixed(double v, int prec) { return csv_number(v, fixed_format(prec).c_str()); }

namespace {

std::string fmt(double v, int prec = 3) { return md_fixed(v, prec); }
std::string csv_num(double v, int prec) { return csv_fixed(v, prec); }

}  // namespace

void move_aside_unstarted(const std::string& dir) {
  const fs::path d = dir;
  std::error_code ec;
  if (!fs::exists(d, ec)) return;
  fs::path aside = d.string() + ".incomplete";
  for (int k = 2; fs::exists(aside, ec); ++k) aside = d.string() + ".incomplete" + std::to_string(k);
  fs::rename(d, aside, ec);
  if (ec) throw std::runtime_error(dir + ": cannot move an unfinished start aside (" + ec.message() + ")");
}

std::vector<std::string> run_jobs(std::vector<Job>& todo, int jobs, const std::string& what,
                                  const std::function<void(const Job&)>& on_change) {
  std::map<pid_t, Job*> running;
  std::vector<std::string> failed;
  std::size_t next = 0, done = 0, ran = 0;
  const auto t0 = std::chrono::steady_clock::now();
  while (done < todo.size()) {
    while (next < todo.size() && static_cast<int>(running.size()) < jobs) {
      Job& j = todo[next++];
      if (j.skip) {
        ++done;
        continue;
      }
      std::vector<char*> av;
      for (auto& a : j.argv) av.push_back(a.data());
      av.push_back(nullptr);
      posix_spawn_file_actions_t fa;
      posix_spawn_file_actions_init(&fa);
      const std::string log = j.log.empty() ? j.dir + ".log" : j.log;
      // Appended: a resumed run's log follows its first part.
      posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | (j.truncate_log ? O_TRUNC : O_APPEND), 0644);
      posix_spawn_file_actions_adddup2(&fa, 1, 2);
      pid_t pid;
      const int rc = posix_spawn(&pid, av[0], &fa, nullptr, av.data(), environ);
      posix_spawn_file_actions_destroy(&fa);
      if (rc != 0) throw std::runtime_error(std::string("cannot start ") + av[0] + ": " + std::strerror(rc));
      running[pid] = &j;
      j.running = true;
      if (on_change) on_change(j);
    }
    if (running.empty()) continue;  // the rest were skipped
    int status = 0;
    const pid_t pid = ::waitpid(-1, &status, 0);
    if (pid < 0) throw std::runtime_error("waitpid failed");
    auto it = running.find(pid);
    if (it == running.end()) continue;
    Job& j = *it->second;
    j.running = false;
    j.exit_status = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    if (j.exit_status != 0)
      failed.push_back(j.label + " seed " + std::to_string(j.seed) + " (log " + (j.log.empty() ? j.dir + ".log" : j.log) + ")");
    running.erase(it);
    ++done;
    ++ran;
    if (on_change) on_change(j);
    const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    // The ETA at the throughput of the jobs that ran here (skipped ones cost nothing).
    const double eta = el / static_cast<double>(ran) * static_cast<double>(todo.size() - done);
    std::fprintf(stderr, "%s%s: %zu/%zu done, %zu failed, %zu running, %.0fs elapsed, ETA %.0fs%s", ::isatty(2) ? "\r" : "",
                 what.c_str(), done, todo.size(), failed.size(), running.size(), el, eta,
                 ::isatty(2) && done < todo.size() ? "   " : "\n");
    std::fflush(stderr);
  }
  return failed;
}

std::string find_python() {
  const char* env = std::getenv("RLNAV_PYTHON");
  std::vector<std::string> cands;
  if (env && *env) cands.push_back(env);
  cands.insert(cands.end(), {"/usr/bin/python3", "python3"});
  for (const auto& c : cands) {
    // Spawned with an argument vector (never a shell string), output discarded.
    std::string exe = c, flag = "-c", code = "import matplotlib";
    char* av[] = {exe.data(), flag.data(), code.data(), nullptr};
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&fa, 2, "/dev/null", O_WRONLY, 0);
    pid_t pid;
    const int rc = posix_spawnp(&pid, av[0], &fa, nullptr, av, environ);
    posix_spawn_file_actions_destroy(&fa);
    if (rc != 0) continue;
    int st = 0;
    if (::waitpid(pid, &st, 0) == pid && WIFEXITED(st) && WEXITSTATUS(st) == 0) return c;
  }
  return "";
}

namespace {

// One algorithm of the comparison over its seeds.
struct AlgoResult {
  Variant v;
  int budget = 0, seeds = 0, converged = 0;
  Interval etc_iqm, etc_mean, steps, cpu, success;
  double path_ratio = NAN, illegal = NAN, ret = NAN;
  std::vector<double> etc;  // per seed
};

struct TrialRun {
  Trial t;
  std::vector<EpisodeRow> rows;
  RunMetrics m;
  long long demo_steps = 0;
};

std::string interval(const Interval& i, int prec) { return fmt(i.point, prec) + " [" + fmt(i.lo, prec) + ", " + fmt(i.hi, prec) + "]"; }

}  // namespace

Comparison load_comparison(const std::string& spec_file, const ReproduceOptions& o) {
  Comparison cmp;
  SweepSpec& spec = cmp.spec;
  spec = load_sweep_spec(spec_file);
  for (const Variant& v : spec.variants)
    if (v.config.empty()) throw InputError(spec_file + ": variant " + v.name + ": a comparison's variants name their configs");
  if (spec.variants.empty() || !spec.configs.empty() || !spec.grid.empty() || spec.random_samples > 0)
    throw InputError(spec_file + ": a comparison is a list of variants, each with its config (no configs, grid or random)");
  if (!o.only.empty()) {
    std::string known;
    for (const Variant& v : spec.variants) known += (known.empty() ? "" : ", ") + v.name;
    for (const auto& n : o.only) {
      bool ok = false;
      for (const Variant& v : spec.variants) ok |= v.name == n;
      if (!ok) throw InputError("--only " + n + ": unknown algorithm (" + known + ")");
    }
    std::vector<Variant> keep;
    for (const Variant& v : spec.variants)
      if (std::find(o.only.begin(), o.only.end(), v.name) != o.only.end()) keep.push_back(v);
    spec.variants = keep;
  }
  if (o.seeds > 0) {
    spec.seeds.clear();
    for (int k = 0; k < o.seeds; ++k) spec.seeds.push_back(static_cast<std::uint64_t>(k));
  }
  if (o.episodes > 0)
    for (Variant& v : spec.variants) v.overrides.push_back("train.episodes=" + std::to_string(o.episodes));
  for (const Variant& v : spec.variants) {
    try {
      cmp.cfgs.emplace(v.name, load_run_config(v.config, v.overrides));
    } catch (const InputError& e) {
      throw InputError(spec_file + ": " + v.name + ": " + e.what());
    }
  }
  return cmp;
}

void run_comparison(const Comparison& cmp, const ReproduceOptions& o) {
  SweepOptions so;
  so.out = o.out;
  so.jobs = o.jobs;
  so.backend = o.backend;
  so.rlnav_exe = o.rlnav_exe;
  const int rc = run_sweep(cmp.spec, so);
  if (o.backend == "slurm") {
    if (!wait_for_slurm(o.out, 5.0, o.stop))
      throw std::runtime_error("stopped waiting for the Slurm jobs (they go on); run the same command again to wait "
                               "for them and write the report");
  } else if (rc != 0) {
    throw std::runtime_error("some runs did not finish (listed above); run the same command again to continue them");
  }
}

int reproduce_paper(const ReproduceOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::string spec_file =
      o.spec.empty() ? std::string(RLNAV_SOURCE_DIR) + "/experiments/sweeps/paper_grid.yaml" : o.spec;
  if (find_python().empty())
    throw std::runtime_error("no python3 with matplotlib found (install Debian's python3-matplotlib, or set RLNAV_PYTHON)");
  if (find_ffmpeg().empty())
    throw InputError("ffmpeg not found (install Debian's ffmpeg, or point RLNAV_FFMPEG at one): the report's video needs it");

  const Comparison study = load_comparison(spec_file, o);
  const std::map<std::string, RunConfig>& cfgs = study.cfgs;
  // One world for the whole comparison.
  const std::string world_file = cfgs.begin()->second.world;
  for (const auto& [n, c] : cfgs) {
    if (fs::weakly_canonical(c.world) != fs::weakly_canonical(world_file))
      throw InputError(spec_file + ": the variants name different worlds (" + n + ": " + c.world + ")");
    if (c.tier != "grid") throw InputError(spec_file + ": " + n + ": the paper's comparison runs on the grid tier");
  }
  const auto world = load_world(world_file);
  const auto opt = astar(world->map, world->start, world->goal);
  if (!opt) throw NoAnswer(world_file + ": goal unreachable");

  run_comparison(study, o);
  const fs::path out = o.out;
  const SweepSpec& spec = study.spec;

  // Every trial of the sweep, grouped by algorithm in the spec's order.
  std::vector<TrialRun> runs;
  std::vector<std::string> missing;
  for (const Trial& t : read_sweep_trials(o.out)) {
    const fs::path d = out / t.dir;
    std::error_code ec;
    if (!fs::exists(d / "summary.json", ec)) {
      missing.push_back(t.dir);
      continue;
    }
    TrialRun r;
    r.t = t;
    r.rows = read_episodes((d / "episodes.csv").string());
    const auto j = nlohmann::json::parse(read_text_file(d / "summary.json"));
    r.m = compute_metrics(r.rows, j.at("reference_length_m").get<double>());
    r.demo_steps = j.value("demonstration_steps", 0LL);
    runs.push_back(std::move(r));
  }
  if (!missing.empty()) {
    std::string msg = "runs without a summary.json (unfinished):";
    for (const auto& m : missing) msg += "\n  " + m;
    throw std::runtime_error(msg + "\nrun the same command again to continue them");
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  std::vector<AlgoResult> res;
  std::uint64_t bseed = 12345;
  std::ostringstream csv;
  csv << "algorithm,panel,budget,seeds,converged,episodes_to_converge_iqm,episodes_to_converge_iqm_ci_low,"
         "episodes_to_converge_iqm_ci_high,episodes_to_converge_mean,episodes_to_converge_mean_ci_low,"
         "episodes_to_converge_mean_ci_high,steps_to_converge_mean,steps_to_converge_ci_low,steps_to_converge_ci_high,"
         "final_success_mean,final_success_ci_low,final_success_ci_high,path_ratio,illegal_action_rate,"
         "mean_return_last50,cpu_s_to_converge_mean,cpu_s_to_converge_ci_low,cpu_s_to_converge_ci_high\n";
  for (const Variant& v : spec.variants) {
    AlgoResult a;
    a.v = v;
    std::vector<double> steps, cpu, fsv, pr, ill, ret;
    for (const TrialRun& r : runs) {
      if (r.t.group != v.name) continue;
      ++a.seeds;
      a.budget = std::max(a.budget, r.m.episodes);
      a.converged += r.m.converged;
      a.etc.push_back(r.m.episodes_to_converge);
      steps.push_back(static_cast<double>(r.m.steps_to_converge + r.demo_steps));
      cpu.push_back(r.m.cpu_s_to_converge);
      fsv.push_back(r.m.final_success);
      if (std::isfinite(r.m.path_ratio)) pr.push_back(r.m.path_ratio);
      ill.push_back(r.m.illegal_action_rate);
      ret.push_back(r.m.mean_return_last);
    }
    RLNAV_CHECK(a.seeds > 0);
    a.etc_iqm = stratified_bootstrap({a.etc}, iqm, ++bseed);
    a.etc_mean = stratified_bootstrap({a.etc}, mean, ++bseed);
    a.steps = stratified_bootstrap({steps}, mean, ++bseed);
    a.cpu = stratified_bootstrap({cpu}, mean, ++bseed);
    a.success = stratified_bootstrap({fsv}, mean, ++bseed);
    a.path_ratio = pr.empty() ? NAN : mean(pr);
    a.illegal = mean(ill);
    a.ret = mean(ret);
    csv << v.name << "," << v.panel << "," << a.budget << "," << a.seeds << "," << a.converged;
    for (const Interval* i : {&a.etc_iqm, &a.etc_mean}) csv << "," << csv_num(i->point, 2) << "," << csv_num(i->lo, 2) << "," << csv_num(i->hi, 2);
    csv << "," << csv_num(a.steps.point, 1) << "," << csv_num(a.steps.lo, 1) << "," << csv_num(a.steps.hi, 1);
    csv << "," << csv_num(a.success.point, 4) << "," << csv_num(a.success.lo, 4) << "," << csv_num(a.success.hi, 4);
    csv << "," << csv_num(a.path_ratio, 4) << "," << csv_num(a.illegal, 4) << "," << csv_num(a.ret, 3);
    csv << "," << csv_num(a.cpu.point, 3) << "," << csv_num(a.cpu.lo, 3) << "," << csv_num(a.cpu.hi, 3) << "\n";
    res.push_back(std::move(a));
  }
  write_file_atomic(out / "comparison.csv", csv.str());

  // The video: one greedy episode of the best improved-DDPG run (highest final success, then
  // fastest convergence, then lowest seed), which is that run's last evaluation replayed.
  std::string video_md;
  {
    const TrialRun* best = nullptr;
    for (const TrialRun& r : runs) {
      if (r.t.group != "improved_ddpg") continue;
      if (!best || r.m.final_success > best->m.final_success ||
          (r.m.final_success == best->m.final_success && r.m.episodes_to_converge < best->m.episodes_to_converge))
        best = &r;
    }
    if (best) {
      const auto rec = greedy_episode((out / best->t.dir / "checkpoint.bin").string());
      FilmOptions fo;
      fo.mp4 = (out / "improved_ddpg_best.mp4").string();
      fo.last_png = (out / "improved_ddpg_best.png").string();  // a still for viewers that play no video
      const auto film_res = film(rec, fo);
      std::ostringstream v;
      v << "## Video\n\n[`improved_ddpg_best.mp4`](improved_ddpg_best.mp4): the greedy policy of the best improved-DDPG "
           "run (seed "
        << best->t.seed << ", final success " << fmt(best->m.final_success, 2)
        << (best->m.converged ? ", converged at episode " + std::to_string(best->m.episodes_to_converge)
                              : ", did not converge in " + std::to_string(best->m.episodes) + " episodes")
        << ") on the grid tier, " << rec.steps() << " steps, outcome `" << rec.outcome
        << "`, return " << fmt(rec.total_return(), 2) << "; " << film_res.frames << " frames at " << rec.fps
        << " fps, rendered off-screen with " << film_res.gl << " in " << fmt(film_res.seconds, 2)
        << " s. Its last frame:\n\n![last frame of the video](improved_ddpg_best.png)\n\n"
           "Blue: the robot (white nose: its heading); orange: the moving obstacle; green: the goal; magenta: the "
           "path so far. Every run's last training episode and the greedy evaluation after it are recorded in its "
           "`recordings/`; `rlnav render RUN_DIR --episode N [--eval] --out FILE.mp4` films them.\n\n";
      video_md = v.str();
    }
  }

  auto find = [&](const std::string& n) -> const AlgoResult* {
    for (const auto& a : res)
      if (a.v.name == n) return &a;
    return nullptr;
  };
  std::ostringstream md;
  md << "# The paper's comparison, regenerated\n\n"
     << "\"Mobile Robot Path Planning Based on Improved DDPG Reinforcement Learning Algorithm\": Q-learning, SARSA, "
        "DDPG and the improved DDPG (plus Dyna-Q, TD3, tuned baselines and ablations) on the grid tier of `"
     << fs::path(world_file).filename().string() << "`, " << spec.seeds.size() << " seeds each, every algorithm with "
     << "its own budget of training episodes. Written by `rlnav reproduce paper` at git revision `" << git_revision()
     << "` from the sweep `" << fs::path(spec_file).filename().string() << "` (" << o.backend << " backend); "
     << fmt(wall, 1) << " s of wall time for this command (runs finished by an earlier call of it are reused).\n\n";
  md << "## Results\n\nEpisodes, environment steps and CPU seconds until convergence; a seed that never converged "
        "counts as its whole budget (see `converged`). Intervals: 95% stratified bootstrap over seeds (2000 resamples).\n";
  std::vector<std::string> panels;
  for (const auto& a : res)
    if (std::find(panels.begin(), panels.end(), a.v.panel) == panels.end()) panels.push_back(a.v.panel);
  for (const auto& p : panels) {
    md << "\n### " << (p.empty() ? "algorithms" : p) << "\n\n"
       << "| algorithm | budget | converged | episodes to converge, IQM | mean | env steps to converge | CPU s to "
          "converge | final success | path ratio |\n|---|---|---|---|---|---|---|---|---|\n";
    for (const auto& a : res) {
      if (a.v.panel != p) continue;
      md << "| " << a.v.name << " | " << a.budget << " | " << a.converged << "/" << a.seeds << " | "
         << interval(a.etc_iqm, 0) << " | " << interval(a.etc_mean, 1) << " | " << interval(a.steps, 0) << " | "
         << interval(a.cpu, 2) << " | " << interval(a.success, 2) << " | " << fmt(a.path_ratio, 3) << " |\n";
    }
  }
  md << "\n![learning curves](curves.png)\n\n"
     << "`curves.png`: one row per table above; greedy success (last 10 evaluations) and training return (last 10 "
        "episodes) against training episodes (log scale: the budgets differ 100-fold) and greedy success against wall "
        "time. Lines: interquartile mean over seeds; bands: 95% stratified-bootstrap intervals. `summary.md` has the "
        "sweep's own summary (means and IQMs of every metric, probability of improvement on final success).\n\n";
  md << video_md;
  md << "## What the numbers say\n\n";
  const AlgoResult* imp = find("improved_ddpg");
  if (imp) {
    md << "- Improved DDPG: final success " << fmt(imp->success.point, 2) << " (target >= 0.95: "
       << (imp->success.point >= 0.95 ? "met" : "NOT met") << "), path ratio " << fmt(imp->path_ratio, 3)
       << " (target <= 1.10: " << (imp->path_ratio <= 1.10 ? "met" : "NOT met") << "), converged on " << imp->converged
       << " of " << imp->seeds << " seeds.\n";
    // Lower is better for all three measures: compare IQM/mean intervals, and P(improved needs fewer episodes).
    auto versus = [&](const AlgoResult& b) {
      std::ostringstream w;
      w << "- Against `" << b.v.name << "` (" << b.v.what << "): ";
      if (b.converged == 0) {
        w << "it never converged in " << b.budget << " episodes (" << fmt(b.budget / 200.0, b.budget % 200 ? 2 : 0)
          << "x the paper's 200) on any of " << b.seeds << " seeds";
        if (imp->converged == imp->seeds) w << ", while the improved DDPG converged on every seed";
        w << ".\n";
        return w.str();
      }
      const auto cmp = [](const Interval& x, const Interval& y) {
        return x.hi < y.lo ? "fewer" : y.hi < x.lo ? "more" : "about as many";
      };
      std::vector<double> na, nb;
      for (double e : imp->etc) na.push_back(-e);
      for (double e : b.etc) nb.push_back(-e);
      const Interval poi = probability_of_improvement({na}, {nb}, 777);
      w << b.converged << "/" << b.seeds << " seeds converged; the improved DDPG needs " << cmp(imp->etc_iqm, b.etc_iqm)
        << " episodes (IQM " << fmt(imp->etc_iqm.point, 0) << " vs " << fmt(b.etc_iqm.point, 0) << "), "
        << cmp(imp->steps, b.steps) << " environment steps (" << fmt(imp->steps.point, 0) << " vs "
        << fmt(b.steps.point, 0) << ") and " << cmp(imp->cpu, b.cpu) << " CPU seconds (" << fmt(imp->cpu.point, 2)
        << " vs " << fmt(b.cpu.point, 2) << "); P(an improved-DDPG seed converges in fewer episodes) = "
        << interval(poi, 2) << ".\n";
      return w.str();
    };
    for (const auto& a : res)
      if (a.v.name != "improved_ddpg") md << versus(a);
    // The paper's claim: the improved DDPG converges fastest of its comparison (Q-learning, SARSA, DDPG).
    bool all = true, clear = true;
    for (const char* n : {"q_learning", "sarsa", "ddpg"}) {
      const AlgoResult* b = find(n);
      if (!b) {
        all = false;
        continue;
      }
      if (!(imp->etc_iqm.hi < b->etc_iqm.lo)) clear = false;
    }
    if (all)
      md << "- The paper's claim (the improved DDPG converges fastest, against Q-learning, SARSA and DDPG with the paper's "
            "parameters) "
         << (clear ? "holds: its interval of episodes to converge lies below every other one."
                   : "is not established: an interval overlaps the improved DDPG's.")
         << "\n";
  }
  md << "\n## Definitions\n\n"
     << "- A run trains for its budget of episodes (`train.episodes`); after each training episode the greedy policy "
        "(no exploration, with the a priori filter when the agent uses it) runs one evaluation episode.\n"
     << "- `episodes to converge`: the first training episode E such that the greedy evaluations after episodes E..E+"
     << kConvergeRun - 1 << " all reach the goal; the budget when that never happens.\n"
     << "- `env steps to converge`: environment steps the learner experienced until E: its demonstrations plus its "
        "training episodes 1..E (the greedy evaluations, the same protocol for every algorithm, are not counted).\n"
     << "- `CPU s to converge`: process CPU seconds of the run until episode E (the whole run when it never converged).\n"
     << "- `final success`: greedy success rate over the last " << kFinalWindow << " episodes.\n"
     << "- `path ratio`: mean greedy path length of the successful evaluations in the last " << kFinalWindow
     << " episodes over the A* optimum of the static map (" << fmt(opt->length, 4)
     << " cells), averaged over the seeds that had a success (`nan` when none did).\n"
     << "- Against another algorithm, `fewer` and `more` mean that the two 95% intervals (of the IQM for episodes, of "
        "the mean for steps and CPU seconds) do not overlap, `about as many` that they do.\n"
     << "- IQM: the interquartile mean (the mean of the middle half of the seeds; Agarwal et al. 2021).\n\n";
  md << "## The world\n\n`" << world_file << "`: " << world->map.width << "x" << world->map.height
     << " cells of " << world->map.resolution << " m, start (" << world->start.x << ", " << world->start.y
     << "), goal (" << world->goal.x << ", " << world->goal.y << "), max_steps " << world->max_steps << ", "
     << world->dynamic_obstacles.size() << " dynamic obstacle(s)";
  for (const auto& d : world->dynamic_obstacles) {
    md << " (speed " << d.speed_ratio << " of the robot's, waypoints";
    for (auto c : d.waypoints) md << " (" << c.x << ", " << c.y << ")";
    md << (d.loop ? ", looping)" : ")");
  }
  md << ".\n\n```\n";
  for (int y = world->map.height - 1; y >= 0; --y) {
    for (int x = 0; x < world->map.width; ++x) {
      const CellXY c{x, y};
      char ch = world->map.free(c) ? '.' : '#';
      for (auto p : opt->cells)
        if (p == c) ch = '*';
      if (c == world->start) ch = 'S';
      if (c == world->goal) ch = 'G';
      md << ch;
    }
    md << "\n";
  }
  md << "```\n(`*`: the A* optimum.)\n\n## Configs\n\n";
  std::set<std::string> shown;
  for (const auto& a : res) {
    md << "- `" << a.v.name << "`: `" << fs::path(a.v.config).filename().string() << "`";
    for (const auto& ov : a.v.overrides) md << " `--set " << ov << "`";
    md << (a.v.what.empty() ? "" : " (" + a.v.what + ")") << "\n";
  }
  for (const auto& a : res) {
    if (!shown.insert(a.v.config).second) continue;
    md << "\n### " << fs::path(a.v.config).filename().string() << "\n\n```yaml\n" << read_text_file(a.v.config) << "```\n";
  }
  md << "\nEach run's folder `trials/<algorithm>/seed<N>/` holds its `config.resolved.yaml`, `episodes.csv`, "
        "`summary.json`, `checkpoint.bin` and `recordings/`; `comparison.csv` holds the tables above, `trials.csv`, "
        "`summary.csv` and `curves.csv` the sweep's summaries.\n";
  write_file_atomic(out / "report.md", md.str());
  std::printf("report: %s\n", (out / "report.md").string().c_str());
  return 0;
}

}  // namespace rlnav::exp
