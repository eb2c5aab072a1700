// `rlnav reproduce physics` (docs/results/physics.md).
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/error.hpp"
#include "core/text.hpp"
#include "core/fs.hpp"
#include "experiments/run/results.hpp"
#include "experiments/run/config.hpp"
#include "experiments/media/film.hpp"
#include "experiments/paper/reproduce.hpp"
#include "experiments/run/run.hpp"
#include "experiments/run/stats.hpp"
#include "experiments/run/report_json.hpp"
#include "experiments/study/jobs.hpp"
#include "experiments/study/manifest.hpp"
#include "experiments/study/sweep.hpp"
#include "sim/render/video.hpp"

namespace rlnav::exp {

namespace fs = std::filesystem;

namespace {

std::string fmt(double v, int prec = 2) { return md_fixed(v, prec); }
std::string csv_num(double v, int prec) { return csv_fixed(v, prec); }

double jnum(const nlohmann::json& j, const char* k) { return j.contains(k) && j[k].is_number() ? j[k].get<double>() : NAN; }

}  // namespace

namespace {
// An evaluation of an earlier, interrupted reproduce that finished: its whole JSON is there.
bool finished_eval(const std::string& file, int episodes) {
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) return false;
  try {
    return parse_json_input(read_text_file(file), file, "an evaluation").value("episodes", -1) == episodes;
  } catch (const std::exception&) {
    return false;
  }
}
}  // namespace

