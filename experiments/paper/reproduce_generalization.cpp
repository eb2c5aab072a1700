// `rlnav reproduce generalization` (docs/results/generalization.md).
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "core/error.hpp"
#include "core/fs.hpp"
#include "core/text.hpp"
#include "experiments/media/film.hpp"
#include "experiments/paper/reproduce.hpp"
#include "experiments/run/make.hpp"
#include "experiments/run/planner.hpp"
#include "experiments/run/recording.hpp"
#include "experiments/run/report_json.hpp"
#include "experiments/run/run.hpp"
#include "experiments/run/stats.hpp"
#include "experiments/run/trainer.hpp"
#include "experiments/study/jobs.hpp"
#include "experiments/study/manifest.hpp"
#include "sim/gen/barn.hpp"
#include "sim/gen/generate.hpp"
#include "sim/gen/mix.hpp"
#include "sim/render/video.hpp"
#include "sim/world/yaml_reader.hpp"

namespace rlnav::exp {

namespace fs = std::filesystem;

namespace {
std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out(1);
  for (char c : s) {
    if (c == sep) out.emplace_back();
    else out.back() += c;
  }
  return out;
}

}  // namespace

GeneralizationSuites load_generalization_suites(const std::string& file) {
  YamlReader y(load_yaml_file(file), file);
  GeneralizationSuites g;
  g.file = file;
  const fs::path base = fs::absolute(file).parent_path();
  g.planners = read_planner_list(y);
  // Through symlinks (a build tree's share/rlnav links the sources): the path is outside the tree.
  if (y.has("barn")) g.barn = fs::weakly_canonical(base / y.get_string("barn", "")).string();
  const YAML::Node suites = y.raw("suites");
  if (!suites.IsMap() || suites.size() == 0) y.fail("suites", "expected a mapping of suite names to {worlds | barn | generate, ...}");
  const YamlReader sr = y.child("suites");
  for (const auto& kv : suites) {
    const std::string name = kv.first.as<std::string>();
    if (name.empty() || name.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789_") != std::string::npos)
      throw InputError(sr.where(name) + ": a suite's name is lower-case letters, digits and _ (it names files)");
    const YamlReader t = sr.child(name);
    GeneralizationSuites::Suite s;
    s.name = name;
    s.what = t.get_string("what", "");
    const long long episodes = t.get_int("episodes", 10);
    if (episodes < 1 || episodes > 100000) t.fail("episodes", "must be in 1..100000");
    s.episodes = static_cast<int>(episodes);
    s.random_pairs = t.get_bool("random_pairs", false);
    const long long limit = t.get_int("limit", 0);
    if (limit < 0 || limit > static_cast<long long>(kMaxWorldList)) t.fail("limit", "must be in 0.." + std::to_string(kMaxWorldList));
    s.limit = static_cast<int>(limit);
    const int given = static_cast<int>(t.has("worlds")) + static_cast<int>(t.has("barn")) + static_cast<int>(t.has("generate"));
    if (given != 1) throw InputError(sr.where(name) + ": give exactly one of worlds, barn or generate");
    if (t.has("worlds")) {
      s.worlds = read_world_files(t, "worlds", base);
    } else if (t.has("barn")) {
      const YamlReader b = t.child("barn");
      s.barn_split = b.get_string("split", "");
      const auto& splits = barn_splits();
      if (std::none_of(splits.begin(), splits.end(), [&](const auto& x) { return x.first == s.barn_split; }))
        b.fail("split", "expected challenge_50, ros_jackal_test_50 or ros_jackal_train_250");
      if (b.has("robot")) {
        s.robot = (base / b.get_string("robot", "")).lexically_normal().string();
        if (!input_exists(s.robot)) b.fail("robot", "file not found: " + s.robot);
      }
      b.finish();
    } else {
      const YamlReader gen = t.child("generate");
      const YAML::Node kinds = gen.raw("kinds");
      if (!kinds.IsSequence() || kinds.size() == 0) gen.fail("kinds", "expected a non-empty list of generator kinds");
      for (std::size_t i = 0; i < kinds.size(); ++i) {
        if (!kinds[i].IsScalar()) throw InputError(gen.where("kinds", i) + ": expected a generator kind");
        try {
          generator_params(kinds[i].Scalar());
        } catch (const InputError& e) {
          throw InputError(gen.where("kinds", i) + ": " + e.what());
        }
        s.kinds.push_back(kinds[i].Scalar());
      }
      const long long seed = gen.get_int("seed", 5000000);
      const long long count = gen.get_int("count", 100);
      if (count < 1 || count > static_cast<long long>(kMaxWorldList)) gen.fail("count", "must be in 1.." + std::to_string(kMaxWorldList));
      // Seeds from 2^63 on are training's generated worlds (docs/worlds.md): never evaluated on.
      if (seed < 0 || static_cast<std::uint64_t>(seed) + static_cast<std::uint64_t>(count) > kMixSeedBit)
        gen.fail("seed", "seeds must be >= 0 and stay below 2^63 (those above are runs' training worlds)");
      s.gen_seed = static_cast<std::uint64_t>(seed);
      s.gen_count = static_cast<int>(count);
      GenRequest r;
      if (gen.has("params")) {
        const YAML::Node ps = gen.raw("params");
        if (!ps.IsMap()) gen.fail("params", "expected a mapping of generator parameters to numbers");
        const YamlReader pr = gen.child("params");
        for (const auto& p : ps) {
          const std::string key = p.first.as<std::string>();
          r.set[key] = pr.get_double(key, 0);
          s.gen_params.push_back(key + "=" + shortest_text(r.set[key]));
        }
        pr.finish();
      }
      for (const auto& k : s.kinds) {
        r.kind = k;
        try {
          validate(r);
        } catch (const InputError& e) {
          throw InputError(gen.where("params") + ": " + e.what());
        }
      }
      gen.finish();
    }
    t.finish();
    g.suites.push_back(std::move(s));
  }
  if (y.has("anchors")) {
    const YAML::Node as = y.raw("anchors");
    if (!as.IsSequence()) y.fail("anchors", "expected a list of {method, on, success}");
    for (std::size_t i = 0; i < as.size(); ++i) {
      const std::string where = y.where("anchors", i);
      if (!as[i].IsMap()) throw InputError(where + ": expected {method, on, success}");
      const YamlReader a(as[i], file, "anchors[" + std::to_string(i) + "]");
      GeneralizationSuites::Anchor an;
      an.method = a.get_string("method", "");
      an.on = a.get_string("on", "");
      an.success = a.get_double("success", -1);
      if (an.method.empty()) a.fail("method", "is required");
      if (!(an.success >= 0 && an.success <= 1)) a.fail("success", "is required, a rate in [0, 1]");
      a.finish();
      g.anchors.push_back(std::move(an));
    }
  }
  y.finish();
  return g;
}

namespace {

// BARN's five difficulty metrics of a world (worlds.csv, docs/worlds.md#difficulty).
constexpr const char* kMetrics[] = {"closest_wall_m", "visibility_m", "dispersion", "characteristic_dimension_m", "tortuosity"};
struct WorldInfo {
  std::string kind;
  double metric[5] = {NAN, NAN, NAN, NAN, NAN};
};

// A folder's worlds.csv by absolute world file.
void read_worlds_csv(const fs::path& dir, std::map<std::string, WorldInfo>& out) {
  const fs::path csv = dir / "worlds.csv";
  std::istringstream in(read_text_file(csv));
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> head = split(line, ',');
  auto col = [&](const std::string& n) {
    const auto it = std::find(head.begin(), head.end(), n);
    if (it == head.end()) throw InputError(csv.string() + ": no column " + n);
    return static_cast<std::size_t>(it - head.begin());
  };
  const std::size_t file_c = col("file"), kind_c = col("kind");
  std::size_t mc[5];
  for (int k = 0; k < 5; ++k) mc[k] = col(kMetrics[k]);
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    const std::vector<std::string> f = split(line, ',');
    if (f.size() < head.size() - 1) throw InputError(csv.string() + ": a short row: " + line);
    WorldInfo w;
    w.kind = f[kind_c];
    for (int k = 0; k < 5; ++k) {
      std::string why;
      if (!parse_double(f[mc[k]], w.metric[k], why)) w.metric[k] = NAN;
    }
    out[(fs::absolute(dir) / f[file_c]).lexically_normal().string()] = w;
  }
}

// A suite's counts pooled over a method's seeds, and its (seed, world) success rates.
struct Pooled {
  int seeds = 0, episodes = 0, successes = 0;
  double wall = 0, obstacle = 0, timeout = 0, spl = 0, ratio = 0;  // sums of episodes x rate; ratio: successes x mean
  std::vector<double> units;                                        // per seed and world
  std::map<std::string, std::pair<int, int>> by_kind;               // generated: successes, episodes
};

std::string pct(double x) { return md_fixed(100 * x, 1); }

// The robot a BARN suite imports for, as its folder and the plot's rows name it.
std::string barn_robot(const GeneralizationSuites::Suite& s) { return s.robot.empty() ? "burger" : fs::path(s.robot).stem().string(); }

}  // namespace

