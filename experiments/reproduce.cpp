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
#include "core/fs.hpp"
#include "experiments/config.hpp"
#include "experiments/film.hpp"
#include "experiments/metrics.hpp"
#include "experiments/run.hpp"
#include "experiments/stats.hpp"
#include "sim/plan/astar.hpp"
#include "sim/render/video.hpp"
#include "sim/world/world.hpp"

extern char** environ;

namespace rlnav::exp {

namespace fs = std::filesystem;

namespace {

// The comparison. Ablations turn one improved-DDPG component off at a time.
std::vector<Algorithm> paper_algorithms() {
  const std::string imp = "grid_improved_ddpg.yaml";
  return {
      {"q_learning", "grid_q_learning.yaml", {}, "tabular Q-learning, the paper's parameters"},
      {"sarsa", "grid_sarsa.yaml", {}, "tabular SARSA, the paper's parameters"},
      {"dyna_q", "grid_dyna_q.yaml", {}, "tabular Dyna-Q, n = 25 planning steps"},
      {"ddpg", "grid_ddpg.yaml", {}, "plain DDPG"},
      {"td3", "grid_td3.yaml", {}, "TD3, no a priori knowledge"},
      {"improved_ddpg", imp, {}, "DDPG + prioritized replay + OU noise + adaptive epsilon + a priori knowledge"},
      {"improved_ddpg_no_per", imp, {"agent.replay.kind=uniform"}, "improved DDPG with uniform replay"},
      {"improved_ddpg_no_ou", imp, {"agent.noise={kind: gaussian, sigma: 0.3}"}, "improved DDPG with Gaussian noise"},
      {"improved_ddpg_no_adaptive_eps", imp, {"agent.epsilon={schedule: fixed, value: 0.0}"},
       "improved DDPG without epsilon-greedy (noise only)"},
      {"improved_ddpg_no_filter", imp, {"prior.filter_illegal=false"}, "improved DDPG without illegal-action filtering"},
      {"improved_ddpg_no_shaping", imp, {"reward.shaping=false"}, "improved DDPG without reward shaping"},
      {"improved_ddpg_no_demos", imp, {"prior.demonstrations=0"}, "improved DDPG without planner demonstrations"},
  };
}

struct RunData {
  std::vector<EpisodeRow> rows;
  RunMetrics m;
};

}  // namespace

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
  if (head != episode_columns()) throw std::runtime_error(file + ": unexpected columns");
  std::map<std::string, std::size_t> col;
  for (std::size_t i = 0; i < head.size(); ++i) col[head[i]] = i;
  std::vector<EpisodeRow> rows;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, ',')) f.push_back(c);
    while (f.size() < head.size()) f.emplace_back();
    auto num = [&](const char* k) { return f[col.at(k)].empty() ? 0.0 : std::stod(f[col.at(k)]); };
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

