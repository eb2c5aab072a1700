#include "experiments/study/summary.hpp"

#include <climits>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "core/error.hpp"
#include "core/fs.hpp"
#include "core/text.hpp"
#include "experiments/run/run_dir.hpp"
#include "experiments/run/stats.hpp"
#include "experiments/study/jobs.hpp"
#include "experiments/study/manifest.hpp"
#include "experiments/study/slurm.hpp"
#include "sim/world/yaml_reader.hpp"

namespace rlnav::exp {

namespace fs = std::filesystem;

void summarize_sweep(const std::string& dir) {
  const Manifest m = refresh_manifest(dir);
  struct Run {
    const Entry* e = nullptr;
    RunMetrics metrics;
    double wall = NAN, sps = NAN;
    bool done = false;
    bool shaped = false;  // its return holds the shaping term (reward.shaping)
    std::vector<EpisodeRow> rows;
  };
  std::vector<Run> runs;
  std::vector<std::string> order;
  std::map<std::string, std::vector<const Run*>> by_group;
  for (const Entry& e : m.entries) {
    Run r;
    r.e = &e;
    const RunDir d(fs::path(dir) / e.t.dir);
    if (d.state() == RunDir::State::Finished) {
      FinishedRun f = d.read();
      r.rows = std::move(f.rows);
      r.metrics = f.metrics;
      r.wall = f.summary.value("wall_time_s", NAN);
      r.sps = f.summary.value("steps_per_second", NAN);
      r.done = true;
      try {
        const YAML::Node c = load_yaml_file(d.config().string());
        const YAML::Node rw = c.IsMap() ? c["reward"] : YAML::Node();
        r.shaped = rw && rw.IsMap() && rw["shaping"] && rw["shaping"].IsScalar() && rw["shaping"].Scalar() == "true";
      } catch (const InputError&) {
      }
    }
    runs.push_back(r);
  }
  for (const Run& r : runs) {
    if (!by_group.count(r.e->t.group)) order.push_back(r.e->t.group);
    by_group[r.e->t.group];
    if (r.done) by_group[r.e->t.group].push_back(&r);
  }
  auto num = [](double v) { return csv_number(v, "%.6g"); };
  std::ostringstream tc;
  tc << "id,group,seed,status,attempts,overrides,final_success,episodes_to_converge,converged,path_ratio,"
        "mean_return_last,wall_time_s,steps_per_second,dir\n";
  for (const Run& r : runs) {
    std::string ov;
    for (const auto& o : r.e->t.overrides) ov += (ov.empty() ? "" : ";") + o;
    for (char& c : ov)
      if (c == ',' || c == '"') c = ' ';
    const char* st = to_string(trial_status(dir, *r.e));
    tc << r.e->t.id << "," << r.e->t.group << "," << r.e->t.seed << "," << st << "," << r.e->attempts << "," << ov << ",";
    if (r.done)
      tc << num(r.metrics.final_success) << "," << r.metrics.episodes_to_converge << "," << (r.metrics.converged ? 1 : 0)
         << "," << num(r.metrics.path_ratio) << "," << num(r.metrics.mean_return_last) << "," << num(r.wall) << ","
         << num(r.sps);
    else
      tc << ",,,,,,";
    tc << "," << r.e->t.dir << "\n";
  }
  write_file_atomic(fs::path(dir) / "trials.csv", tc.str());

  // One row per configuration over its finished seeds: mean and IQM with 95% stratified
  // bootstrap intervals (one task: the bootstrap over seeds).
  struct Metric {
    const char* name;
    double (*get)(const Run&);
  };
  const Metric metrics[] = {{"final_success", [](const Run& r) { return r.metrics.final_success; }},
                            {"episodes_to_converge", [](const Run& r) { return static_cast<double>(r.metrics.episodes_to_converge); }},
                            {"path_ratio", [](const Run& r) { return r.metrics.path_ratio; }},
                            {"mean_return_last", [](const Run& r) { return r.metrics.mean_return_last; }}};
  std::ostringstream sc, md;
  sc << "group,seeds,finished,converged";
  for (const Metric& mt : metrics)
    for (const char* s : {"mean", "mean_ci_low", "mean_ci_high", "iqm", "iqm_ci_low", "iqm_ci_high"}) sc << "," << mt.name << "_" << s;
  sc << "\n";
  md << "# Sweep summary\n\n" << m.entries.size() << " trials from `" << m.spec << "`. Per configuration over its finished "
     << "seeds: mean and interquartile mean (IQM), each with a 95% stratified-bootstrap interval (2000 resamples; "
        "Agarwal et al. 2021) where at least " << kMinSeedsForInterval << " seeds finished. Success is each seed's greedy "
        "success over the one-episode evaluations of its last " << kFinalWindow << " episodes; `episodes_to_converge` is "
        "the budget where a seed never converged.\n\n"
     << "| configuration | seeds done | converged | success mean [95% CI] | success IQM [95% CI] | episodes to converge IQM "
        "[95% CI] | path ratio IQM | return IQM |\n|---|---|---|---|---|---|---|---|\n";
  std::uint64_t bseed = 1;
  auto mdn = [](double v) { return md_number(v, "%.6g"); };
  auto fmt = [&](const Interval& i) { return mdn(i.point) + " [" + mdn(i.lo) + ", " + mdn(i.hi) + "]"; };
  // An interval over fewer seeds than kMinSeedsForInterval says nothing (2 equal seeds gave "1 [1, 1]"): none is given.
  auto fmt_n = [&](const Interval& i, std::size_t n) {
    return n >= kMinSeedsForInterval ? fmt(i) : mdn(i.point) + " (" + std::to_string(n) + (n == 1 ? " seed" : " seeds") + ": no interval)";
  };
  std::map<std::string, std::vector<double>> success;
  std::vector<std::string> short_budgets;
  for (const auto& g : order) {
    const auto& rs = by_group[g];
    int total = 0, conv = 0;
    for (const Run& r : runs) total += r.e->t.group == g;
    for (const Run* r : rs) conv += r->metrics.converged;
    sc << g << "," << total << "," << rs.size() << "," << conv;
    std::vector<Interval> iq;
    std::vector<std::size_t> iq_n;
    for (const Metric& mt : metrics) {
      std::vector<double> v;
      for (const Run* r : rs)
        if (std::isfinite(mt.get(*r))) v.push_back(mt.get(*r));
      if (std::string(mt.name) == "final_success") success[g] = v;
      const Interval a = stratified_bootstrap({v}, mean, ++bseed), b = stratified_bootstrap({v}, iqm, ++bseed);
      const bool ci = v.size() >= kMinSeedsForInterval;
      sc << "," << num(a.point) << "," << (ci ? num(a.lo) : "") << "," << (ci ? num(a.hi) : "") << "," << num(b.point) << ","
         << (ci ? num(b.lo) : "") << "," << (ci ? num(b.hi) : "");
      iq.push_back(b);
      iq_n.push_back(v.size());
      if (std::string(mt.name) == "final_success") {
        iq.push_back(a);
        iq_n.push_back(v.size());
      }
    }
    sc << "\n";
    std::size_t budget = SIZE_MAX;
    for (const Run* r : rs) budget = std::min(budget, r->rows.size());
    if (!rs.empty() && budget < static_cast<std::size_t>(kFinalWindow)) short_budgets.push_back(g + " (" + std::to_string(budget) + ")");
    md << "| " << g << " | " << rs.size() << "/" << total << " | " << conv << " | " << fmt_n(iq[1], iq_n[1]) << " | "
       << fmt_n(iq[0], iq_n[0]) << " | " << fmt_n(iq[2], iq_n[2]) << " | " << mdn(iq[3].point) << " | " << mdn(iq[4].point) << " |\n";
  }
  if (!short_budgets.empty()) {
    md << "\nThe success window is " << kFinalWindow << " episodes; these configurations ran fewer, so their success is "
       << "that of every evaluation of the run:";
    for (const auto& b : short_budgets) md << " " << b;
    md << " episodes.\n";
  }
  write_file_atomic(fs::path(dir) / "summary.csv", sc.str());
  if (order.size() >= 2) {
    md << "\n## Probability of improvement (final success)\n\nP(row > column): the chance that a seed of the row's "
          "configuration ends with a higher greedy success than a seed of the column's (ties count half), with its 95% "
          "stratified-bootstrap interval.\n\n| | ";
    for (const auto& g : order) md << g << " | ";
    md << "\n|---|";
    for (std::size_t k = 0; k < order.size(); ++k) md << "---|";
    md << "\n";
    for (const auto& a : order) {
      md << "| " << a << " | ";
      for (const auto& b : order) {
        if (a == b) {
          md << " | ";
          continue;
        }
        const Interval pi = probability_of_improvement({success[a]}, {success[b]}, ++bseed);
        md << (std::min(success[a].size(), success[b].size()) >= kMinSeedsForInterval ? fmt(pi) : mdn(pi.point) + " (too few seeds)")
           << " | ";
      }
      md << "\n";
    }
  }
  // Learning curves: per seed, greedy success over its last 10 evaluations and return over its
  // last 10 episodes; per configuration, their IQM across seeds with a 95% stratified-bootstrap
  // band (500 resamples) and the mean wall time, at every episode all its finished seeds reached.
  std::ostringstream cc;
  cc << "group,panel,episode,seeds,success_iqm,success_lo,success_hi,return_iqm,return_lo,return_hi,wall_time_s,shaped\n";
  for (const auto& g : order) {
    const auto& rs = by_group[g];
    if (rs.empty()) continue;
    std::size_t n = SIZE_MAX;
    for (const Run* r : rs) n = std::min(n, r->rows.size());
    std::vector<std::vector<double>> succ(rs.size()), ret(rs.size());
    for (std::size_t k = 0; k < rs.size(); ++k)
      for (const CurvePoint& c : learning_curve(std::vector<EpisodeRow>(rs[k]->rows.begin(), rs[k]->rows.begin() + static_cast<std::ptrdiff_t>(n)))) {
        succ[k].push_back(c.success);
        ret[k].push_back(c.ret);
      }
    bool shaped = false;
    for (const Run* r : rs) shaped |= r->shaped;
    // At most about 200 points per curve, the first episode always among them (a 20,000-episode
    // curve began at episode 100).
    const std::size_t step = std::max<std::size_t>(1, n / 200);
    std::vector<std::size_t> at{0};
    for (std::size_t i = step - 1; i < n; i += step)
      if (i > 0) at.push_back(i);
    for (std::size_t i : at) {
      std::vector<double> s, r;
      double wall = 0;
      for (std::size_t k = 0; k < rs.size(); ++k) {
        s.push_back(succ[k][i]);
        r.push_back(ret[k][i]);
        wall += rs[k]->rows[i].wall_time_s;
      }
      const Interval a = stratified_bootstrap({s}, iqm, ++bseed, 500), b = stratified_bootstrap({r}, iqm, ++bseed, 500);
      cc << g << "," << rs[0]->e->t.panel << "," << rs[0]->rows[i].episode << "," << rs.size() << "," << num(a.point) << "," << num(a.lo) << ","
         << num(a.hi) << "," << num(b.point) << "," << num(b.lo) << "," << num(b.hi) << ","
         << num(wall / static_cast<double>(rs.size())) << "," << (shaped ? 1 : 0) << "\n";
    }
  }
  write_file_atomic(fs::path(dir) / "curves.csv", cc.str());
  // Performance profiles (Agarwal et al. 2021): per configuration, the fraction of its seeds whose
  // final success exceeds tau, for tau = 0, 0.05, ..., 1, with a 95% stratified-bootstrap band.
  std::ostringstream pc;
  pc << "group,tau,fraction_above,ci_low,ci_high\n";
  for (const auto& g : order) {
    const std::vector<double>& v = success[g];
    if (v.empty()) continue;
    for (int k = 0; k <= 20; ++k) {
      const double tau = k / 20.0;
      const Interval f = stratified_bootstrap(
          {v},
          [tau](const std::vector<double>& x) {
            double above = 0;
            for (double y : x) above += y > tau;
            return above / static_cast<double>(x.size());
          },
          ++bseed, 500);
      pc << g << "," << num(tau) << "," << num(f.point) << "," << num(f.lo) << "," << num(f.hi) << "\n";
    }
  }
  write_file_atomic(fs::path(dir) / "profiles.csv", pc.str());
  md << "\n`profiles.csv`: performance profiles (Agarwal et al. 2021), the fraction of each configuration's seeds whose "
        "final success exceeds tau = 0, 0.05, ..., 1, with 95% stratified-bootstrap bands.\n";
  const std::string python = find_python();
  const std::string plot = data_file("tools/plot_sweep.py");
  std::error_code ec;
  if (!python.empty() && fs::exists(plot, ec)) {
    std::vector<Job> p(1);
    p[0].label = "plot";
    p[0].dir = (fs::path(dir) / "logs" / "plot").string();
    p[0].truncate_log = true;
    p[0].argv = {python, plot, (fs::path(dir) / "curves.csv").string(), (fs::path(dir) / "curves.png").string()};
    fs::create_directories(fs::path(dir) / "logs", ec);
    if (!run_jobs(p, 1, "plot").empty()) std::fprintf(stderr, "sweep: plotting failed (log %s.log)\n", p[0].dir.c_str());
    md << "\n![learning curves](curves.png)\n\n`curves.png`: greedy success (last 10 evaluations) and training return "
          "(last 10 episodes) against episodes and wall time; lines are the IQM across seeds, bands 95% stratified-bootstrap "
          "intervals.\n";
  } else {
    std::fprintf(stderr, "sweep: no python3 with matplotlib: curves.csv written, curves.png not\n");
  }
  write_file_atomic(fs::path(dir) / "summary.md", md.str());
}

int sweep_status(const std::string& dir) {
  std::error_code ec;
  if (!fs::exists(fs::path(dir) / "manifest.json", ec)) throw InputError(dir + ": not a sweep folder (no manifest.json)");
  const Manifest m = read_manifest(dir);
  std::map<std::string, int> count;
  std::printf("%4s  %-11s %-8s %s\n", "id", "status", "episodes", "trial");
  for (const Entry& e : m.entries) {
    const TrialStatus s = trial_status(dir, e);
    // The manifest says running; its driver may be gone.
    const std::string st = s != TrialStatus::Done && e.status == TrialStatus::Running ? "running?" : to_string(s);
    ++count[st];
    long lines = 0;
    const fs::path episodes = RunDir(fs::path(dir) / e.t.dir).episodes();
    if (fs::exists(episodes, ec)) require_regular_file(episodes);  // a FIFO would block the table
    std::ifstream in(episodes);
    for (std::string l; std::getline(in, l);) ++lines;
    std::printf("%4d  %-11s %-8ld %s\n", e.t.id, st.c_str(), std::max(0L, lines - 1), e.t.dir.c_str());
  }
  std::printf("%zu trials:", m.entries.size());
  for (const auto& [k, n] : count) std::printf(" %d %s", n, k.c_str());
  std::printf("\n");
  print_slurm_jobs(dir);
  return 0;
}
}  // namespace rlnav::exp