int reproduce_generalization(const ReproduceOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::string spec_file = o.spec.empty() ? data_file("experiments/sweeps/generalization.yaml") : o.spec;
  const std::string suites_file = o.suites.empty() ? data_file("experiments/generalization/suites.yaml") : o.suites;
  const GeneralizationSuites gs = load_generalization_suites(suites_file);  // before any training
  const std::string barn = !o.barn.empty() ? fs::absolute(o.barn).lexically_normal().string() : gs.barn;
  const bool needs_barn = std::any_of(gs.suites.begin(), gs.suites.end(), [](const auto& s) { return !s.barn_split.empty(); });
  if (needs_barn && (barn.empty() || !input_is_directory(fs::path(barn) / "worlds")))
    throw InputError(suites_file + ": its BARN suites need BARN's files (worlds/, path_files/) at " +
                     (barn.empty() ? std::string("(none given)") : barn) + "; give --barn DIR or drop those suites");
  const std::string python = find_python();
  if (python.empty())
    throw std::runtime_error("no python3 with matplotlib found (install Debian's python3-matplotlib, or set RLNAV_PYTHON)");
  if (find_ffmpeg().empty())
    throw InputError("ffmpeg not found (install Debian's ffmpeg, or point RLNAV_FFMPEG at one): the report's film needs it");
  const Comparison cmp = load_comparison(spec_file, o);
  if (cmp.spec.variants.empty()) throw InputError(spec_file + ": a generalization study names its policies as variants");
  for (const auto& [name, cfg] : cmp.cfgs)
    if (cfg.tier != Tier::Physics) throw InputError(spec_file + ": variant " + name + ": the suites are the physics tier's");
  const fs::path out = o.out;
  const int par = o.jobs > 0 ? o.jobs : std::max(1, static_cast<int>(::sysconf(_SC_NPROCESSORS_ONLN)));

  run_comparison(cmp, o);
  const double train_wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  // The suites' worlds, made once (a rerun keeps them): BARN imported per robot, generated sets;
  // after the training, whose sweep wants a folder of its own.
  std::map<std::string, std::vector<std::string>> suite_worlds;
  std::map<std::string, WorldInfo> info;
  {
    std::vector<Job> prep;
    fs::create_directories(out / "worlds");
    std::map<std::string, fs::path> barn_dirs;  // by robot file ("" the Burger)
    for (const auto& s : gs.suites) {
      if (!s.barn_split.empty() && !barn_dirs.count(s.robot)) {
        const std::string stem = barn_robot(s);
        const fs::path dir = out / "worlds" / ("barn_" + stem);
        barn_dirs[s.robot] = dir;
        Job j;
        j.label = "import BARN for " + stem;
        j.dir = (out / "worlds" / ("import_barn_" + stem)).string();
        j.truncate_log = true;
        // The import writes worlds.csv, then the splits: a folder with its last split is whole.
        j.skip = input_exists((dir / "splits" / (barn_splits().back().first + ".txt")).string()) &&
                 input_exists((dir / "worlds.csv").string());
        j.argv = {o.rlnav_exe, "import", "barn", barn, "--out", dir.string()};
        if (!s.robot.empty()) j.argv.insert(j.argv.end(), {"--robot", s.robot});
        prep.push_back(std::move(j));
      }
      if (!s.kinds.empty()) {
        const fs::path dir = out / "worlds" / s.name;
        for (const auto& k : s.kinds) {
          Job j;
          j.label = "generate " + s.name + " " + k;
          j.dir = (out / "worlds" / ("generate_" + s.name + "_" + k)).string();
          j.truncate_log = true;
          j.skip = true;
          for (int i = 0; i < s.gen_count; ++i) {
            const std::string w = k + "_" + std::to_string(s.gen_seed + static_cast<std::uint64_t>(i)) + ".yaml";
            j.skip = j.skip && input_exists((dir / w).string());
            suite_worlds[s.name].push_back(fs::absolute(dir / w).lexically_normal().string());
          }
          j.argv = {o.rlnav_exe, "worlds", "generate", k, "--seed", std::to_string(s.gen_seed), "--count",
                    std::to_string(s.gen_count), "--out", dir.string()};
          j.argv.insert(j.argv.end(), s.gen_params.begin(), s.gen_params.end());
          prep.push_back(std::move(j));
        }
      }
    }
    // The generators write one worlds.csv per folder: a suite's kinds one after another.
    if (!prep.empty()) {
      const auto failed = run_jobs(prep, 1, "world sets");
      if (!failed.empty()) throw std::runtime_error("preparing the suites' worlds failed: " + failed.front());
    }
    std::set<std::string> csv_read;
    for (const auto& s : gs.suites) {
      fs::path dir;
      if (!s.barn_split.empty()) {
        dir = barn_dirs.at(s.robot);
        for (const auto& w : expand_world_arg((dir / "splits" / (s.barn_split + ".txt")).string()))
          suite_worlds[s.name].push_back(fs::absolute(w).lexically_normal().string());
      } else if (!s.kinds.empty()) {
        dir = out / "worlds" / s.name;
      } else {
        suite_worlds[s.name] = s.worlds;
      }
      if (!dir.empty() && csv_read.insert(dir.string()).second) read_worlds_csv(dir, info);
      auto& ws = suite_worlds[s.name];
      if (s.limit > 0 && ws.size() > static_cast<std::size_t>(s.limit)) ws.resize(static_cast<std::size_t>(s.limit));
    }
  }


  const std::vector<StudyPolicy> policies = study_policies(o.out, "generalization", gs.planners);
  std::vector<std::string> names;
  struct Training {
    std::vector<double> cpu, wall, steps, episodes;
  };
  std::map<std::string, Training> training;
  for (const StudyPolicy& p : policies) {
    if (std::find(names.begin(), names.end(), p.name) == names.end()) names.push_back(p.name);
    if (p.run_dir.empty()) continue;
    const auto sum = RunDir(p.run_dir).read().summary;
    Training& tr = training[p.name];
    tr.cpu.push_back(sum.at("cpu_time_s").get<double>());
    tr.wall.push_back(sum.at("wall_time_s").get<double>());
    tr.steps.push_back(sum.at("env_steps").get<double>());
    tr.episodes.push_back(sum.at("episodes").get<double>());
  }

  // The planners drive their default env (docs/planners.md) with the worlds' own robot.
  std::vector<Job> evals;
  for (const StudyPolicy& p : policies) {
    fs::create_directories(p.dir);
    for (const auto& s : gs.suites)
      evals.push_back(evaluation_job(p, p.name + " seed " + std::to_string(p.seed) + " " + s.name, p.dir + "/" + s.name + ".json",
                                     suite_worlds.at(s.name), s.episodes, s.random_pairs, {}, ""));
  }
  run_evaluations(evals, par);

  // Every evaluation read back: pooled per suite and method; every world's row for the plot.
  std::map<std::string, Pooled> pooled;  // suite|method
  std::ostringstream rows;
  rows << "suite,group,method,seed,world,kind,successes,episodes";
  for (const char* m : kMetrics) rows << "," << m;
  rows << "\n";
  std::map<std::string, std::string> suite_group;  // BARN suites: the robot's name, for the plot's rows
  for (const auto& s : gs.suites)
    if (!s.barn_split.empty()) suite_group[s.name] = barn_robot(s);
  // The film's policy: the first variant's first seed; its world: the hardest BARN world it solved
  // with the Burger (the narrowest passage, closest_wall_m; then the most tortuous).
  const StudyPolicy* film_policy = nullptr;
  for (const StudyPolicy& p : policies)
    if (!p.checkpoint.empty() && p.name == names.front()) {
      film_policy = &p;
      break;
    }
  std::string best_world;
  double best_wall = INFINITY, best_tort = -INFINITY;
  for (const StudyPolicy& p : policies)
    for (const auto& s : gs.suites) {
      const std::string f = p.dir + "/" + s.name + ".json";
      const auto j = parse_json_input(read_text_file(f), f, "an evaluation");
      Pooled& pl = pooled[s.name + "|" + p.name];
      const int n = j.at("episodes").get<int>(), k = j.at("successes").get<int>();
      ++pl.seeds;
      pl.episodes += n;
      pl.successes += k;
      auto num = [&](const char* key) { return j.at(key).is_number() ? j.at(key).get<double>() : 0.0; };
      pl.wall += n * num("wall_rate");
      pl.obstacle += n * num("obstacle_rate");
      pl.timeout += n * num("time_limit_rate");
      pl.spl += n * num("spl");
      pl.ratio += k * num("mean_time_ratio");
      for (const auto& w : j.at("per_world")) {
        const std::string world = w.at("world").get<std::string>();
        const int wk = w.at("successes").get<int>(), wn = w.at("episodes").get<int>();
        pl.units.push_back(static_cast<double>(wk) / wn);
        const auto it = info.find(world);
        const std::string kind = it != info.end() ? it->second.kind : "";
        if (&p == film_policy && !s.barn_split.empty() && s.robot.empty() && wk > 0 && it != info.end()) {
          const double cw = it->second.metric[0], to = it->second.metric[4];
          if (cw < best_wall || (cw == best_wall && to > best_tort)) {
            best_wall = cw;
            best_tort = to;
            best_world = world;
          }
        }
        if (!s.kinds.empty()) {
          pl.by_kind[kind].first += wk;
          pl.by_kind[kind].second += wn;
        }
        rows << s.name << "," << (suite_group.count(s.name) ? suite_group.at(s.name) : "") << "," << p.name << "," << p.seed << ","
             << fs::path(world).filename().string() << "," << kind << "," << wk << "," << wn;
        for (int m = 0; m < 5; ++m) rows << "," << (it != info.end() ? csv_fixed(it->second.metric[m], 4) : "");
        rows << "\n";
      }
    }
  write_file_atomic(out / "generalization_worlds.csv", rows.str());

  std::ostringstream tables, csv;
  csv << "suite,method,seeds,episodes,successes,success,ci_low,ci_high,wall_rate,obstacle_rate,time_limit_rate,spl,time_ratio\n";
  std::uint64_t bseed = 2323;
  for (const auto& s : gs.suites) {
    const auto& ws = suite_worlds.at(s.name);
    tables << "### " << s.name << "\n\n" << (s.what.empty() ? "" : s.what + ": ") << ws.size() << " world" << (ws.size() == 1 ? "" : "s")
           << ", " << s.episodes << " episode" << (s.episodes == 1 ? "" : "s") << " each"
           << (s.random_pairs ? " (random start/goal pairs)" : " (their own start and goal)") << ".\n\n"
           << "| method | seeds | success [95 % interval] | wall % | obstacle % | time-out % | SPL | time ratio |\n"
           << "|---|---|---|---|---|---|---|---|\n";
    for (const auto& n : names) {
      const Pooled& pl = pooled.at(s.name + "|" + n);
      const double m = static_cast<double>(pl.successes) / pl.episodes;
      // The bootstrap over seeds x worlds (what another seed on other worlds of the kind would see),
      // widened to Wilson's over the episodes: alone it collapses to a point when every world is solved.
      auto [lo, hi] = wilson_ci(pl.successes, pl.episodes);
      if (pl.units.size() >= 2) {
        const auto [blo, bhi] = bootstrap_ci(pl.units, ++bseed, 2000);
        lo = std::min(lo, blo);
        hi = std::max(hi, bhi);
      }
      const double ratio = pl.successes ? pl.ratio / pl.successes : NAN;
      tables << "| " << n << " | " << pl.seeds << " | " << pl.successes << "/" << pl.episodes << " (" << pct(m) << " %, [" << pct(lo)
             << ", " << pct(hi) << "]) | " << pct(pl.wall / pl.episodes) << " | " << pct(pl.obstacle / pl.episodes) << " | "
             << pct(pl.timeout / pl.episodes) << " | " << md_fixed(pl.spl / pl.episodes, 3) << " | " << md_fixed(ratio, 2) << " |\n";
      csv << s.name << "," << n << "," << pl.seeds << "," << pl.episodes << "," << pl.successes << "," << csv_fixed(m, 4) << ","
          << csv_fixed(lo, 4) << "," << csv_fixed(hi, 4) << "," << csv_fixed(pl.wall / pl.episodes, 4) << ","
          << csv_fixed(pl.obstacle / pl.episodes, 4) << "," << csv_fixed(pl.timeout / pl.episodes, 4) << ","
          << csv_fixed(pl.spl / pl.episodes, 4) << "," << csv_fixed(ratio, 4) << "\n";
    }
    if (!s.kinds.empty()) {
      tables << "\nBy kind (successes of episodes):\n\n| method |";
      for (const auto& k : s.kinds) tables << " " << k << " |";
      tables << "\n|---|";
      for (std::size_t i = 0; i < s.kinds.size(); ++i) tables << "---|";
      tables << "\n";
      for (const auto& n : names) {
        tables << "| " << n << " |";
        const Pooled& pl = pooled.at(s.name + "|" + n);
        for (const auto& k : s.kinds) {
          const auto it = pl.by_kind.find(k);
          tables << " " << (it == pl.by_kind.end() ? std::string("-") : std::to_string(it->second.first) + "/" + std::to_string(it->second.second)) << " |";
        }
        tables << "\n";
      }
    }
    tables << "\n";
  }
  write_file_atomic(out / "generalization.csv", csv.str());

  // Success against BARN's difficulty, per method (tools/plot_generalization.py).
  std::string plot_md;
  if (!suite_group.empty()) {
    std::vector<Job> p(1);
    p[0].label = "plot";
    p[0].dir = (out / "plot").string();
    p[0].argv = {python, data_file("tools/plot_generalization.py"), (out / "generalization_worlds.csv").string(),
                 (out / "barn_difficulty.png").string()};
    if (!run_jobs(p, 1).empty()) throw std::runtime_error("plotting failed (log " + p[0].dir + ".log)");
    plot_md = "## Success against BARN's difficulty\n\nEach BARN world's success (pooled over seeds) against its five "
              "difficulty metrics on BARN's field (docs/worlds.md#difficulty), in five bins of equal count per metric "
              "and robot: `generalization_worlds.csv` has every world.\n\n![success against difficulty](barn_difficulty.png)\n\n";
  }

  // The film of the hardest BARN world solved (found as the evaluations were read).
  std::string film_md;
  {
    if (!best_world.empty()) {
      const int episodes = 10;
      const fs::path rec_dir = out / "film";
      fs::remove_all(rec_dir);
      evaluate_checkpoint(film_policy->checkpoint, {best_world}, episodes, 0, false, rec_dir.string(), episodes);
      for (int i = 0; i < episodes; ++i) {
        const EpisodeRecord rec = load_record((rec_dir / RunDir::test_recording_name(i)).string());
        if (rec.outcome != "goal") continue;
        FilmOptions top;
        top.mp4 = (out / "generalist_barn_hardest.mp4").string();
        top.last_png = (out / "generalist_barn_hardest.png").string();
        const auto ft = film(rec, top);
        std::ostringstream v;
        v << "## Film\n\nThe greedy `" << film_policy->name << "` policy of seed " << film_policy->seed << " on `"
          << fs::path(best_world).filename().string() << "`, the hardest BARN world it solved with the Burger (closest "
          << "obstacle to the path " << md_fixed(best_wall, 3) << " m, tortuosity " << md_fixed(best_tort, 3)
          << "), test episode " << i << ": " << rec.steps() << " steps, outcome `" << rec.outcome
          << "`: [`generalist_barn_hardest.mp4`](generalist_barn_hardest.mp4) (top view; " << ft.frames << " frames, rendered with "
          << ft.gl << " in " << md_fixed(ft.seconds, 1) << " s).\n\n![last frame](generalist_barn_hardest.png)\n\n";
        film_md = v.str();
        break;
      }
    }
  }

  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::ostringstream md;
  md << "# Generalization to worlds no training run has seen\n\nWritten by `rlnav reproduce generalization` at git revision `"
     << git_revision() << "`: " << cmp.spec.seeds.size() << " seeds of each policy";
  if (!gs.planners.empty()) {
    md << ", the planners ";
    for (std::size_t i = 0; i < gs.planners.size(); ++i) md << (i ? ", " : "") << gs.planners[i];
  }
  md << "; greedy episodes (`rlnav eval`, the test set of seed 0), " << md_fixed(train_wall, 0) << " s before the evaluations and "
     << md_fixed(wall, 0) << " s in all, " << par << " jobs at a time. Suites: `" << fs::path(suites_file).filename().string()
     << "`. Intervals (95 %) span the bootstrap interval over seeds x worlds and Wilson's over the episodes.\n\n"
     << "## Training\n\n| policy | seeds | episodes | env steps | wall time per run (s) | CPU time per run (s) |\n|---|---|---|---|---|---|\n";
  for (const auto& n : names) {
    if (!training.count(n)) continue;
    const Training& t = training.at(n);
    md << "| " << n << " | " << t.cpu.size() << " | " << md_fixed(mean(t.episodes), 0) << " | " << md_fixed(mean(t.steps), 0) << " | "
       << md_fixed(mean(t.wall), 0) << " | " << md_fixed(mean(t.cpu), 0) << " |\n";
  }
  md << "\n## Results\n\nSuccess, collisions with walls and moving obstacles, time-outs, SPL (docs/metrics.md#spl) and the "
        "time ratio (successful episodes' time over the SPL reference at the robot's top speed, docs/metrics.md#time-ratio).\n\n"
     << tables.str();
  if (!gs.anchors.empty()) {
    md << "## Published numbers on BARN\n\nFrom BARN's README (`../shared/testdata/barn/README.md`), for a Clearpath Jackal "
          "(0.42 x 0.33 m, up to 2 m/s, a 270-degree lidar, no prior map). Our policies and planners drive a TurtleBot3 "
          "(the Burger at 0.22 m/s; the Waffle rows at 0.26 m/s, about the Jackal's width relative to BARN's 0.15 m cells) "
          "and are given the known map's A* route: these numbers are not our robot, speed or harness.\n\n"
          "| method | on | success |\n|---|---|---|\n";
    for (const auto& a : gs.anchors) md << "| " << a.method << " | " << a.on << " | " << pct(a.success) << " % |\n";
    md << "\n";
  }
  md << plot_md << film_md << "## Policies\n\n";
  for (const Variant& v : cmp.spec.variants) md << "- `" << v.name << "`: `" << fs::path(v.config).filename().string() << "` (" << v.what << ")\n";
  for (const auto& p : gs.planners) md << "- `" << p << "`: the classical planner (docs/planners.md) on the EKF pose and the lidar\n";
  if (o.episodes > 0) md << "\nEvery config ran with `--set train.episodes=" << o.episodes << "`.\n";
  write_file_atomic(out / "report.md", md.str());
  std::printf("report: %s\n", (out / "report.md").string().c_str());
  return 0;
}

}  // namespace rlnav::exp
