#include "experiments/sweep.hpp"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstring>

#include <chrono>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "core/error.hpp"
#include "core/text.hpp"
#include "core/fs.hpp"
#include "core/rng.hpp"
#include "core/serial.hpp"
#include "experiments/config.hpp"
#include "experiments/metrics.hpp"
#include "experiments/reproduce.hpp"
#include "experiments/run.hpp"
#include "experiments/stats.hpp"
#include "sim/world/yaml_reader.hpp"

extern char** environ;

namespace rlnav::exp {

namespace fs = std::filesystem;

namespace {

std::string yaml_text(const YAML::Node& n) {
  if (n.IsScalar()) return n.Scalar();
  YAML::Emitter em;
  em << YAML::Flow << n;
  return em.c_str();
}

// Folder-name friendly: letters, digits and ._-+= kept, anything else '_'.
std::string sanitize(const std::string& s) {
  std::string o;
  for (char c : s) o += (std::isalnum(static_cast<unsigned char>(c)) || std::string("._-+=").find(c) != std::string::npos) ? c : '_';
  return o;
}

std::string hex8(std::uint64_t h) {
  char b[20];
  std::snprintf(b, sizeof b, "%08llx", static_cast<unsigned long long>(h & 0xffffffffULL));
  return b;
}

std::string last_component(const std::string& key) {
  const auto d = key.rfind('.');
  return d == std::string::npos ? key : key.substr(d + 1);
}

struct Entry {
  Trial t;
  std::string status = "pending";
  int attempts = 0;
  int exit_status = -1;
};

struct Manifest {
  std::uint64_t spec_hash = 0;
  std::string spec;
  std::vector<Entry> entries;
};

nlohmann::json to_json(const Manifest& m) {
  nlohmann::json j;
  j["format"] = "rlnav-sweep-manifest";
  j["version"] = 1;
  j["spec"] = m.spec;
  j["spec_hash"] = hex8(m.spec_hash >> 32) + hex8(m.spec_hash);
  for (const Entry& e : m.entries)
    j["trials"].push_back({{"id", e.t.id}, {"group", e.t.group}, {"config", e.t.config}, {"overrides", e.t.overrides},
                           {"seed", e.t.seed}, {"dir", e.t.dir}, {"status", e.status}, {"attempts", e.attempts},
                           {"exit_status", e.exit_status}, {"panel", e.t.panel}, {"what", e.t.what}});
  return j;
}

Manifest read_manifest(const std::string& dir) {
  const std::string file = dir + "/manifest.json";
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(read_text_file(file));
  } catch (const nlohmann::json::exception& e) {
    throw InputError(file + ": not a sweep manifest (" + e.what() + ")");
  }
  if (j.value("format", "") != "rlnav-sweep-manifest") throw InputError(file + ": not a sweep manifest");
  Manifest m;
  m.spec = j.value("spec", "");
  m.spec_hash = std::stoull(j.value("spec_hash", "0"), nullptr, 16);
  for (const auto& t : j["trials"]) {
    Entry e;
    e.t.id = t.at("id").get<int>();
    e.t.group = t.at("group").get<std::string>();
    e.t.config = t.at("config").get<std::string>();
    e.t.overrides = t.at("overrides").get<std::vector<std::string>>();
    e.t.seed = t.at("seed").get<std::uint64_t>();
    e.t.dir = t.at("dir").get<std::string>();
    e.t.panel = t.value("panel", "");
    e.t.what = t.value("what", "");
    e.status = t.value("status", "pending");
    e.attempts = t.value("attempts", 0);
    e.exit_status = t.value("exit_status", -1);
    m.entries.push_back(std::move(e));
  }
  return m;
}

void write_manifest(const std::string& dir, const Manifest& m) {
  write_file_atomic(fs::path(dir) / "manifest.json", to_json(m).dump(1) + "\n");
}

// What identifies a sweep: the expanded trials (not the spec's wording).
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

std::string tail_lines(const std::string& file, int n) {
  std::error_code ec;
  if (!fs::exists(file, ec)) return "    (no log)\n";
  std::vector<std::string> lines;
  std::istringstream in(read_text_file(file));
  for (std::string l; std::getline(in, l);)
    if (!l.empty()) lines.push_back(l);
  std::string out;
  for (std::size_t k = lines.size() > static_cast<std::size_t>(n) ? lines.size() - static_cast<std::size_t>(n) : 0; k < lines.size(); ++k)
    out += "    " + lines[k] + "\n";
  return out;
}

}  // namespace

