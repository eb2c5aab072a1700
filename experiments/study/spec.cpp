#include "experiments/study/spec.hpp"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>

#include "core/error.hpp"
#include "core/fs.hpp"
#include "core/rng.hpp"
#include "core/serial.hpp"
#include "core/text.hpp"
#include "sim/world/yaml_reader.hpp"

namespace rlnav::exp {

namespace fs = std::filesystem;

namespace {

std::string yaml_text(const YAML::Node& n) {
  if (n.IsScalar()) return n.Scalar();
  YAML::Emitter em;
  em << YAML::Flow << n;
  return em.c_str();
}

// A mapping's key as text; a key that is not a scalar ("? [a]: 1") is refused where it is.
std::string key_text(const YAML::Node& k, const std::string& where) {
  if (!k.IsScalar()) throw InputError(where + ": a key must be plain text (line " + std::to_string(k.Mark().line + 1) + ")");
  return k.Scalar();
}

}  // namespace

std::vector<std::string> split_panels(const std::string& panel) {
  std::vector<std::string> out;
  for (std::size_t a = 0;;) {
    const std::size_t b = panel.find("; ", a);
    out.push_back(panel.substr(a, b == std::string::npos ? std::string::npos : b - a));
    if (b == std::string::npos) break;
    a = b + 2;
  }
  return out;
}

namespace {

std::string last_component(const std::string& key) {
  const auto d = key.rfind('.');
  return d == std::string::npos ? key : key.substr(d + 1);
}

}  // namespace

std::string sanitize_name(const std::string& s) {
  std::string o;
  for (char c : s) o += (std::isalnum(static_cast<unsigned char>(c)) || std::string("._-+=").find(c) != std::string::npos) ? c : '_';
  return o;
}

bool has_control_character(const std::string& s) {
  for (unsigned char c : s)
    if (c < 0x20 || c == 0x7f) return true;
  return false;
}

std::string hex8(std::uint64_t h) {
  char b[20];
  std::snprintf(b, sizeof b, "%08llx", static_cast<unsigned long long>(h & 0xffffffffULL));
  return b;
}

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
    if (!input_exists(p)) throw InputError(where + ": file not found: " + p.string());
    try {
      require_regular_file(p);  // a device or FIFO is named for what it is
    } catch (const InputError& e) {
      throw InputError(where + ": " + e.what());
    }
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
      const std::string key = key_text(kv.first, y.where("grid"));
      const YAML::Node vals = g.raw(key);
      if (!vals.IsSequence() || vals.size() == 0) g.fail(key, "expected a non-empty list of values");
      std::vector<std::string> v;
      for (std::size_t i = 0; i < vals.size(); ++i) {
        v.push_back(yaml_text(vals[i]));
        // Two equal values would be two trials in one folder.
        for (std::size_t k = 0; k + 1 < v.size(); ++k)
          if (v[k] == v.back()) throw InputError(g.where(key, i) + ": '" + v.back() + "' is listed twice");
      }
      s.grid.emplace_back(key, v);
    }
    g.finish();
    // The product is counted before anything is expanded (8 keys of 10 values: 10^8 trials).
    double product = 1;
    for (const auto& kv : s.grid) product *= static_cast<double>(kv.second.size());
    if (product > static_cast<double>(kMaxGridPoints))
      y.fail("grid", "its cartesian product has " + csv_number(product, "%.0f") + " points; the limit is " +
                         std::to_string(kMaxGridPoints) + " (split the study, or use random: samples)");
  }
  if (y.has("variants")) {
    if (!y.raw("variants").IsMap()) y.fail("variants", "expected a mapping of names to {key: value} overrides");
    const YamlReader v = y.child("variants");
    for (const auto& kv : y.raw("variants")) {
      Variant var;
      var.name = key_text(kv.first, y.where("variants"));
      const YAML::Node ovs = v.raw(var.name);
      if (sanitize_name(var.name) != var.name || var.name.empty())
        v.fail(var.name, "a variant name may hold letters, digits and ._-+= only");
      if (!ovs.IsMap()) v.fail(var.name, "expected a mapping of keys to values, or {config, set, what, panel}");
      // The long form names its own config; a dotted key is never `config`, `set`, `what` or `panel`.
      const bool long_form = ovs["config"] || ovs["set"];
      if (long_form) {
        const YamlReader lf = v.child(var.name);
        if (lf.has("config")) var.config = config_file(lf.get_string("config"), lf.where("config"));
        if (lf.has("set")) {
          if (!lf.raw("set").IsMap()) lf.fail("set", "expected a mapping of dotted keys to values");
          for (const auto& o : lf.raw("set")) var.overrides.push_back(key_text(o.first, lf.where("set")) + "=" + yaml_text(o.second));
        }
        var.what = lf.get_string("what", "");
        if (lf.has("panel")) {
          const YAML::Node pn = lf.raw("panel");
          std::vector<std::string> names;
          if (pn.IsScalar()) names.push_back(pn.Scalar());
          else if (pn.IsSequence())
            for (std::size_t i = 0; i < pn.size(); ++i) {
              if (!pn[i].IsScalar()) throw InputError(lf.where("panel", i) + ": expected a panel name");
              names.push_back(pn[i].Scalar());
            }
          else lf.fail("panel", "expected a panel name or a list of them");
          for (const auto& n : names) {
            // They are joined with "; " and written unquoted into curves.csv.
            if (n.empty() || n.find_first_of(";,\"") != std::string::npos || has_control_character(n))
              lf.fail("panel", "'" + n + "': a panel name is not empty and holds no ';', ',', '\"' or control character");
            var.panel += (var.panel.empty() ? "" : "; ") + n;
          }
        }
        lf.finish();
      } else {
        for (const auto& o : ovs) var.overrides.push_back(key_text(o.first, v.where(var.name)) + "=" + yaml_text(o.second));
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
      p.key = key_text(kv.first, r.where("params"));
      pr.raw(p.key);
      const std::string where = pr.where(p.key);
      if (!kv.second.IsMap() || kv.second.size() != 1)
        throw InputError(where + ": expected one of uniform: [lo, hi], log_uniform: [lo, hi], choice: [values]");
      const std::string kind = key_text(kv.second.begin()->first, where);
      const YAML::Node arg = kv.second.begin()->second;
      if (kind == "choice") {
        p.kind = RandomParam::Kind::Choice;
        if (!arg.IsSequence() || arg.size() == 0) throw InputError(where + ".choice: expected a non-empty list");
        for (const auto& c : arg) p.choices.push_back(yaml_text(c));
      } else if (kind == "uniform" || kind == "log_uniform") {
        p.kind = kind == "uniform" ? RandomParam::Kind::Uniform : RandomParam::Kind::LogUniform;
        if (!arg.IsSequence() || arg.size() != 2) throw InputError(where + "." + kind + ": expected [lo, hi]");
        p.lo = YamlReader::as_double(arg[0], where + "." + kind + "[0]");
        p.hi = YamlReader::as_double(arg[1], where + "." + kind + "[1]");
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
        c.extra.push_back(line);
      }
    }
    const std::pair<const char*, const std::string*> keys[] = {
        {"time", &c.time}, {"mem", &c.mem}, {"partition", &c.partition}, {"account", &c.account}, {"qos", &c.qos}};
    for (const auto& [key, v] : keys)
      if (has_control_character(*v)) sl.fail(key, "a control character (a newline, say) would split the batch script's line");
    for (std::size_t i = 0; i < c.extra.size(); ++i)
      if (has_control_character(c.extra[i])) throw InputError(sl.where("extra", i) + ": a control character in an sbatch line");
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
          g.name += "__" + last_component(key) + "=" + sanitize_name(v);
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

}  // namespace rlnav::exp