namespace {

std::string fmt(double v, int prec = 3) {
  if (!std::isfinite(v)) return "nan";
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", prec, v);
  return b;
}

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

std::vector<Job> training_jobs(const std::vector<Algorithm>& algos, const ReproduceOptions& o, const std::string& configs) {
  const std::string& exe = o.rlnav_exe;
  if (exe.empty() || !fs::exists(exe)) throw std::runtime_error("the rlnav executable to run was not found: '" + exe + "'");
  std::vector<Job> jobs;
  for (const auto& a : algos)
    for (int s = 0; s < o.seeds; ++s) {
      Job j;
      j.label = a.name;
      j.seed = s;
      j.dir = (fs::path(o.out) / "runs" / a.name / ("seed" + std::to_string(s))).string();
      fs::create_directories(fs::path(j.dir).parent_path());
      std::vector<std::string> sets = a.overrides;
      if (o.episodes > 0) sets.push_back("train.episodes=" + std::to_string(o.episodes));
      const fs::path d = j.dir;
      std::error_code ec;
      if (fs::exists(d / "checkpoint.bin", ec)) {
        // Started before: it must be this study's run, or resuming would mix two studies.
        std::vector<std::string> with_seed = sets;
        with_seed.push_back("seed=" + std::to_string(s));
        const std::string want = canonical_yaml(load_run_config(configs + "/" + a.config, with_seed));
        const std::string have = canonical_yaml(load_run_config((d / "config.resolved.yaml").string()));
        const auto diff = config_diff(have, want);
        std::string list;
        for (const auto& k : diff)
          if (!is_operational_key(k.substr(0, k.find(':')))) list += "\n  " + k;
        if (!list.empty())
          throw InputError(j.dir + ": holds a run started with another config (run -> now):" + list +
                           "\nrerun with the same arguments, or choose another --out (results are never deleted)");
        j.skip = fs::exists(d / "summary.json", ec);
        j.argv = {exe, "run", "--resume", j.dir, "--quiet"};
      } else {
        move_aside_unstarted(j.dir);
        j.argv = {exe, "run", configs + "/" + a.config, "--seed", std::to_string(s), "--out", j.dir, "--quiet"};
        for (const auto& ov : sets) j.argv.insert(j.argv.end(), {"--set", ov});
      }
      jobs.push_back(std::move(j));
    }
  return jobs;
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

int reproduce_paper(const ReproduceOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::string configs = o.configs_dir.empty() ? std::string(RLNAV_SOURCE_DIR) + "/experiments/paper" : o.configs_dir;
  const std::string plot_script = std::string(RLNAV_SOURCE_DIR) + "/tools/plot_curves.py";
  const std::string python = find_python();
  if (python.empty())
    throw std::runtime_error("no python3 with matplotlib found (install Debian's python3-matplotlib, or set RLNAV_PYTHON)");
  if (!fs::exists(plot_script)) throw std::runtime_error(plot_script + ": plot script missing");
  if (find_ffmpeg().empty())
    throw InputError("ffmpeg not found (install Debian's ffmpeg, or point RLNAV_FFMPEG at one): the report's video needs it");

  std::vector<Algorithm> algos;
  for (const auto& a : paper_algorithms())
    if (o.only.empty() || std::find(o.only.begin(), o.only.end(), a.name) != o.only.end()) algos.push_back(a);
  for (const auto& n : o.only) {
    bool known = false;
    for (const auto& a : paper_algorithms()) known |= a.name == n;
    if (!known) throw InputError("--only " + n + ": unknown algorithm");
  }
  // Validate every config (with its overrides) before starting anything.
  std::map<std::string, RunConfig> cfgs;
  for (const auto& a : algos) {
    std::vector<std::string> ov = a.overrides;
    if (o.episodes > 0) ov.push_back("train.episodes=" + std::to_string(o.episodes));
    cfgs.emplace(a.name, load_run_config(configs + "/" + a.config, ov));
  }
  const std::string world_file = cfgs.begin()->second.world;
  for (const auto& [n, c] : cfgs)
    if (fs::weakly_canonical(c.world) != fs::weakly_canonical(world_file))
      throw InputError(configs + ": the configs name different worlds (" + n + ")");
  const auto world = load_world(world_file);
  const auto opt = astar(world->map, world->start, world->goal);
  if (!opt) throw NoAnswer(world_file + ": goal unreachable");

  const fs::path out = o.out;
  std::error_code ec;
  if (fs::exists(out) && !fs::is_empty(out, ec) && !fs::exists(out / ".rlnav-reproduce"))
    throw InputError(o.out + ": exists and is not a reproduce folder; choose another --out");
  fs::create_directories(out / "runs", ec);
  if (ec) throw InputError(o.out + ": cannot create (" + ec.message() + ")");
  write_file_atomic(out / ".rlnav-reproduce", "written by rlnav reproduce paper\n");

  std::vector<Job> jobs = training_jobs(algos, o, configs);
  const int par = o.jobs > 0 ? o.jobs : std::max(1, static_cast<int>(::sysconf(_SC_NPROCESSORS_ONLN)));
  std::fprintf(stderr, "reproduce: %zu algorithms x %d seeds = %zu runs, %d at a time, into %s\n", algos.size(), o.seeds,
               jobs.size(), par, o.out.c_str());
  const auto failed = run_jobs(jobs, par);
  if (!failed.empty()) {
    std::string msg = "runs failed:";
    for (const auto& f : failed) msg += "\n  " + f;
    throw std::runtime_error(msg);
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  // Aggregate.
  struct Agg {
    std::vector<RunData> runs;
  };
  std::map<std::string, Agg> agg;
  for (const auto& j : jobs) {
    RunData d;
    d.rows = read_episodes(j.dir + "/episodes.csv");
    d.m = compute_metrics(d.rows, opt->length * world->map.resolution);
    agg[j.label].runs.push_back(std::move(d));
  }
  std::ostringstream csv, curves;
  csv << "algorithm,seeds,final_success,final_success_ci_low,final_success_ci_high,episodes_to_converge,"
         "episodes_to_converge_ci_low,episodes_to_converge_ci_high,converged_seeds,path_ratio,cpu_s_to_converge,"
         "illegal_action_rate,mean_return_last50,cpu_s_total\n";
  curves << "algorithm,episode,return_mean,return_ci_low,return_ci_high,eval_success_mean,eval_success_ci_low,"
            "eval_success_ci_high\n";
  struct Line {
    std::string name;
    double fs, fs_lo, fs_hi, etc, lo, hi, pr, cpu, ill, ret, cpu_total;
    int conv, seeds;
  };
  std::vector<Line> lines;
  std::uint64_t bseed = 12345;
  for (const auto& a : algos) {
    const auto& runs = agg[a.name].runs;
    std::vector<double> fsv, etc, pr, cpu, ill, ret, cput;
    int conv = 0;
    for (const auto& r : runs) {
      fsv.push_back(r.m.final_success);
      etc.push_back(r.m.episodes_to_converge);
      if (std::isfinite(r.m.path_ratio)) pr.push_back(r.m.path_ratio);
      cpu.push_back(r.m.cpu_s_to_converge);
      ill.push_back(r.m.illegal_action_rate);
      ret.push_back(r.m.mean_return_last);
      cput.push_back(r.rows.back().cpu_time_s);
      conv += r.m.converged;
    }
    const auto [flo, fhi] = bootstrap_ci(fsv, ++bseed);
    const auto [lo, hi] = bootstrap_ci(etc, ++bseed);
    Line l{a.name, mean(fsv), flo, fhi, mean(etc), lo, hi, mean(pr), mean(cpu), mean(ill), mean(ret), mean(cput),
           conv, static_cast<int>(runs.size())};
    lines.push_back(l);
    csv << a.name << "," << l.seeds << "," << fmt(l.fs, 4) << "," << fmt(flo, 4) << "," << fmt(fhi, 4) << ","
        << fmt(l.etc, 2) << "," << fmt(lo, 2) << "," << fmt(hi, 2) << "," << conv << "," << fmt(l.pr, 4) << ","
        << fmt(l.cpu, 4) << "," << fmt(l.ill, 4) << "," << fmt(l.ret, 3) << "," << fmt(l.cpu_total, 3) << "\n";
    const std::size_t n_ep = runs.front().rows.size();
    for (std::size_t e = 0; e < n_ep; ++e) {
      std::vector<double> rv, sv;
      for (const auto& r : runs) {
        rv.push_back(r.rows[e].ret);
        sv.push_back(r.rows[e].eval_success ? 1.0 : 0.0);
      }
      const auto [rl, rh] = bootstrap_ci(rv, ++bseed, 1000);
      const auto [sl, sh] = bootstrap_ci(sv, ++bseed, 1000);
      curves << a.name << "," << e + 1 << "," << fmt(mean(rv), 4) << "," << fmt(rl, 4) << "," << fmt(rh, 4) << ","
             << fmt(mean(sv), 4) << "," << fmt(sl, 4) << "," << fmt(sh, 4) << "\n";
    }
  }
  write_file_atomic(out / "summary.csv", csv.str());
  write_file_atomic(out / "curves.csv", curves.str());

  const std::string png = (out / "learning_curves.png").string();
  {
    // Spawned with an argument vector: no path ever passes through a shell.
    std::vector<Job> p(1);
    p[0].label = "plot";
    p[0].dir = (out / "plot").string();
    p[0].truncate_log = true;
    p[0].argv = {python, plot_script, (out / "curves.csv").string(), png};
    if (!run_jobs(p, 1, "plot").empty()) throw std::runtime_error("plotting failed (log " + p[0].dir + ".log)");
  }

  // The video: one greedy episode of the best improved-DDPG run (highest final success, then
  // fastest convergence, then lowest seed), which is that run's last evaluation replayed.
  std::string video_md;
  {
    const Job* best = nullptr;
    const RunData* best_d = nullptr;
    std::map<std::string, std::size_t> seen;
    for (const auto& j : jobs) {
      const RunData& d = agg[j.label].runs[seen[j.label]++];
      if (j.label != "improved_ddpg") continue;
      if (!best || d.m.final_success > best_d->m.final_success ||
          (d.m.final_success == best_d->m.final_success && d.m.episodes_to_converge < best_d->m.episodes_to_converge)) {
        best = &j;
        best_d = &d;
      }
    }
    if (best) {
      const auto rec = greedy_episode(best->dir + "/checkpoint.bin");
      FilmOptions fo;
      fo.mp4 = (out / "improved_ddpg_best.mp4").string();
      fo.last_png = (out / "improved_ddpg_best.png").string();  // a still for viewers that play no video
      const auto film_res = film(rec, fo);
      std::ostringstream v;
      v << "## Video\n\n[`improved_ddpg_best.mp4`](improved_ddpg_best.mp4): the greedy policy of the best improved-DDPG "
           "run (seed "
        << best->seed << ", final success " << fmt(best_d->m.final_success, 2) << ", converged at episode "
        << best_d->m.episodes_to_converge << ") on the grid tier, " << rec.steps() << " steps, outcome `" << rec.outcome
        << "`, return " << fmt(rec.total_return(), 2) << "; " << film_res.frames << " frames at " << rec.fps
        << " fps, rendered off-screen with " << film_res.gl << " in " << fmt(film_res.seconds, 2)
        << " s. Its last frame:\n\n![last frame of the video](improved_ddpg_best.png)\n\n"
           "Blue: the robot (white nose: its heading); orange: the moving obstacle; green: the goal; magenta: the "
           "path so far. Every run's last training episode and the greedy evaluation after it are recorded in its "
           "`recordings/`; `rlnav render RUN_DIR --episode N [--eval] --out FILE.mp4` films them.\n\n";
      video_md = v.str();
    }
  }

  // report.md
  auto find = [&](const std::string& n) -> const Line* {
    for (const auto& l : lines)
      if (l.name == n) return &l;
    return nullptr;
  };
  std::ostringstream md;
  md << "# The paper's comparison, regenerated\n\n"
     << "\"Mobile Robot Path Planning Based on Improved DDPG Reinforcement Learning Algorithm\": Q-learning, SARSA, "
        "DDPG and the improved DDPG (plus Dyna-Q, TD3 and ablations) on the grid tier of `"
     << fs::path(world_file).filename().string() << "`, " << o.seeds << " seeds each (seeds 0.." << o.seeds - 1
     << "). Written by `rlnav reproduce paper` at git revision `" << git_revision() << "`; the whole command took "
     << fmt(wall, 1) << " s of wall time with " << par << " parallel runs.\n\n";
  md << "## Results\n\n| algorithm | seeds | final_success [95% CI] | episodes_to_converge [95% CI] | converged | "
        "path_ratio | cpu_s_to_converge | illegal_action_rate | mean return (last 50) |\n"
        "|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& l : lines)
    md << "| " << l.name << " | " << l.seeds << " | " << fmt(l.fs, 2) << " [" << fmt(l.fs_lo, 2) << ", "
       << fmt(l.fs_hi, 2) << "] | " << fmt(l.etc, 1) << " [" << fmt(l.lo, 1) << ", " << fmt(l.hi, 1) << "] | "
       << l.conv << "/" << l.seeds << " | " << fmt(l.pr, 3) << " | " << fmt(l.cpu, 2) << " | " << fmt(l.ill, 3)
       << " | " << fmt(l.ret, 2) << " |\n";
  md << "\n![learning curves](learning_curves.png)\n\n"
     << "Left: mean training return per episode (the paper's Figure 4); right: greedy success after each episode. "
        "Bands: 95% bootstrap intervals across seeds.\n\n";
  md << video_md;
  md << "## What the numbers say\n\n";
  const Line* imp = find("improved_ddpg");
  const Line* dd = find("ddpg");
  if (imp && dd) {
    const bool faster = imp->hi < dd->lo;
    md << "- Improved DDPG: final success " << fmt(imp->fs, 2) << " (target >= 0.95: "
       << (imp->fs >= 0.95 ? "met" : "NOT met") << "), path ratio " << fmt(imp->pr, 3) << " (target <= 1.10: "
       << (imp->pr <= 1.10 ? "met" : "NOT met") << ").\n"
       << "- Improved DDPG converges in " << fmt(imp->etc, 1) << " episodes [" << fmt(imp->lo, 1) << ", "
       << fmt(imp->hi, 1) << "], plain DDPG in " << fmt(dd->etc, 1) << " [" << fmt(dd->lo, 1) << ", " << fmt(dd->hi, 1)
       << "]: " << (faster ? "faster, with confidence intervals that do not overlap." : "the intervals overlap: no clear difference.")
       << "\n";
    // The paper's claim: the improved DDPG converges fastest of its comparison (Q-learning, SARSA, DDPG).
    auto verdict = [&](const std::vector<std::string>& others) {
      std::string best = "improved_ddpg";
      bool clear = true;
      for (const auto& n : others)
        if (const Line* l = find(n)) {
          if (l->etc < find(best)->etc) best = n;
          if (!(imp->hi < l->lo)) clear = false;
        }
      if (best != "improved_ddpg") return "does NOT hold: `" + best + "` converges faster on average.";
      return std::string(clear ? "holds: the improved DDPG's interval lies below every other one."
                               : "is not established: the improved DDPG has the lowest mean, but its interval overlaps another's.");
    };
    md << "- The paper's claim (the improved DDPG converges fastest, against Q-learning, SARSA and DDPG) "
       << verdict({"q_learning", "sarsa", "ddpg"}) << "\n";
    std::vector<std::string> rest;
    for (const auto& l : lines)
      if (l.name != "improved_ddpg") rest.push_back(l.name);
    md << "- Against everything run here (Dyna-Q, TD3 and the ablations too), the claim " << verdict(rest) << "\n";
  }
  for (const char* t : {"q_learning", "sarsa", "dyna_q"})
    if (const Line* l = find(t))
      md << "- `" << t << "`: final success " << fmt(l->fs, 2) << ", converged on " << l->conv << " of " << l->seeds
         << " seeds within the budget.\n";
  md << "\n## Definitions\n\n"
     << "- A run trains for `train.episodes` episodes; after each training episode the greedy policy (no exploration, "
        "with the a priori filter when the agent uses it) runs one evaluation episode.\n"
     << "- `episodes_to_converge`: the first training episode E such that the greedy evaluations after episodes E..E+"
     << kConvergeRun - 1 << " all reach the goal. A run that never converges counts as the whole budget and is "
        "reported in `converged`. The interval is a 95% percentile bootstrap of the mean across seeds.\n"
     << "- `final_success`: greedy success rate over the last " << kFinalWindow << " episodes, averaged over seeds.\n"
     << "- `path_ratio`: mean greedy path length (cells) of the successful evaluations in the last " << kFinalWindow
     << " episodes divided by the A* optimum of the static map (" << fmt(opt->length, 4)
     << " cells), averaged over seeds that had a success (nan when none did).\n"
     << "- `cpu_s_to_converge`: process CPU seconds of the run until episode E (the whole run when it never converged).\n"
     << "- `illegal_action_rate`: training steps whose proposed action the static map says is illegal (into a wall, "
        "off the map or cutting a corner), over all training steps, whether or not the filter replaced it.\n\n";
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
  for (const auto& a : algos) {
    if (!a.overrides.empty()) {
      md << "- `" << a.name << "`: `" << a.config << "` with";
      for (const auto& ov : a.overrides) md << " `--set " << ov << "`";
      md << " (" << a.what << ")\n";
    } else {
      md << "- `" << a.name << "`: `" << a.config << "` (" << a.what << ")\n";
    }
  }
  if (o.episodes > 0) md << "\nEvery config ran with `--set train.episodes=" << o.episodes << "`.\n";
  for (const auto& a : algos) {
    if (!shown.insert(a.config).second) continue;
    md << "\n### " << a.config << "\n\n```yaml\n" << read_text_file(configs + "/" + a.config) << "```\n";
  }
  md << "\nEach run's folder `runs/<algorithm>/seed<N>/` holds its `config.resolved.yaml`, `episodes.csv`, "
        "`summary.json`, `checkpoint.bin` and `recordings/`. `summary.csv` and `curves.csv` hold the numbers above.\n";
  write_file_atomic(out / "report.md", md.str());
  std::printf("report: %s\n", (out / "report.md").string().c_str());
  return 0;
}

}  // namespace rlnav::exp