SweepSpec load_sweep_spec(const std::string& file) {
  YAML::Node root = load_yaml_file(file);
  if (!root.IsMap()) throw InputError(file + ": expected a mapping (configs, grid, variants, random, seeds)");
  YamlReader y(root, file);
  SweepSpec s;
  s.file = file;
  const fs::path base = fs::path(file).parent_path();
  auto config_file = [&](const std::string& name, const std::string& where) {
    fs::path p = name;
    if (p.is_relative()) p = base / p;
    p = fs::absolute(p).lexically_normal();
    if (!fs::is_regular_file(p)) throw InputError(where + ": file not found: " + p.string());
    return p.string();
  };
  if (y.has("configs")) {
    const YAML::Node cfgs = y.raw("configs");
    if (!cfgs.IsSequence() || cfgs.size() == 0) y.fail("configs", "expected a non-empty list of run configs");
    for (std::size_t i = 0; i < cfgs.size(); ++i) {
      if (!cfgs[i].IsScalar()) throw InputError(y.where("configs", i) + ": expected a file name");
      s.configs.push_back(config_file(cfgs[i].Scalar(), y.where("configs", i)));
    }
  }
  if (y.has("grid")) {
    if (!y.raw("grid").IsMap()) y.fail("grid", "expected a mapping of dotted keys to lists of values");
    const YamlReader g = y.child("grid");
    for (const auto& kv : y.raw("grid")) {
      const std::string key = kv.first.as<std::string>();
      const YAML::Node vals = g.raw(key);
      if (!vals.IsSequence() || vals.size() == 0) g.fail(key, "expected a non-empty list of values");
      std::vector<std::string> v;
      for (const auto& x : vals) v.push_back(yaml_text(x));
      s.grid.emplace_back(key, v);
    }
    g.finish();
  }
  if (y.has("variants")) {
    if (!y.raw("variants").IsMap()) y.fail("variants", "expected a mapping of names to {key: value} overrides");
    const YamlReader v = y.child("variants");
    for (const auto& kv : y.raw("variants")) {
      Variant var;
      var.name = kv.first.as<std::string>();
      const YAML::Node ovs = v.raw(var.name);
      if (sanitize(var.name) != var.name || var.name.empty())
        v.fail(var.name, "a variant name may hold letters, digits and ._-+= only");
      if (!ovs.IsMap()) v.fail(var.name, "expected a mapping of keys to values, or {config, set, what, panel}");
      // The long form names its own config; a dotted key is never `config`, `set`, `what` or `panel`.
      const bool long_form = ovs["config"] || ovs["set"];
      if (long_form) {
        const YamlReader lf = v.child(var.name);
        if (lf.has("config")) var.config = config_file(lf.get_string("config"), lf.where("config"));
        if (lf.has("set")) {
          if (!lf.raw("set").IsMap()) lf.fail("set", "expected a mapping of dotted keys to values");
          for (const auto& o : lf.raw("set")) var.overrides.push_back(o.first.as<std::string>() + "=" + yaml_text(o.second));
        }
        var.what = lf.get_string("what", "");
        var.panel = lf.get_string("panel", "");
        lf.finish();
      } else {
        for (const auto& o : ovs) var.overrides.push_back(o.first.as<std::string>() + "=" + yaml_text(o.second));
      }
      s.variants.push_back(var);
    }
    v.finish();
  }
  bool every_variant_has_config = !s.variants.empty();
  for (const Variant& var : s.variants) every_variant_has_config &= !var.config.empty();
  if (s.configs.empty() && !every_variant_has_config)
    y.fail("configs", "missing: needed unless every variant names its own config");
  if (y.has("random")) {
    const YamlReader r = y.child("random");
    const long long n = r.get_int("samples");
    if (n < 1 || n > 100000) r.fail("samples", "must be in 1..100000");
    s.random_samples = static_cast<int>(n);
    const long long seed = r.get_int("seed", 0);
    if (seed < 0) r.fail("seed", "must be >= 0");
    s.random_seed = static_cast<std::uint64_t>(seed);
    const YAML::Node ps = r.raw("params");
    if (!ps.IsMap() || ps.size() == 0) r.fail("params", "expected a mapping of keys to {uniform|log_uniform: [lo, hi]} or {choice: [...]}");
    const YamlReader pr = r.child("params");
    for (const auto& kv : ps) {
      RandomParam p;
      p.key = kv.first.as<std::string>();
      pr.raw(p.key);
      const std::string where = pr.where(p.key);
      if (!kv.second.IsMap() || kv.second.size() != 1)
        throw InputError(where + ": expected one of uniform: [lo, hi], log_uniform: [lo, hi], choice: [values]");
      const std::string kind = kv.second.begin()->first.as<std::string>();
      const YAML::Node arg = kv.second.begin()->second;
      if (kind == "choice") {
        p.kind = RandomParam::Kind::Choice;
        if (!arg.IsSequence() || arg.size() == 0) throw InputError(where + ".choice: expected a non-empty list");
        for (const auto& c : arg) p.choices.push_back(yaml_text(c));
      } else if (kind == "uniform" || kind == "log_uniform") {
        p.kind = kind == "uniform" ? RandomParam::Kind::Uniform : RandomParam::Kind::LogUniform;
        if (!arg.IsSequence() || arg.size() != 2) throw InputError(where + "." + kind + ": expected [lo, hi]");
        try {
          p.lo = arg[0].as<double>();
          p.hi = arg[1].as<double>();
        } catch (const YAML::Exception&) {
          throw InputError(where + "." + kind + ": expected two numbers");
        }
        if (!std::isfinite(p.lo) || !std::isfinite(p.hi) || !(p.lo < p.hi))
          throw InputError(where + "." + kind + ": expected finite lo < hi");
        if (p.kind == RandomParam::Kind::LogUniform && p.lo <= 0) throw InputError(where + ".log_uniform: lo must be > 0");
      } else {
        throw InputError(where + ": unknown distribution '" + kind + "' (uniform, log_uniform or choice)");
      }
      s.random.push_back(p);
    }
    pr.finish();
    r.finish();
  }
  const YAML::Node seeds = y.raw("seeds");
  if (seeds.IsSequence()) {
    for (std::size_t i = 0; i < seeds.size(); ++i) {
      std::uint64_t v = 0;
      if (!seeds[i].IsScalar() || !parse_uint64(seeds[i].Scalar(), v))
        throw InputError(y.where("seeds", i) + ": expected an integer in 0..18446744073709551615");
      s.seeds.push_back(v);
    }
  } else if (seeds.IsMap()) {
    const YamlReader sr = y.child("seeds");
    const long long n = sr.get_int("count");
    if (n < 1 || n > 100000) sr.fail("count", "must be in 1..100000");
    for (long long k = 0; k < n; ++k) s.seeds.push_back(static_cast<std::uint64_t>(k));
    sr.finish();
  }
  if (s.seeds.empty()) y.fail("seeds", "expected a list of seeds or {count: N}");
  if (std::set<std::uint64_t>(s.seeds.begin(), s.seeds.end()).size() != s.seeds.size()) y.fail("seeds", "has duplicates");
  if (y.has("slurm")) {
    const YamlReader sl = y.child("slurm");
    SlurmConfig& c = s.slurm;
    c.time = sl.get_string("time", c.time);
    c.cpus_per_task = static_cast<int>(sl.get_int("cpus_per_task", c.cpus_per_task));
    if (c.cpus_per_task < 1 || c.cpus_per_task > 1024) sl.fail("cpus_per_task", "must be in 1..1024");
    c.mem = sl.get_string("mem", c.mem);
    c.partition = sl.get_string("partition", c.partition);
    c.account = sl.get_string("account", c.account);
    c.qos = sl.get_string("qos", c.qos);
    c.pack = static_cast<int>(sl.get_int("pack", c.pack));
    if (c.pack < 1 || c.pack > 100000) sl.fail("pack", "must be in 1..100000");
    c.signal_s = static_cast<int>(sl.get_int("signal_s", c.signal_s));
    if (c.signal_s < 0 || c.signal_s > 65535) sl.fail("signal_s", "must be in 0..65535 seconds");
    if (sl.has("extra")) {
      const YAML::Node ex = sl.raw("extra");
      if (!ex.IsSequence()) sl.fail("extra", "expected a list of sbatch option lines");
      for (const auto& l : ex) {
        const std::string line = l.Scalar();
        if (line.find('\n') != std::string::npos) sl.fail("extra", "one option per line");
        c.extra.push_back(line);
      }
    }
    for (const std::string* v : {&c.time, &c.mem, &c.partition, &c.account, &c.qos})
      if (v->find_first_of("\n\r") != std::string::npos) sl.fail("slurm", "values must be single lines");
    sl.finish();
  }
  const long long a = y.get_int("max_attempts", s.max_attempts);
  if (a < 1 || a > 100) y.fail("max_attempts", "must be in 1..100");
  s.max_attempts = static_cast<int>(a);
  y.finish();
  return s;
}

