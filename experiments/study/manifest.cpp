#include "experiments/study/manifest.hpp"

#include <algorithm>
#include <filesystem>
#include <yaml-cpp/yaml.h>

#include "core/error.hpp"
#include "core/fs.hpp"
#include "experiments/run/results.hpp"
#include "core/serial.hpp"
#include "experiments/run/run_dir.hpp"

namespace rlnav::exp {

namespace fs = std::filesystem;

const char* to_string(TrialStatus s) {
  switch (s) {
    case TrialStatus::Pending: return "pending";
    case TrialStatus::Running: return "running";
    case TrialStatus::Done: return "done";
    case TrialStatus::Failed: return "failed";
    case TrialStatus::Interrupted: return "interrupted";
  }
  return "?";
}

bool parse_trial_status(const std::string& s, TrialStatus& out) {
  for (TrialStatus t : {TrialStatus::Pending, TrialStatus::Running, TrialStatus::Done, TrialStatus::Failed,
                        TrialStatus::Interrupted})
    if (s == to_string(t)) {
      out = t;
      return true;
    }
  return false;
}

namespace {

nlohmann::json to_json(const Manifest& m) {
  nlohmann::json j;
  j["format"] = "rlnav-sweep-manifest";
  j["version"] = 1;
  j["spec"] = m.spec;
  j["spec_hash"] = hex8(m.spec_hash >> 32) + hex8(m.spec_hash);
  for (const Entry& e : m.entries)
    j["trials"].push_back({{"id", e.t.id}, {"group", e.t.group}, {"config", e.t.config}, {"overrides", e.t.overrides},
                           {"seed", e.t.seed}, {"dir", e.t.dir}, {"status", to_string(e.status)}, {"attempts", e.attempts},
                           {"exit_status", e.exit_status}, {"panel", e.t.panel}, {"what", e.t.what}});
  return j;
}

}  // namespace

Manifest read_manifest(const std::string& dir) {
  const std::string file = dir + "/manifest.json";
  const nlohmann::json j = parse_json_input(read_text_file(file), file, "a sweep manifest");
  if (!j.is_object() || j.value("format", "") != "rlnav-sweep-manifest") throw InputError(file + ": not a sweep manifest");
  Manifest m;
  try {
    m.spec = j.value("spec", "");
    m.spec_hash = std::stoull(j.value("spec_hash", "0"), nullptr, 16);
    // at, not []: [] on a const json without the key is undefined (fuzz_manifest: a use after free).
    const nlohmann::json& trials = j.at("trials");
    if (!trials.is_array()) throw InputError(file + ": key 'trials': expected a list");
    for (const auto& t : trials) {
      Entry e;
      const auto& id = t.at("id");
      if (!id.is_number_integer() || id.get<long long>() != static_cast<long long>(m.entries.size()))
        throw InputError(file + ": trial " + std::to_string(m.entries.size()) + ": key 'id': " + id.dump() +
                         ", expected " + std::to_string(m.entries.size()));
      e.t.id = id.get<int>();
      e.t.group = t.at("group").get<std::string>();
      e.t.config = t.at("config").get<std::string>();
      e.t.overrides = t.at("overrides").get<std::vector<std::string>>();
      e.t.seed = t.at("seed").get<std::uint64_t>();
      e.t.dir = t.at("dir").get<std::string>();
      // A trial's folder lies under the sweep's trials/ (status and summaries read what is named here).
      const fs::path td = fs::path(e.t.dir).lexically_normal();
      if (td.is_absolute() || td.begin() == td.end() || *td.begin() != "trials" || td.string().find("..") != std::string::npos)
        throw InputError(file + ": trial " + std::to_string(e.t.id) + ": key 'dir': '" + e.t.dir + "' is not under trials/");
      e.t.panel = t.value("panel", "");
      e.t.what = t.value("what", "");
      if (!parse_trial_status(t.value("status", "pending"), e.status)) throw InputError(file + ": trial " + std::to_string(e.t.id) + ": unknown status");
      e.attempts = t.value("attempts", 0);
      e.exit_status = t.value("exit_status", -1);
      m.entries.push_back(std::move(e));
    }
  } catch (const nlohmann::json::exception& e) {
    throw InputError(file + ": not a sweep manifest (" + e.what() + ")");
  } catch (const std::logic_error& e) {  // stoull on a spec_hash that is not hex
    throw InputError(file + ": key 'spec_hash': not a hash (" + e.what() + ")");
  }
  return m;
}

void write_manifest(const std::string& dir, const Manifest& m) {
  write_file_atomic(fs::path(dir) / "manifest.json", to_json(m).dump(1) + "\n");
}


std::string expanded_yaml(const SweepSpec& s, const std::vector<Trial>& trials) {
  YAML::Node n;
  n["spec"] = s.file;
  n["random_seed"] = s.random_seed;
  n["max_attempts"] = s.max_attempts;
  for (const Trial& t : trials) {
    YAML::Node x;
    x["id"] = t.id;
    x["group"] = t.group;
    x["config"] = t.config;
    for (const auto& o : t.overrides) x["overrides"].push_back(o);
    x["seed"] = t.seed;
    x["dir"] = t.dir;
    n["trials"].push_back(x);
  }
  YAML::Emitter em;
  em << n;
  return std::string(em.c_str()) + "\n";
}

std::uint64_t trials_hash(const std::vector<Trial>& trials) {
  std::string key;
  for (const Trial& t : trials) {
    key += t.group + "|" + t.config + "|" + std::to_string(t.seed);
    for (const auto& o : t.overrides) key += "|" + o;
    key += "\n";
  }
  return hash64(key);
}

std::string status_file(const std::string& dir, int id) { return (fs::path(dir) / "status" / (std::to_string(id) + ".json")).string(); }

nlohmann::json read_status(const std::string& dir, int id) {
  std::error_code ec;
  const std::string f = status_file(dir, id);
  if (!fs::exists(f, ec)) return nlohmann::json::object();
  try {
    return parse_json_input(read_text_file(f), f, "a status file");
  } catch (const std::exception&) {
    return nlohmann::json::object();
  }
}


nlohmann::json read_status(const std::string& dir, int id);

TrialStatus trial_status(const std::string& dir, const Entry& e) {
  const RunDir run(fs::path(dir) / e.t.dir);
  const RunDir::State st = run.state();
  if (st == RunDir::State::Finished) return TrialStatus::Done;
  if (e.status == TrialStatus::Failed) return TrialStatus::Failed;
  // Written by Slurm array tasks, one file per trial (no shared manifest writes on a cluster).
  std::error_code ec;
  if (fs::exists(status_file(dir, e.t.id), ec)) {
    TrialStatus s = TrialStatus::Pending;
    if (parse_trial_status(read_status(dir, e.t.id).value("status", ""), s) &&
        (s == TrialStatus::Failed || s == TrialStatus::Running))
      return s;
  }
  if (st == RunDir::State::Started || e.status == TrialStatus::Interrupted) return TrialStatus::Interrupted;
  return TrialStatus::Pending;
}

void merge_status(const std::string& dir, Entry& e) {
  const nlohmann::json st = read_status(dir, e.t.id);
  if (st.contains("attempts") && st["attempts"].is_number_integer()) e.attempts = std::max(e.attempts, st["attempts"].get<int>());
  if (st.contains("exit_status") && st["exit_status"].is_number_integer()) e.exit_status = st["exit_status"].get<int>();
  TrialStatus s = TrialStatus::Pending;
  if (st.contains("status") && st["status"].is_string() && parse_trial_status(st["status"].get<std::string>(), s) &&
      s == TrialStatus::Failed)
    e.status = TrialStatus::Failed;
}

Manifest refresh_manifest(const std::string& dir) {
  Manifest m = read_manifest(dir);
  bool changed = false;
  for (Entry& e : m.entries) {
    const Entry was = e;
    merge_status(dir, e);
    e.status = trial_status(dir, e);
    if (e.status == TrialStatus::Done && e.exit_status < 0) e.exit_status = 0;
    changed |= e.status != was.status || e.attempts != was.attempts || e.exit_status != was.exit_status;
  }
  if (changed) write_manifest(dir, m);
  return m;
}

std::vector<Trial> read_sweep_trials(const std::string& dir) {
  std::vector<Trial> t;
  for (const Entry& e : read_manifest(dir).entries) t.push_back(e.t);
  return t;
}

}  // namespace rlnav::exp
