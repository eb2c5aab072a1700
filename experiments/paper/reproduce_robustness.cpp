// `rlnav reproduce robustness` (docs/results/robustness.md).
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/error.hpp"
#include "core/fs.hpp"
#include "core/text.hpp"
#include "experiments/paper/reproduce.hpp"
#include "experiments/run/make.hpp"
#include "experiments/run/planner.hpp"
#include "experiments/run/report_json.hpp"
#include "experiments/run/run.hpp"
#include "experiments/run/stats.hpp"
#include "experiments/run/trainer.hpp"
#include "experiments/study/jobs.hpp"
#include "experiments/study/manifest.hpp"
#include "sim/world/yaml_reader.hpp"

namespace rlnav::exp {

namespace fs = std::filesystem;

namespace {
std::string join(const std::vector<std::string>& v, const std::string& sep) {
  std::string out;
  for (const auto& s : v) out += (out.empty() ? "" : sep) + s;
  return out;
}

std::string fmt_seconds(double s) { return md_fixed(s, 0) + " s"; }

}  // namespace

PerturbationGrid load_perturbation_grid(const std::string& file) {
  YamlReader y(load_yaml_file(file), file);
  PerturbationGrid g;
  g.file = file;
  const long long episodes = y.get_int("episodes", g.episodes);
  if (episodes < 1 || episodes > 100000) y.fail("episodes", "must be in 1..100000");
  g.episodes = static_cast<int>(episodes);
  const fs::path base = fs::path(file).parent_path();
  g.planners = read_planner_list(y, true);
  const YAML::Node tasks = y.raw("tasks");
  if (!tasks.IsMap() || tasks.size() == 0) y.fail("tasks", "expected a mapping of task names to {worlds, random_pairs}");
  const YamlReader tr = y.child("tasks");
  for (const auto& kv : tasks) {
    const std::string name = kv.first.as<std::string>();
    const YamlReader t = tr.child(name);
    PerturbationGrid::Task task;
    task.name = name;
    task.worlds = read_world_files(t, "worlds", base);
    task.random_pairs = t.get_bool("random_pairs", false);
    t.finish();
    g.tasks.push_back(std::move(task));
  }
  const YAML::Node ps = y.raw("perturbations");
  if (!ps.IsMap() || ps.size() == 0) y.fail("perturbations", "expected a mapping of env.randomize keys to lists of strengths");
  const YamlReader pr = y.child("perturbations");
  for (const auto& kv : ps) {
    const std::string key = kv.first.as<std::string>();
    (void)pr.has(key);
    const std::string where = pr.where(key);
    if (!kv.second.IsSequence() || kv.second.size() < 1 || kv.second.size() > 5)
      throw InputError(where + ": expected a list of 1 to 5 strengths, weakest first");
    for (std::size_t i = 0; i < kv.second.size(); ++i) {
      PerturbationGrid::Cell c;
      c.key = key;
      c.strength = static_cast<int>(i) + 1;
      c.strengths = static_cast<int>(kv.second.size());
      parse_randomization_key(key, kv.second[i], where + "[" + std::to_string(i) + "]", c.perturb);
      c.value = randomization_text(c.perturb).substr(key.size() + 1);
      g.cells.push_back(std::move(c));
    }
  }
  y.finish();
  return g;
}

namespace {

// A cell's file name: the key and its strength, which are unique in a grid.
std::string cell_id(const PerturbationGrid::Cell* c) { return c ? c->key + "_" + std::to_string(c->strength) : "nominal"; }

struct Score {
  int successes = 0, episodes = 0;
  std::vector<double> per_seed;
};

}  // namespace

int reproduce_robustness(const ReproduceOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::string python = find_python();
  if (python.empty())
    throw std::runtime_error("no python3 with matplotlib found (install Debian's python3-matplotlib, or set RLNAV_PYTHON)");
  const std::string spec_file = o.spec.empty() ? data_file("experiments/sweeps/robustness.yaml") : o.spec;
  const std::string grid_file =
      o.perturbations.empty() ? data_file("experiments/robustness/perturbations.yaml") : o.perturbations;
  const PerturbationGrid grid = load_perturbation_grid(grid_file);  // before any training
  const int episodes = o.eval_episodes > 0 ? o.eval_episodes : grid.episodes;
  const Comparison cmp = load_comparison(spec_file, o);
  if (cmp.spec.variants.empty()) throw InputError(spec_file + ": a robustness study names its policies as variants");
  for (const auto& [name, cfg] : cmp.cfgs)
    if (cfg.tier != Tier::Physics) throw InputError(spec_file + ": variant " + name + ": the perturbations are the physics tier's");
  // A planner drives the first variant's env, or with NAME@VARIANT that variant's (its robot,
  // sensors and localization; the policy's filter settings do not apply). Checked before training.
  std::map<std::string, std::string> planner_cfg;
  for (const auto& entry : grid.planners) {
    const auto at = entry.find('@');
    const std::string want = at == std::string::npos ? cmp.spec.variants.front().name : entry.substr(at + 1);
    std::string names_list;
    for (const Variant& v : cmp.spec.variants) {
      names_list += (names_list.empty() ? "" : ", ") + v.name;
      if (v.name == want) planner_cfg[entry] = v.config;
    }
    if (!planner_cfg.count(entry))
      throw InputError(grid_file + ": planners: '" + entry + "': " + spec_file + " has no variant '" + want + "' (its variants: " +
                       names_list + ")");
    if (planner_cfg[entry].empty())
      throw InputError(spec_file + ": the planner " + entry + " drives variant " + want + "'s env, and it names no config of its own");
  }
  const fs::path out = o.out;
  const int par = o.jobs > 0 ? o.jobs : std::max(1, static_cast<int>(::sysconf(_SC_NPROCESSORS_ONLN)));
  run_comparison(cmp, o);
  const double train_wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  const std::vector<StudyPolicy> policies = study_policies(o.out, "robustness", grid.planners);
  std::vector<std::string> names;
  std::map<std::string, std::vector<double>> train_cpu;
  for (const StudyPolicy& p : policies) {
    if (std::find(names.begin(), names.end(), p.name) == names.end()) names.push_back(p.name);
    if (!p.run_dir.empty()) train_cpu[p.name].push_back(RunDir(p.run_dir).read().summary.at("cpu_time_s").get<double>());
  }

  std::vector<const PerturbationGrid::Cell*> cells{nullptr};
  for (const auto& c : grid.cells) cells.push_back(&c);
  std::vector<Job> evals;
  for (const StudyPolicy& p : policies) {
    fs::create_directories(p.dir);
    for (const auto& task : grid.tasks)
      for (const auto* c : cells)
        evals.push_back(evaluation_job(p, p.name + " seed " + std::to_string(p.seed) + " " + task.name + " " + cell_id(c),
                                       p.dir + "/" + task.name + "__" + cell_id(c) + ".json", task.worlds, episodes,
                                       task.random_pairs, c ? c->perturb : Randomization{},
                                       p.checkpoint.empty() ? planner_cfg.at(p.name) : std::string()));
  }
  run_evaluations(evals, par);

  // Every evaluation read back; scores pooled per policy, task and cell.
  std::ostringstream raw;
  raw << "task,policy,seed,perturbation,strength,value,successes,episodes,success_rate\n";
  std::map<std::string, Score> score;  // task|policy|cell
  for (const StudyPolicy& p : policies)
    for (const auto& task : grid.tasks)
      for (const auto* c : cells) {
        const std::string f = p.dir + "/" + task.name + "__" + cell_id(c) + ".json";
        const auto j = parse_json_input(read_text_file(f), f, "an evaluation");
        const int k = j.at("successes").get<int>(), n = j.at("episodes").get<int>();
        Score& s = score[task.name + "|" + p.name + "|" + cell_id(c)];
        s.successes += k;
        s.episodes += n;
        s.per_seed.push_back(static_cast<double>(k) / n);
        raw << task.name << "," << p.name << "," << p.seed << "," << (c ? c->key : "none") << "," << (c ? c->strength : 0) << ",\""
            << (c ? c->value : "") << "\"," << k << "," << n << "," << csv_fixed(static_cast<double>(k) / n, 4) << "\n";
      }
  write_file_atomic(out / "robustness_runs.csv", raw.str());

  std::ostringstream sum, md_tables, accept;
  sum << "task,policy,perturbation,strength,value,seeds,success,ci_low,ci_high,retained\n";
  std::uint64_t bseed = 4242;
  auto interval = [&](const Score& s) {
    // Over seeds when there are several (what a new seed would see); one policy: its episodes' Wilson interval.
    if (s.per_seed.size() >= 2) return bootstrap_ci(s.per_seed, ++bseed, 2000);
    return wilson_ci(s.successes, s.episodes);
  };
  for (const auto& task : grid.tasks) {
    md_tables << "### " << task.name << " (" << (task.random_pairs ? "random start/goal pairs" : "the worlds' own start and goal")
              << " of ";
    for (std::size_t i = 0; i < task.worlds.size(); ++i)
      md_tables << (i ? ", " : "") << "`" << fs::path(task.worlds[i]).filename().string() << "`";
    md_tables << ")\n\n| perturbation |";
    for (const auto& n : names) md_tables << " " << n << " |";
    md_tables << "\n|---|";
    for (std::size_t i = 0; i < names.size(); ++i) md_tables << "---|";
    md_tables << "\n";
    for (const auto* c : cells) {
      md_tables << "| " << (c ? "`" + c->key + "=" + c->value + "`" : std::string("nominal")) << " |";
      for (const auto& n : names) {
        const Score& s = score.at(task.name + "|" + n + "|" + cell_id(c));
        const Score& nom = score.at(task.name + "|" + n + "|nominal");
        const double m = mean(s.per_seed), m0 = mean(nom.per_seed);
        const double kept = m0 > 0 ? m / m0 : NAN;
        const auto [lo, hi] = interval(s);
        sum << task.name << "," << n << "," << (c ? c->key : "none") << "," << (c ? c->strength : 0) << ",\"" << (c ? c->value : "")
            << "\"," << s.per_seed.size() << "," << csv_fixed(m, 4) << "," << csv_fixed(lo, 4) << "," << csv_fixed(hi, 4) << ","
            << csv_fixed(kept, 4) << "\n";
        md_tables << " " << md_fixed(m, 2) << " [" << md_fixed(lo, 2) << ", " << md_fixed(hi, 2) << "]";
        if (c && std::isfinite(kept)) md_tables << " (" << md_fixed(100 * kept, 0) << " %)";
        md_tables << " |";
      }
      md_tables << "\n";
    }
    md_tables << "\n";
  }
  write_file_atomic(out / "robustness.csv", sum.str());

  // The acceptance: each variant's share of its unperturbed success at every key's middle strength.
  accept << "| task | policy | keeps >= 90 % at the middle strength | below 90 % (kept) |\n|---|---|---|---|\n";
  for (const auto& task : grid.tasks)
    for (const auto& n : names) {
      int keys = 0, ok = 0;
      std::string below;
      const double m0 = mean(score.at(task.name + "|" + n + "|nominal").per_seed);
      for (const auto* c : cells) {
        if (!c || c->strength != (c->strengths + 1) / 2) continue;
        ++keys;
        const double kept = m0 > 0 ? mean(score.at(task.name + "|" + n + "|" + cell_id(c)).per_seed) / m0 : NAN;
        if (kept >= 0.9) ++ok;
        else below += (below.empty() ? "" : ", ") + c->key + "=" + c->value + " (" + (std::isfinite(kept) ? md_fixed(100 * kept, 0) + " %" : "-") + ")";
      }
      accept << "| " << task.name << " | " << n << " | " << ok << " of " << keys << " | " << (below.empty() ? "none" : below) << " |\n";
    }
  {
    std::vector<Job> p(1);
    p[0].label = "plot";
    p[0].dir = (out / "plot").string();
    p[0].argv = {python, data_file("tools/plot_robustness.py"), (out / "robustness.csv").string(), (out / "robustness.png").string()};
    if (!run_jobs(p, 1).empty()) throw std::runtime_error("plotting failed (log " + p[0].dir + ".log)");
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::ostringstream md;
  md << "# Robustness under perturbations\n\nWritten by `rlnav reproduce robustness` at git revision `" << git_revision() << "`: "
     << cmp.spec.seeds.size() << " seeds of each policy";
  if (!grid.planners.empty()) md << ", the planners " << join(grid.planners, ", ");
  md << ", " << episodes << " greedy episodes per cell (`rlnav eval --perturb KEY=VALUE`; the test set of seed 0), "
     << fmt_seconds(train_wall) << " of training and " << fmt_seconds(wall) << " in all, " << par << " jobs at a time. "
     << "Perturbations: `" << fs::path(grid_file).filename().string() << "` (docs/environments.md#domain-randomization).\n\n"
     << "## Success\n\nMean success over seeds [95 % interval: bootstrap over seeds; a planner's, Wilson over its episodes] "
        "and, in brackets, the share of the same policy's unperturbed success it keeps.\n\n"
     << md_tables.str() << "![success against strength](robustness.png)\n\n## At the middle strength\n\n" << accept.str()
     << "\n## Training\n\n| policy | seeds | CPU time per run (s) |\n|---|---|---|\n";
  for (const auto& [n, v] : train_cpu) md << "| " << n << " | " << v.size() << " | " << md_fixed(mean(v), 0) << " |\n";
  md << "\n## Policies\n\n";
  for (const Variant& v : cmp.spec.variants) md << "- `" << v.name << "`: `" << fs::path(v.config).filename().string() << "` (" << v.what << ")\n";
  for (const auto& p : grid.planners)
    md << "- `" << p << "`: the classical planner (docs/planners.md) on the env of `" << fs::path(planner_cfg.at(p)).filename().string()
       << "`\n";
  if (o.episodes > 0) md << "\nEvery config ran with `--set train.episodes=" << o.episodes << "`.\n";
  write_file_atomic(out / "report.md", md.str());
  std::printf("report: %s\n", (out / "report.md").string().c_str());
  return 0;
}

}  // namespace rlnav::exp