std::vector<Trial> expand(const SweepSpec& s) {
  // The grid's points: the cartesian product, the first key varying slowest.
  std::vector<std::vector<std::pair<std::string, std::string>>> points{{}};
  for (const auto& [key, vals] : s.grid) {
    std::vector<std::vector<std::pair<std::string, std::string>>> next;
    for (const auto& p : points)
      for (const auto& v : vals) {
        auto q = p;
        q.emplace_back(key, v);
        next.push_back(q);
      }
    points = next;
  }
  // Random samples: drawn once, in order, from their own recorded seed.
  std::vector<std::vector<std::pair<std::string, std::string>>> samples;
  Rng rng(s.random_seed, "sweep.random");
  for (int k = 0; k < s.random_samples; ++k) {
    std::vector<std::pair<std::string, std::string>> draw;
    for (const RandomParam& p : s.random) {
      std::string v;
      switch (p.kind) {
        case RandomParam::Kind::Uniform: v = shortest_text(rng.uniform(p.lo, p.hi)); break;
        case RandomParam::Kind::LogUniform: v = shortest_text(std::exp(rng.uniform(std::log(p.lo), std::log(p.hi)))); break;
        case RandomParam::Kind::Choice: v = p.choices[rng.below(p.choices.size())]; break;
      }
      draw.emplace_back(p.key, v);
    }
    samples.push_back(draw);
  }
  std::vector<Variant> variants;
  for (const Variant& v : s.variants)
    if (v.config.empty()) variants.push_back(v);
  if (variants.empty()) variants.push_back({});
  struct Base {
    std::string config;
    Variant v;
  };
  std::vector<Base> bases;  // configs x variants without a config, then the variants with one
  for (const auto& cfg : s.configs)
    for (const Variant& v : variants) bases.push_back({cfg, v});
  for (const Variant& v : s.variants)
    if (!v.config.empty()) bases.push_back({v.config, v});
  std::vector<Trial> out;
  std::map<std::string, int> names;
  struct Group {
    std::string config, name, panel, what;
    std::vector<std::string> overrides;
  };
  std::vector<Group> groups;
  for (const Base& base : bases)
    for (const auto& pt : points)
      for (int k = 0; k < std::max(1, s.random_samples); ++k) {
        Group g;
        g.config = base.config;
        g.panel = base.v.panel;
        g.what = base.v.what;
        g.overrides = base.v.overrides;
        // A variant with its own config is named by itself alone.
        if (!base.v.config.empty()) g.name = base.v.name;
        else g.name = fs::path(base.config).stem().string() + (base.v.name.empty() ? "" : "__" + base.v.name);
        for (const auto& [key, v] : pt) {
          g.overrides.push_back(key + "=" + v);
          g.name += "__" + last_component(key) + "=" + sanitize(v);
        }
        if (s.random_samples > 0) {
          for (const auto& [key, v] : samples[static_cast<std::size_t>(k)]) g.overrides.push_back(key + "=" + v);
          char b[16];
          std::snprintf(b, sizeof b, "__r%03d", k);
          g.name += b;
        }
        groups.push_back(g);
      }
  // Long or clashing names keep a readable start and a stable hash of the whole configuration.
  for (auto& g : groups) ++names[g.name];
  for (auto& g : groups) {
    std::string full = g.config;
    for (const auto& o : g.overrides) full += "|" + o;
    if (g.name.size() > 80 || names[g.name] > 1) g.name = g.name.substr(0, 60) + "__h" + hex8(hash64(full));
  }
  int id = 0;
  for (const auto& g : groups)
    for (std::uint64_t seed : s.seeds) {
      Trial t;
      t.id = id++;
      t.group = g.name;
      t.panel = g.panel;
      t.what = g.what;
      t.config = g.config;
      t.overrides = g.overrides;
      t.seed = seed;
      t.dir = "trials/" + g.name + "/seed" + std::to_string(seed);
      out.push_back(t);
    }
  return out;
}