int reproduce_physics(const ReproduceOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::string python = find_python();
  const std::string plot = data_file("tools/plot_physics.py");
  if (python.empty())
    throw std::runtime_error("no python3 with matplotlib found (install Debian's python3-matplotlib, or set RLNAV_PYTHON)");
  if (find_ffmpeg().empty())
    throw InputError("ffmpeg not found (install Debian's ffmpeg, or point RLNAV_FFMPEG at one): the report's video needs it");
  const std::string spec_file =
      o.spec.empty() ? data_file("experiments/sweeps/paper_physics.yaml") : o.spec;
  const Comparison cmp = load_comparison(spec_file, o);
  const SweepSpec& spec = cmp.spec;
  const std::map<std::string, RunConfig>& cfgs = cmp.cfgs;
  std::vector<Algorithm> algos;
  for (const Variant& v : spec.variants) algos.push_back({v.name, v.config, v.overrides, v.what});
  const fs::path out = o.out;
  const int par = o.jobs > 0 ? o.jobs : std::max(1, static_cast<int>(::sysconf(_SC_NPROCESSORS_ONLN)));
  run_comparison(cmp, o);
  std::vector<Job> runs;
  for (const Trial& t : read_sweep_trials(o.out)) {
    Job j;
    j.label = t.group;
    j.seed = t.seed;
    j.dir = (out / t.dir).string();
    if (RunDir(j.dir).state() != RunDir::State::Finished)
      throw std::runtime_error(j.dir + ": unfinished (no summary.json); run the same command again to continue it");
    runs.push_back(std::move(j));
  }
  const double train_wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // Each final checkpoint on 100 episodes of the world's start and goal, and 100 random pairs.
  const int n_eval = o.eval_episodes > 0 ? o.eval_episodes : 100;
  std::vector<Job> evals;
  for (const auto& r : runs)
    for (const char* kind : {"paper", "random"}) {
      Job j;
      j.label = r.label + " eval " + kind;
      j.seed = r.seed;
      j.dir = r.dir;
      j.log = r.dir + "/eval_" + kind + ".log";
      const std::string result = r.dir + "/eval_" + kind + ".json", ckpt = RunDir(r.dir).checkpoint().string();
      const bool pairs = std::string(kind) == "random";
      // In a child of this process: the checkpoint evaluated as `rlnav eval` does, its report
      // (the eval JSON's keys) written atomically where the table below reads it.
      j.body = [ckpt, result, pairs, n_eval](const volatile std::sig_atomic_t* stop) {
        const auto start = std::chrono::steady_clock::now();
        LoadedRun lr = load_checkpoint(ckpt, {}, pairs);
        EpisodeControl ctl;
        ctl.stop = stop;
        const EvalSummary s = evaluate(*lr.env, *lr.learner, n_eval, 0, lr.cfg, {}, 0, &ctl);
        if (s.interrupted) return 128 + static_cast<int>(*stop);
        const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        write_file_atomic(result, eval_report(ckpt, lr.cfg, pairs, 0, s, secs).dump() + "\n");
        return 0;
      };
      j.truncate_log = true;
      j.skip = finished_eval(result, n_eval);
      evals.push_back(std::move(j));
    }
  const auto failed = run_jobs(evals, par);
  if (!failed.empty()) {
    std::string msg = "evaluations failed:";
    for (const auto& f : failed) msg += "\n  " + f;
    throw std::runtime_error(msg);
  }

  struct Line {
    std::string name;
    int seeds = 0, converged = 0;
    std::vector<double> fs, etc, paper, paper_spl, paper_wall, paper_obst, random, random_spl, wall_s, sps;
  };
  std::vector<Line> lines;
  std::ostringstream curves;
  curves << "algorithm,episode,wall_time_s_mean,return_mean,return_ci_low,return_ci_high,eval_success_mean,"
            "eval_success_ci_low,eval_success_ci_high\n";
  std::uint64_t bseed = 777;
  const Job* best = nullptr;
  double best_key = -1;
  for (const auto& a : algos) {
    Line l;
    l.name = a.name;
    std::vector<std::vector<EpisodeRow>> per_seed;
    for (const auto& r : runs) {
      if (r.label != a.name) continue;
      FinishedRun f = RunDir(r.dir).read();
      auto rows = std::move(f.rows);
      const nlohmann::json& sum = f.summary;
      const RunMetrics& m = f.metrics;
      const auto ep = parse_json_input(read_text_file(r.dir + "/eval_paper.json"), r.dir + "/eval_paper.json", "an evaluation"),
                 er = parse_json_input(read_text_file(r.dir + "/eval_random.json"), r.dir + "/eval_random.json", "an evaluation");
      ++l.seeds;
      l.converged += m.converged;
      l.fs.push_back(m.final_success);
      l.etc.push_back(m.episodes_to_converge);
      l.paper.push_back(jnum(ep, "success_rate"));
      l.paper_spl.push_back(jnum(ep, "spl"));
      l.paper_wall.push_back(jnum(ep, "wall_rate"));
      l.paper_obst.push_back(jnum(ep, "obstacle_rate"));
      l.random.push_back(jnum(er, "success_rate"));
      l.random_spl.push_back(jnum(er, "spl"));
      l.wall_s.push_back(sum.at("wall_time_s").get<double>());
      l.sps.push_back(sum.at("steps_per_second").get<double>());
      if (a.name == "improved_ddpg" && l.paper.back() + 1e-3 * l.random.back() > best_key) {
        best_key = l.paper.back() + 1e-3 * l.random.back();
        best = &r;
      }
      per_seed.push_back(std::move(rows));
    }
    lines.push_back(l);
    const std::size_t n_ep = per_seed.front().size();
    for (std::size_t e = 0; e < n_ep; ++e) {
      std::vector<double> rv, sv, wv;
      bool evaluated = true;
      for (const auto& rows : per_seed) {
        rv.push_back(rows[e].ret);
        sv.push_back(rows[e].eval_success ? 1.0 : 0.0);
        wv.push_back(rows[e].wall_time_s);
        evaluated &= rows[e].evaluated;
      }
      const auto [rl, rh] = bootstrap_ci(rv, ++bseed, 1000);
      curves << a.name << "," << e + 1 << "," << csv_num(mean(wv), 3) << "," << csv_num(mean(rv), 4) << "," << csv_num(rl, 4) << ","
             << csv_num(rh, 4) << ",";
      if (evaluated) {
        const auto [sl, sh] = bootstrap_ci(sv, ++bseed, 1000);
        curves << csv_num(mean(sv), 4) << "," << csv_num(sl, 4) << "," << csv_num(sh, 4) << "\n";
      } else {
        curves << ",,\n";
      }
    }
  }
  std::ostringstream csv;
  csv << "algorithm,seeds,final_success,episodes_to_converge,converged_seeds,eval_paper_success,"
         "eval_paper_success_ci_low,eval_paper_success_ci_high,eval_paper_spl,eval_paper_wall_rate,"
         "eval_paper_obstacle_rate,eval_random_success,eval_random_spl,wall_time_s,steps_per_second\n";
  std::ostringstream table;
  table << "| algorithm | seeds | paper start/goal: success [95% CI] | SPL | wall / obstacle collisions | random pairs: "
           "success | SPL | final training-eval success | episodes to converge | converged | wall time per run (s) | "
           "steps/s |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& l : lines) {
    const auto [lo, hi] = bootstrap_ci(l.paper, ++bseed);
    csv << l.name << "," << l.seeds << "," << csv_num(mean(l.fs), 4) << "," << csv_num(mean(l.etc), 1) << "," << l.converged << ","
        << csv_num(mean(l.paper), 4) << "," << csv_num(lo, 4) << "," << csv_num(hi, 4) << "," << csv_num(mean(l.paper_spl), 4) << ","
        << csv_num(mean(l.paper_wall), 4) << "," << csv_num(mean(l.paper_obst), 4) << "," << csv_num(mean(l.random), 4) << ","
        << csv_num(mean(l.random_spl), 4) << "," << csv_num(mean(l.wall_s), 1) << "," << csv_num(mean(l.sps), 0) << "\n";
    table << "| " << l.name << " | " << l.seeds << " | " << fmt(mean(l.paper)) << " [" << fmt(lo) << ", " << fmt(hi)
          << "] | " << fmt(mean(l.paper_spl)) << " | " << fmt(mean(l.paper_wall)) << " / " << fmt(mean(l.paper_obst))
          << " | " << fmt(mean(l.random)) << " | " << fmt(mean(l.random_spl)) << " | " << fmt(mean(l.fs)) << " | "
          << fmt(mean(l.etc), 1) << " | " << l.converged << "/" << l.seeds << " | " << fmt(mean(l.wall_s), 0) << " | "
          << fmt(mean(l.sps), 0) << " |\n";
  }
  write_file_atomic(out / "comparison.csv", csv.str());
  write_file_atomic(out / "comparison_curves.csv", curves.str());
  {
    std::vector<Job> p(1);
    p[0].label = "plot";
    p[0].dir = (out / "plot").string();
    p[0].argv = {python, plot, (out / "comparison_curves.csv").string(), (out / "learning_curves.png").string()};
    if (!run_jobs(p, 1).empty()) throw std::runtime_error("plotting failed (log " + p[0].dir + ".log)");
  }

  std::string video_md;
  if (best) {
    const auto rec = greedy_episode(RunDir(best->dir).checkpoint().string(), "", true);
    FilmOptions chase;
    chase.mp4 = (out / "improved_ddpg_best_chase.mp4").string();
    chase.render.camera = CameraKind::Chase;
    chase.last_png = (out / "improved_ddpg_best_chase.png").string();
    const auto fc = film(rec, chase);
    FilmOptions top;
    top.mp4 = (out / "improved_ddpg_best_top.mp4").string();
    top.last_png = (out / "improved_ddpg_best_top.png").string();
    const auto ft = film(rec, top);
    std::ostringstream v;
    v << "## Video\n\nThe greedy policy of the best improved-DDPG run (seed " << best->seed << ", by its success on the "
      << "paper's start and goal) driving the Burger (drawn from its meshes), " << rec.steps() << " steps, outcome `"
      << rec.outcome << "`: [`improved_ddpg_best_chase.mp4`](improved_ddpg_best_chase.mp4) (chase camera, lidar beams; "
      << fc.frames << " frames) and [`improved_ddpg_best_top.mp4`](improved_ddpg_best_top.mp4) (top view; " << ft.frames
      << " frames), rendered with " << fc.gl << " in " << fmt(fc.seconds + ft.seconds, 1) << " s.\n\n"
      << "![last frame, top view](improved_ddpg_best_top.png)\n\n";
    video_md = v.str();
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::ostringstream md;
  md << "# The paper's comparison on the physics tier\n\nDDPG, TD3 and the improved DDPG (with one-off ablations) "
        "driving the Bullet Burger through its lidar, IMU, ultrasonics, encoders and EKF in `"
     << fs::path(cfgs.begin()->second.world).filename().string() << "`, " << spec.seeds.size() << " seeds each. Written by "
     << "`rlnav reproduce physics` at git revision `" << git_revision() << "`: " << fmt(train_wall, 0)
     << " s of training and " << fmt(wall, 0) << " s in all, " << par << " runs at a time.\n\n## Results\n\n"
     << table.str()
     << "\nEach final checkpoint is evaluated greedily (`rlnav eval`) on " << n_eval << " episodes of the world's start "
        "and goal with the moving obstacle (sensor noise differs per episode) and on " << n_eval << " random start/goal "
        "pairs (at least 2 m apart along the route, 0.3 m from walls). Intervals: 95% percentile bootstrap over seeds. "
        "SPL: success weighted by path length (Anderson et al. 2018) against the route that keeps the footprint off the "
        "walls.\n\n![learning curves](learning_curves.png)\n\nTop: greedy success (every `train.eval_every` episodes) and "
        "training return against episodes, the paper's algorithms left and the ablations right; bottom: the same against "
        "wall time.\n\n"
     << video_md << "## Configs\n\n";
  for (const auto& a : algos) {
    md << "- `" << a.name << "`: `" << fs::path(a.config).filename().string() << "`";
    for (const auto& ov : a.overrides) md << " `--set " << ov << "`";
    md << " (" << a.what << ")\n";
  }
  if (o.episodes > 0) md << "\nEvery config ran with `--set train.episodes=" << o.episodes << "`.\n";
  write_file_atomic(out / "report.md", md.str());
  std::printf("report: %s\n", (out / "report.md").string().c_str());
  return 0;
}

}  // namespace rlnav::exp
