// The evaluations of `rlnav reproduce robustness` and `generalization`: a sweep's final
// checkpoints and the planners, each on worlds, in resumable child processes.
#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "core/fs.hpp"
#include "experiments/paper/reproduce.hpp"
#include "experiments/run/make.hpp"
#include "experiments/run/planner.hpp"
#include "experiments/run/report_json.hpp"
#include "experiments/run/run.hpp"
#include "experiments/study/manifest.hpp"

namespace rlnav::exp {

namespace fs = std::filesystem;

std::vector<StudyPolicy> study_policies(const std::string& out, const std::string& sub, const std::vector<std::string>& planners) {
  std::vector<StudyPolicy> policies;
  for (const Trial& t : read_sweep_trials(out)) {
    const std::string dir = (fs::path(out) / t.dir).string();
    if (RunDir(dir).state() != RunDir::State::Finished)
      throw std::runtime_error(dir + ": unfinished (no summary.json); run the same command again to continue it");
    policies.push_back({t.group, t.seed, RunDir(dir).checkpoint().string(), dir, dir + "/" + sub});
  }
  for (const auto& p : planners) policies.push_back({p, 0, "", "", (fs::path(out) / "planners" / p).string()});
  return policies;
}

std::string planner_of(const std::string& entry) { return entry.substr(0, entry.find('@')); }

std::vector<std::string> read_planner_list(const YamlReader& y, bool env_suffix) {
  std::vector<std::string> out;
  if (!y.has("planners")) return out;
  const YAML::Node p = y.raw("planners");
  if (!p.IsSequence()) y.fail("planners", "expected a list of planners");
  const auto& known = planner_names();
  for (std::size_t i = 0; i < p.size(); ++i) {
    const std::string e = p[i].IsScalar() ? p[i].Scalar() : "";
    const std::string n = env_suffix ? planner_of(e) : e;
    if (std::find(known.begin(), known.end(), n) == known.end()) {
      std::string list;
      for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
      throw InputError(y.where("planners", i) + ": expected one of the planners (" + list + ")" +
                       (env_suffix ? ", or NAME@VARIANT for the planner on a variant's env" : ""));
    }
    if (env_suffix && e.find('@') != std::string::npos && e.size() == n.size() + 1)
      throw InputError(y.where("planners", i) + ": '" + e + "' names no variant after '@'");
    if (std::find(out.begin(), out.end(), e) != out.end()) throw InputError(y.where("planners", i) + ": '" + e + "' is listed twice");
    out.push_back(e);
  }
  return out;
}

std::vector<std::string> read_world_files(const YamlReader& y, const std::string& key, const fs::path& base) {
  const YAML::Node ws = y.raw(key);
  if (!ws.IsSequence() || ws.size() == 0) y.fail(key, "expected a non-empty list of world files");
  std::vector<std::string> out;
  for (std::size_t i = 0; i < ws.size(); ++i) {
    if (!ws[i].IsScalar()) throw InputError(y.where(key, i) + ": expected a world file");
    const fs::path w = fs::path(ws[i].Scalar()).is_absolute() ? fs::path(ws[i].Scalar()) : base / ws[i].Scalar();
    if (!input_exists(w.string())) throw InputError(y.where(key, i) + ": file not found: " + w.lexically_normal().string());
    out.push_back(fs::absolute(w).lexically_normal().string());
  }
  return out;
}

namespace {
// An evaluation an earlier run of the study finished with what this one asks (a changed world
// list, episode count, start kind or perturbation is evaluated again, not taken for the old).
bool finished_eval(const std::string& file, int episodes, std::vector<std::string> worlds, bool random_pairs,
                   const Randomization& perturb) {
  std::error_code ec;
  if (!fs::exists(file, ec)) return false;
  try {
    const auto j = parse_json_input(read_text_file(file), file, "an evaluation");
    std::vector<std::string> got;
    for (const auto& w : j.at("per_world")) got.push_back(w.at("world").get<std::string>());
    for (auto& w : worlds) w = fs::absolute(w).lexically_normal().string();
    std::sort(worlds.begin(), worlds.end());
    worlds.erase(std::unique(worlds.begin(), worlds.end()), worlds.end());
    std::sort(got.begin(), got.end());
    return j.value("episodes", -1) == episodes * static_cast<int>(worlds.size()) && j.at("perturb") == perturb_json(perturb) &&
           j.at("random_pairs") == random_pairs && got == worlds;
  } catch (const std::exception&) {
    return false;
  }
}
}  // namespace

Job evaluation_job(const StudyPolicy& p, const std::string& label, const std::string& result, const std::vector<std::string>& worlds,
                   int episodes, bool random_pairs, const Randomization& perturb, const std::string& planner_config) {
  Job j;
  j.label = label;
  j.seed = p.seed;
  j.dir = result.substr(0, result.size() - fs::path(result).extension().string().size());
  j.truncate_log = true;
  j.skip = finished_eval(result, episodes, worlds, random_pairs, perturb);
  j.body = [p, worlds, episodes, random_pairs, perturb, result, planner_config](const volatile std::sig_atomic_t*) {
    const CheckpointEval e =
        p.checkpoint.empty()
            ? evaluate_planner(planner_of(p.name), planner_config, worlds, episodes, 0, random_pairs, {}, 0, perturb)
            : evaluate_checkpoint(p.checkpoint, worlds, episodes, 0, random_pairs, {}, 0, perturb);
    write_file_atomic(result,
                      eval_report(p.checkpoint.empty() ? "planner " + p.name : p.checkpoint, random_pairs, 0, e).dump() + "\n");
    return 0;
  };
  return j;
}

void run_evaluations(std::vector<Job>& jobs, int parallel) {
  const auto failed = run_jobs(jobs, parallel, "evaluations");
  if (failed.empty()) return;
  std::string msg = "evaluations failed:";
  for (const auto& f : failed) msg += "\n  " + f;
  throw std::runtime_error(msg);
}

}  // namespace rlnav::exp