namespace {

nlohmann::json read_status(const std::string& dir, int id);

std::string trial_status(const std::string& dir, const Entry& e) {
  std::error_code ec;
  const fs::path d = fs::path(dir) / e.t.dir;
  if (fs::exists(d / "summary.json", ec)) return "done";
  if (e.status == "failed") return "failed";
  // Written by Slurm array tasks, one file per trial (no shared manifest writes on a cluster).
  if (fs::exists(fs::path(dir) / "status" / (std::to_string(e.t.id) + ".json"), ec)) {
    const std::string s = read_status(dir, e.t.id).value("status", "");
    if (s == "failed" || s == "running") return s;
  }
  if (fs::exists(d / "checkpoint.bin", ec) || e.status == "interrupted") return "interrupted";
  return "pending";
}

}  // namespace

namespace {

// A word for sh: single-quoted, any ' spelled '\''. Nothing from the user reaches a shell
// unquoted.
std::string sh_quote(const std::string& s) {
  std::string o = "'";
  for (char c : s) o += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return o + "'";
}

std::string self_exe(const SweepOptions& o) { return fs::absolute(o.rlnav_exe).string(); }

// The binary the array tasks run: a copy in the sweep folder named by its content hash, so a
// rebuild while tasks wait in the queue cannot break them or change their results, and every
// task of a submission runs the same code.
std::string snapshot_exe(const std::string& dir, const SweepOptions& o) {
  const std::string exe = self_exe(o);
  const std::string bytes = read_text_file(exe, kMaxCheckpointBytes);
  const fs::path copy = fs::path(dir) / "slurm" / ("rlnav-" + hex8(hash64(bytes) >> 32) + hex8(hash64(bytes)));
  std::error_code ec;
  if (!fs::exists(copy, ec)) {
    write_file_atomic(copy, bytes);
    fs::permissions(copy, fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec | fs::perms::others_read |
                              fs::perms::others_exec, ec);
    if (ec) throw std::runtime_error(copy.string() + ": cannot make executable (" + ec.message() + ")");
  }
  return copy.string();
}

std::string sbatch_script(const std::string& dir, const SlurmConfig& c, const SweepOptions& o, const std::string& tasks,
                          std::size_t n_tasks, const std::string& exe) {
  const int par = o.jobs > 0 ? o.jobs : static_cast<int>(n_tasks);
  std::ostringstream s;
  s << "#!/bin/sh\n";
  s << "#SBATCH --job-name=rlnav-sweep\n";
  s << "#SBATCH --array=0-" << (n_tasks == 0 ? 0 : n_tasks - 1) << "%" << std::max(1, par) << "\n";
  s << "#SBATCH --output=" << dir << "/logs/%A_%a.out\n";
  s << "#SBATCH --cpus-per-task=" << c.cpus_per_task << "\n";
  if (!c.time.empty()) s << "#SBATCH --time=" << c.time << "\n";
  if (!c.mem.empty()) s << "#SBATCH --mem=" << c.mem << "\n";
  if (!c.partition.empty()) s << "#SBATCH --partition=" << c.partition << "\n";
  if (!c.account.empty()) s << "#SBATCH --account=" << c.account << "\n";
  if (!c.qos.empty()) s << "#SBATCH --qos=" << c.qos << "\n";
  // SIGUSR1 to the task (this shell execs rlnav) before the time limit: checkpoint, requeue.
  if (c.signal_s > 0) s << "#SBATCH --signal=B:USR1@" << c.signal_s << "\n";
  s << "#SBATCH --requeue\n";
  for (const auto& l : c.extra) s << (l.rfind("#SBATCH", 0) == 0 ? l : "#SBATCH " + l) << "\n";
  s << "# Each array task runs its trials with --resume semantics: a requeued or resubmitted task continues.\n";
  s << "exec " << sh_quote(exe) << " sweep run-task " << sh_quote(dir) << " --tasks " << sh_quote(tasks)
    << " --index \"$SLURM_ARRAY_TASK_ID\"\n";
  return s.str();
}

// Runs a program (no shell) and returns its stdout; throws with its output when it fails.
std::string capture(const std::vector<std::string>& argv) {
  int fds[2];
  if (::pipe(fds) != 0) throw std::runtime_error("pipe failed");
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, fds[1], 1);
  posix_spawn_file_actions_adddup2(&fa, fds[1], 2);
  posix_spawn_file_actions_addclose(&fa, fds[0]);
  std::vector<char*> av;
  std::vector<std::string> args = argv;
  for (auto& a : args) av.push_back(a.data());
  av.push_back(nullptr);
  pid_t pid;
  const int rc = posix_spawnp(&pid, av[0], &fa, nullptr, av.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  ::close(fds[1]);
  if (rc != 0) {
    ::close(fds[0]);
    throw InputError(argv[0] + ": cannot run (" + std::strerror(rc) + "); is Slurm installed and SLURM_CONF set?");
  }
  std::string out;
  char buf[4096];
  for (ssize_t n; (n = ::read(fds[0], buf, sizeof buf)) > 0;) out.append(buf, static_cast<std::size_t>(n));
  ::close(fds[0]);
  int st = 0;
  ::waitpid(pid, &st, 0);
  if (!WIFEXITED(st) || WEXITSTATUS(st) != 0) throw std::runtime_error(argv[0] + " failed: " + out);
  return out;
}

std::string status_file(const std::string& dir, int id) { return (fs::path(dir) / "status" / (std::to_string(id) + ".json")).string(); }

nlohmann::json read_status(const std::string& dir, int id) {
  std::error_code ec;
  const std::string f = status_file(dir, id);
  if (!fs::exists(f, ec)) return nlohmann::json::object();
  try {
    return nlohmann::json::parse(read_text_file(f));
  } catch (const std::exception&) {
    return nlohmann::json::object();
  }
}

int submit_slurm(const std::string& out, const SweepSpec& spec, Manifest& m, const SweepOptions& o, const std::string& exe) {
  (void)exe;
  const SlurmConfig& c = o.slurm_set ? o.slurm : spec.slurm;
  const std::string dir = fs::absolute(out).lexically_normal().string();
  std::vector<int> todo;
  for (Entry& e : m.entries) {
    const nlohmann::json st = read_status(dir, e.t.id);
    e.attempts = std::max(e.attempts, st.value("attempts", 0));
    if (st.value("status", "") == "failed") e.status = "failed";
    const std::string now = trial_status(dir, e);
    if (now == "done") continue;
    if (now == "failed" && (!o.retry_failed || e.attempts >= spec.max_attempts)) continue;
    if (now == "failed") {
      e.status = "pending";  // a retry: the task sees it as not failed
      fs::remove(status_file(dir, e.t.id));
    }
    todo.push_back(e.t.id);
  }
  write_manifest(dir, m);
  if (todo.empty()) {
    summarize_sweep(dir);
    std::printf("sweep: nothing to submit: every trial is done (or failed; --retry-failed reruns those)\n");
    return 0;
  }
  std::error_code ec;
  fs::create_directories(fs::path(dir) / "slurm", ec);
  fs::create_directories(fs::path(dir) / "status", ec);
  int k = 0;
  while (fs::exists(fs::path(dir) / "slurm" / ("submit_" + std::to_string(k) + ".tasks"), ec)) ++k;
  const std::string base = (fs::path(dir) / "slurm" / ("submit_" + std::to_string(k))).string();
  std::ostringstream tasks;
  std::size_t n_tasks = 0;
  for (std::size_t i = 0; i < todo.size(); i += static_cast<std::size_t>(c.pack), ++n_tasks) {
    for (std::size_t j = i; j < std::min(todo.size(), i + static_cast<std::size_t>(c.pack)); ++j) tasks << (j > i ? " " : "") << todo[j];
    tasks << "\n";
  }
  write_file_atomic(base + ".tasks", tasks.str());
  const std::string task_exe = snapshot_exe(dir, o);
  write_file_atomic(base + ".sbatch", sbatch_script(dir, c, o, base + ".tasks", n_tasks, task_exe));
  const std::string summary =
      "#!/bin/sh\n#SBATCH --job-name=rlnav-sweep-summary\n#SBATCH --output=" + dir + "/logs/%j_summary.out\n" +
      (c.partition.empty() ? "" : "#SBATCH --partition=" + c.partition + "\n") +
      (c.account.empty() ? "" : "#SBATCH --account=" + c.account + "\n") + "exec " + sh_quote(task_exe) +
      " sweep summarize " + sh_quote(dir) + "\n";
  write_file_atomic(base + ".summary.sbatch", summary);
  auto job_id = [](std::string s) {
    while (!s.empty() && (s.back() == '\n' || s.back() == '\r')) s.pop_back();
    return s.substr(0, s.find(';'));
  };
  const std::string job = job_id(capture({"sbatch", "--parsable", base + ".sbatch"}));
  const std::string sum = job_id(capture({"sbatch", "--parsable", "--dependency=afterany:" + job, base + ".summary.sbatch"}));
  nlohmann::json rec = {{"array_job", job}, {"summary_job", sum}, {"tasks", base + ".tasks"}, {"trials", todo}};
  std::ofstream(fs::path(dir) / "slurm" / "jobs.jsonl", std::ios::app) << rec.dump() << "\n";
  std::printf("sweep: submitted array job %s (%zu tasks for %zu trials) and summary job %s; follow it with: rlnav sweep status %s\n",
              job.c_str(), n_tasks, todo.size(), sum.c_str(), out.c_str());
  return 0;
}

}  // namespace

