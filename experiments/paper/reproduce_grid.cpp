#include "experiments/paper/reproduce.hpp"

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
#include "experiments/run/config.hpp"
#include "experiments/media/film.hpp"
#include "experiments/run/metrics.hpp"
#include "experiments/run/run.hpp"
#include "experiments/study/jobs.hpp"
#include "experiments/study/manifest.hpp"
#include "experiments/run/stats.hpp"
#include "experiments/study/sweep.hpp"
#include "sim/plan/astar.hpp"
#include "sim/render/video.hpp"
#include "sim/world/world.hpp"

namespace rlnav::exp {

namespace fs = std::filesystem;

namespace {

std::string fmt(double v, int prec = 3) { return md_fixed(v, prec); }
std::string csv_num(double v, int prec) { return csv_fixed(v, prec); }

}  // namespace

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

int reproduce_paper(const ReproduceOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::string spec_file =
      o.spec.empty() ? data_file("experiments/sweeps/paper_grid.yaml") : o.spec;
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
    if (c.tier != Tier::Grid) throw InputError(spec_file + ": " + n + ": the paper's comparison runs on the grid tier");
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
    const RunDir d(out / t.dir);
    if (d.state() != RunDir::State::Finished) {
      missing.push_back(t.dir);
      continue;
    }
    FinishedRun f = d.read();
    TrialRun r;
    r.t = t;
    r.rows = std::move(f.rows);
    r.m = f.metrics;
    r.demo_steps = f.summary.value("demonstration_steps", 0LL);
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
      const auto rec = greedy_episode(RunDir(out / best->t.dir).checkpoint().string());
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
  // In the order of the variants' first panels; a panel that is only some variant's second comes after.
  for (std::size_t k : {0u, 1u})
    for (const auto& a : res) {
      const auto ps = split_panels(a.v.panel);
      for (std::size_t i = k == 0 ? 0 : 1; i < (k == 0 ? 1 : ps.size()); ++i)
        if (std::find(panels.begin(), panels.end(), ps[i]) == panels.end()) panels.push_back(ps[i]);
    }
  for (const auto& p : panels) {
    md << "\n### " << (p.empty() ? "algorithms" : p) << "\n\n"
       << "| algorithm | budget | converged | episodes to converge, IQM | mean | env steps to converge | CPU s to "
          "converge | final success | path ratio |\n|---|---|---|---|---|---|---|---|---|\n";
    for (const auto& a : res) {
      const auto ps = split_panels(a.v.panel);
      if (std::find(ps.begin(), ps.end(), p) == ps.end()) continue;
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