int run_sweep_task(const std::string& dir, const std::string& tasks_file, int index, const volatile std::sig_atomic_t* stop) {
  const Manifest m = read_manifest(dir);
  std::istringstream in(read_text_file(tasks_file));
  std::string line;
  for (int k = 0; std::getline(in, line); ++k)
    if (k == index) break;
  if (index < 0 || line.empty()) throw InputError(tasks_file + ": no task " + std::to_string(index));
  std::istringstream ids(line);
  int worst = 0;
  std::error_code ec;
  fs::create_directories(fs::path(dir) / "status", ec);
  for (int id; ids >> id;) {
    if (id < 0 || static_cast<std::size_t>(id) >= m.entries.size()) throw InputError(tasks_file + ": no trial " + std::to_string(id));
    const Entry& e = m.entries[static_cast<std::size_t>(id)];
    const fs::path d = fs::path(dir) / e.t.dir;
    nlohmann::json st = read_status(dir, id);
    if (fs::exists(d / "summary.json", ec)) continue;
    st["attempts"] = st.value("attempts", 0) + 1;
    st["status"] = "running";
    if (const char* j = std::getenv("SLURM_ARRAY_JOB_ID")) st["slurm_job"] = std::string(j) + "_" + std::to_string(index);
    write_file_atomic(status_file(dir, id), st.dump() + "\n");
    RunOptions o;
    o.quiet = true;
    o.stop = stop;
    o.out_dir = d.string();
    RunResult r;
    try {
      std::fprintf(stderr, "trial %d: %s\n", id, e.t.dir.c_str());
      if (fs::exists(d / "checkpoint.bin", ec)) {
        r = resume_training(d.string(), {}, o);
      } else {
        std::vector<std::string> ov = e.t.overrides;
        ov.push_back("seed=" + std::to_string(e.t.seed));
        fs::create_directories(d.parent_path(), ec);
        r = run_training(load_run_config(e.t.config, ov), o);
      }
    } catch (const std::exception& ex) {
      std::fprintf(stderr, "trial %d failed: %s\n", id, ex.what());
      st["status"] = "failed";
      st["exit_status"] = dynamic_cast<const InputError*>(&ex) ? 2 : 1;
      write_file_atomic(status_file(dir, id), st.dump() + "\n");
      worst = std::max(worst, 1);
      continue;
    }
    if (r.interrupted) {
      st["status"] = "interrupted";
      write_file_atomic(status_file(dir, id), st.dump() + "\n");
      if (r.interrupted == SIGUSR1) {
        // The time-limit warning: requeue this array task; it resumes from the checkpoint.
        const char* job = std::getenv("SLURM_ARRAY_JOB_ID");
        const char* task = std::getenv("SLURM_ARRAY_TASK_ID");
        if (job && task) capture({"scontrol", "requeue", std::string(job) + "_" + task});
        std::fprintf(stderr, "trial %d: checkpointed at %s and requeued\n", id, r.stopped_at.c_str());
        return 0;
      }
      return 128 + r.interrupted;
    }
    st["status"] = "done";
    st["exit_status"] = 0;
    write_file_atomic(status_file(dir, id), st.dump() + "\n");
  }
  return worst;
}

int run_sweep(const std::string& spec_file, const SweepOptions& o) { return run_sweep(load_sweep_spec(spec_file), o); }

int run_sweep(const SweepSpec& spec, const SweepOptions& o) {
  const std::string& spec_file = spec.file;
  const std::vector<Trial> trials = expand(spec);
  // Every configuration must load before anything runs: a bad key fails the sweep at once.
  std::set<std::string> checked;
  for (const Trial& t : trials) {
    if (!checked.insert(t.group).second) continue;
    std::vector<std::string> ov = t.overrides;
    ov.push_back("seed=" + std::to_string(t.seed));
    try {
      load_run_config(t.config, ov);
    } catch (const InputError& e) {
      throw InputError(spec_file + ": trial " + t.group + ": " + e.what());
    }
  }
  const std::string out = o.out.empty() ? "sweeps/" + fs::path(spec_file).stem().string() : o.out;
  const std::uint64_t h = trials_hash(trials);
  std::error_code ec;
  Manifest m;
  const bool existing = fs::exists(fs::path(out) / "manifest.json", ec);
  if (existing) {
    m = read_manifest(out);
    if (m.spec_hash != h)
      throw InputError(out + ": holds another sweep (its manifest's trials differ from " + spec_file +
                       "'s); choose another --out (results are never deleted)");
  } else {
    if (fs::exists(out, ec) && !fs::is_empty(out, ec))
      throw InputError(out + ": exists and is not a sweep folder (no manifest.json); choose another --out");
    m.spec_hash = h;
    m.spec = fs::absolute(spec_file).lexically_normal().string();
    for (const Trial& t : trials) m.entries.push_back(Entry{t});
  }
  if (o.dry_run && o.backend == "slurm") {
    std::vector<int> todo;
    for (const Entry& e : m.entries)
      if (trial_status(out, e) != "done") todo.push_back(e.t.id);
    const SlurmConfig& sc = o.slurm_set ? o.slurm : spec.slurm;
    std::printf("# %zu trials to run in %zu array tasks; the script sbatch would get:\n%s", todo.size(),
                (todo.size() + static_cast<std::size_t>(sc.pack) - 1) / static_cast<std::size_t>(sc.pack),
                sbatch_script(fs::absolute(out).string(), sc, o, "<tasks file>",
                              (todo.size() + static_cast<std::size_t>(sc.pack) - 1) / static_cast<std::size_t>(sc.pack),
                              fs::absolute(out).string() + "/slurm/rlnav-<content hash>")
                    .c_str());
    return 0;
  }
  if (o.dry_run) {
    std::printf("%zu trials (%zu configurations x %zu seeds) into %s\n", trials.size(), checked.size(), spec.seeds.size(),
                out.c_str());
    for (const Entry& e : m.entries) {
      std::string ov;
      for (const auto& x : e.t.overrides) ov += " --set " + x;
      std::printf("%4d  %-9s %s  seed %llu:%s\n", e.t.id, existing ? trial_status(out, e).c_str() : "pending",
                  e.t.dir.c_str(), static_cast<unsigned long long>(e.t.seed), ov.c_str());
    }
    return 0;
  }
  fs::create_directories(fs::path(out) / "logs", ec);
  if (ec) throw InputError(out + ": cannot create (" + ec.message() + ")");
  const DirLock lock(out, ".rlnav-sweep.lock", "sweep folder");
  write_file_atomic(fs::path(out) / "spec.expanded.yaml", expanded_yaml(spec, trials));
  write_manifest(out, m);

  const std::string& exe = o.rlnav_exe;
  if (exe.empty() || !fs::exists(exe)) throw std::runtime_error("the rlnav executable to run was not found: '" + exe + "'");
  if (o.backend == "slurm") return submit_slurm(out, spec, m, o, exe);
  std::vector<Job> jobs;
  std::vector<std::size_t> entry_of;
  for (std::size_t k = 0; k < m.entries.size(); ++k) {
    Entry& e = m.entries[k];
    const std::string st = trial_status(out, e);
    const fs::path d = fs::path(out) / e.t.dir;
    Job j;
    j.label = e.t.group;
    j.seed = static_cast<int>(e.t.seed);
    j.dir = d.string();
    j.log = (fs::path(out) / "logs" / (e.t.group + "__seed" + std::to_string(e.t.seed) + ".log")).string();
    if (st == "done") {
      e.status = "done";
      j.skip = true;
    } else if (st == "failed" && (!o.retry_failed || e.attempts >= spec.max_attempts)) {
      j.skip = true;
    } else if (fs::exists(d / "checkpoint.bin", ec)) {
      j.argv = {exe, "run", "--resume", d.string(), "--quiet"};
    } else {
      move_aside_unstarted(j.dir);
      fs::create_directories(d.parent_path(), ec);
      j.argv = {exe, "run", e.t.config, "--seed", std::to_string(e.t.seed), "--out", d.string(), "--quiet"};
      for (const auto& ov : e.t.overrides) j.argv.insert(j.argv.end(), {"--set", ov});
    }
    jobs.push_back(std::move(j));
    entry_of.push_back(k);
  }
  write_manifest(out, m);
  const int par = o.jobs > 0 ? o.jobs : std::max(1, static_cast<int>(::sysconf(_SC_NPROCESSORS_ONLN)));
  std::fprintf(stderr, "sweep: %zu trials, %d at a time, into %s\n", jobs.size(), par, out.c_str());
  run_jobs(jobs, par, "sweep", [&](const Job& j) {
    Entry& e = m.entries[entry_of[static_cast<std::size_t>(&j - jobs.data())]];
    if (j.running) {
      e.status = "running";
      ++e.attempts;
    } else {
      e.exit_status = j.exit_status;
      // Killed or signalled (pre-emption, a node lost, SIGTERM at a time limit): interrupted,
      // resumed by the next --resume; an error exit is a failure, rerun only by --retry-failed.
      e.status = j.exit_status == 0 ? "done" : j.exit_status >= 128 ? "interrupted" : "failed";
    }
    write_manifest(out, m);
  });
  summarize_sweep(out);
  std::vector<const Entry*> failed;
  for (const Entry& e : m.entries)
    if (e.status != "done") failed.push_back(&e);
  if (failed.empty()) {
    std::printf("sweep: %zu trials done; summary in %s/summary.md\n", m.entries.size(), out.c_str());
    return 0;
  }
  std::fprintf(stderr, "sweep: %zu of %zu trials did not finish:\n", failed.size(), m.entries.size());
  for (const Entry* e : failed) {
    const std::string log = (fs::path(out) / "logs" / (e->t.group + "__seed" + std::to_string(e->t.seed) + ".log")).string();
    std::fprintf(stderr, "  %s seed %llu: %s (exit %d, %d attempts), log %s\n%s", e->t.group.c_str(),
                 static_cast<unsigned long long>(e->t.seed), e->status.c_str(), e->exit_status, e->attempts, log.c_str(),
                 tail_lines(log, 5).c_str());
  }
  std::fprintf(stderr, "continue with --resume%s\n", o.retry_failed ? "" : " (failed trials: --retry-failed)");
  return 1;
}

void summarize_sweep(const std::string& dir) {
  const Manifest m = read_manifest(dir);
  struct Run {
    const Entry* e = nullptr;
    RunMetrics metrics;
    double wall = NAN, sps = NAN;
    bool done = false;
    std::vector<EpisodeRow> rows;
  };
  std::vector<Run> runs;
  std::vector<std::string> order;
  std::map<std::string, std::vector<const Run*>> by_group;
  for (const Entry& e : m.entries) {
    Run r;
    r.e = &e;
    const fs::path d = fs::path(dir) / e.t.dir;
    std::error_code ec;
    if (fs::exists(d / "summary.json", ec)) {
      const auto j = nlohmann::json::parse(read_text_file(d / "summary.json"));
      r.rows = read_episodes((d / "episodes.csv").string());
      r.metrics = compute_metrics(r.rows, j.at("reference_length_m").get<double>());
      r.wall = j.value("wall_time_s", NAN);
      r.sps = j.value("steps_per_second", NAN);
      r.done = true;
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
    const std::string st = trial_status(dir, *r.e);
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
        "Agarwal et al. 2021). `episodes_to_converge` is the budget where a seed never converged.\n\n"
     << "| configuration | seeds done | converged | success mean [95% CI] | success IQM [95% CI] | episodes to converge IQM "
        "[95% CI] | path ratio IQM | return IQM |\n|---|---|---|---|---|---|---|---|\n";
  std::uint64_t bseed = 1;
  auto mdn = [](double v) { return md_number(v, "%.6g"); };
  auto fmt = [&](const Interval& i) { return mdn(i.point) + " [" + mdn(i.lo) + ", " + mdn(i.hi) + "]"; };
  std::map<std::string, std::vector<double>> success;
  for (const auto& g : order) {
    const auto& rs = by_group[g];
    int total = 0, conv = 0;
    for (const Run& r : runs) total += r.e->t.group == g;
    for (const Run* r : rs) conv += r->metrics.converged;
    sc << g << "," << total << "," << rs.size() << "," << conv;
    std::vector<Interval> iq;
    for (const Metric& mt : metrics) {
      std::vector<double> v;
      for (const Run* r : rs)
        if (std::isfinite(mt.get(*r))) v.push_back(mt.get(*r));
      if (std::string(mt.name) == "final_success") success[g] = v;
      const Interval a = stratified_bootstrap({v}, mean, ++bseed), b = stratified_bootstrap({v}, iqm, ++bseed);
      sc << "," << num(a.point) << "," << num(a.lo) << "," << num(a.hi) << "," << num(b.point) << "," << num(b.lo) << ","
         << num(b.hi);
      iq.push_back(b);
      if (std::string(mt.name) == "final_success") iq.push_back(a);
    }
    sc << "\n";
    md << "| " << g << " | " << rs.size() << "/" << total << " | " << conv << " | " << fmt(iq[1]) << " | " << fmt(iq[0])
       << " | " << fmt(iq[2]) << " | " << mdn(iq[3].point) << " | " << mdn(iq[4].point) << " |\n";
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
        md << fmt(probability_of_improvement({success[a]}, {success[b]}, ++bseed)) << " | ";
      }
      md << "\n";
    }
  }
  // Learning curves: per seed, greedy success over its last 10 evaluations and return over its
  // last 10 episodes; per configuration, their IQM across seeds with a 95% stratified-bootstrap
  // band (500 resamples) and the mean wall time, at every episode all its finished seeds reached.
  std::ostringstream cc;
  cc << "group,panel,episode,seeds,success_iqm,success_lo,success_hi,return_iqm,return_lo,return_hi,wall_time_s\n";
  for (const auto& g : order) {
    const auto& rs = by_group[g];
    if (rs.empty()) continue;
    std::size_t n = SIZE_MAX;
    for (const Run* r : rs) n = std::min(n, r->rows.size());
    std::vector<std::vector<double>> succ(rs.size()), ret(rs.size());
    for (std::size_t k = 0; k < rs.size(); ++k) {
      std::vector<int> evals;
      double rsum = 0;
      for (std::size_t i = 0; i < n; ++i) {
        const EpisodeRow& row = rs[k]->rows[i];
        if (row.evaluated) evals.push_back(row.eval_success);
        const std::size_t from = evals.size() > 10 ? evals.size() - 10 : 0;
        double es = 0;
        for (std::size_t q = from; q < evals.size(); ++q) es += evals[q];
        succ[k].push_back(evals.empty() ? 0.0 : es / static_cast<double>(evals.size() - from));
        rsum += row.ret - (i >= 10 ? rs[k]->rows[i - 10].ret : 0.0);
        ret[k].push_back(rsum / static_cast<double>(std::min<std::size_t>(i + 1, 10)));
      }
    }
    // At most about 200 points per curve.
    const std::size_t step = std::max<std::size_t>(1, n / 200);
    for (std::size_t i = step - 1; i < n; i += step) {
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
         << num(wall / static_cast<double>(rs.size())) << "\n";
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
  const std::string plot = std::string(RLNAV_SOURCE_DIR) + "/tools/plot_sweep.py";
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

std::vector<Trial> read_sweep_trials(const std::string& dir) {
  std::vector<Trial> t;
  for (const Entry& e : read_manifest(dir).entries) t.push_back(e.t);
  return t;
}

bool wait_for_slurm(const std::string& dir, double poll_s, const volatile std::sig_atomic_t* stop) {
  std::ifstream jobs(fs::path(dir) / "slurm" / "jobs.jsonl");
  std::string last;
  for (std::string l; std::getline(jobs, l);)
    if (!l.empty()) last = l;
  if (last.empty()) return true;  // nothing was submitted (every trial was done)
  const auto j = nlohmann::json::parse(last);
  const std::string ids = j.value("array_job", std::string()) + "," + j.value("summary_job", std::string());
  const Manifest m = read_manifest(dir);
  std::size_t shown = SIZE_MAX;
  const auto t0 = std::chrono::steady_clock::now();
  while (!(stop && *stop)) {
    const std::string q = capture({"squeue", "-h", "-j", ids, "-o", "%i"});
    std::size_t done = 0;
    for (const Entry& e : m.entries) done += trial_status(dir, e) == "done";
    if (done != shown) {
      const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      std::fprintf(stderr, "slurm jobs %s: %zu/%zu trials done, %.0fs waited\n", ids.c_str(), done, m.entries.size(), el);
      shown = done;
    }
    if (q.find_first_not_of(" \n") == std::string::npos) return true;
    for (int k = 0; k < static_cast<int>(poll_s * 10) && !(stop && *stop); ++k) ::usleep(100000);
  }
  return false;
}

int sweep_status(const std::string& dir) {
  std::error_code ec;
  if (!fs::exists(fs::path(dir) / "manifest.json", ec)) throw InputError(dir + ": not a sweep folder (no manifest.json)");
  const Manifest m = read_manifest(dir);
  std::map<std::string, int> count;
  std::printf("%4s  %-11s %-8s %s\n", "id", "status", "episodes", "trial");
  for (const Entry& e : m.entries) {
    std::string st = trial_status(dir, e);
    if (st != "done" && e.status == "running") st = "running?";  // the manifest says running; its driver may be gone
    ++count[st];
    long lines = 0;
    std::ifstream in(fs::path(dir) / e.t.dir / "episodes.csv");
    for (std::string l; std::getline(in, l);) ++lines;
    std::printf("%4d  %-11s %-8ld %s\n", e.t.id, st.c_str(), std::max(0L, lines - 1), e.t.dir.c_str());
  }
  std::printf("%zu trials:", m.entries.size());
  for (const auto& [k, n] : count) std::printf(" %d %s", n, k.c_str());
  std::printf("\n");
  // Slurm submissions: what the scheduler says of them now.
  std::ifstream jobs(fs::path(dir) / "slurm" / "jobs.jsonl");
  std::string ids;
  for (std::string l; std::getline(jobs, l);) {
    try {
      const auto j = nlohmann::json::parse(l);
      ids += (ids.empty() ? "" : ",") + j.value("array_job", std::string()) + "," + j.value("summary_job", std::string());
    } catch (const std::exception&) {
    }
  }
  if (!ids.empty()) {
    try {
      const std::string q = capture({"squeue", "-h", "-j", ids, "-o", "%i %T %M %R"});
      std::printf("slurm jobs %s: %s", ids.c_str(), q.empty() ? "none queued or running\n" : ("\n" + q).c_str());
    } catch (const std::exception& e) {
      std::printf("slurm jobs %s: squeue unavailable (%s)\n", ids.c_str(), e.what());
    }
  }
  return 0;
}

}  // namespace rlnav::exp
