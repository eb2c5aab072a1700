#include "experiments/run/config.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <utility>

#include "core/error.hpp"
#include "core/fs.hpp"
#include "sim/world/world.hpp"
#include "sim/world/yaml_reader.hpp"

namespace rlnav::exp {

namespace fs = std::filesystem;

void apply_override(YAML::Node& root, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError("--set '" + assignment + "': expected key=value (for example agent.alpha=0.5)");
  const std::string key = assignment.substr(0, eq), value = assignment.substr(eq + 1);
  const YAML::Node parsed = load_yaml_text(value, "--set " + key);
  std::vector<std::string> parts;
  std::size_t start = 0;
  for (;;) {
    const auto dot = key.find('.', start);
    parts.push_back(key.substr(start, dot - start));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  // Walk by value copies: yaml-cpp nodes are handles, so assigning through them edits `root`.
  std::vector<YAML::Node> chain{root};
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    if (parts[i].empty()) throw InputError("--set " + key + ": empty key component");
    YAML::Node next = chain.back()[parts[i]];
    if (!next.IsDefined() || next.IsNull()) {
      chain.back()[parts[i]] = YAML::Node(YAML::NodeType::Map);
      next = chain.back()[parts[i]];
    } else if (!next.IsMap()) {
      throw InputError("--set " + key + ": '" + parts[i] + "' is not a mapping");
    }
    chain.push_back(next);
  }
  if (parts.back().empty()) throw InputError("--set " + key + ": empty key component");
  YAML::Node old = chain.back()[parts.back()];
  // env.worlds is a list of files or {generate: ...}: either may replace the other.
  if (old.IsDefined() && old.IsMap() && !parsed.IsMap() && key != "env.worlds")
    throw InputError("--set " + key + ": is a mapping; set one of its keys instead");
  chain.back()[parts.back()] = parsed;
}

static agent::EpsilonConfig parse_epsilon(const YamlReader& r) {
  agent::EpsilonConfig e;
  const std::string kind = r.get_string("schedule", "fixed");
  if (kind == "fixed") {
    e.kind = agent::EpsilonConfig::Kind::Fixed;
    e.start = r.get_double("value");
  } else if (kind == "linear") {
    e.kind = agent::EpsilonConfig::Kind::Linear;
    e.start = r.get_double("start");
    e.end = r.get_double("end");
    const long long d = r.get_int("decay_episodes");
    if (d <= 0) r.fail("decay_episodes", "must be positive");
    e.decay_episodes = static_cast<int>(d);
  } else if (kind == "adaptive") {
    e.kind = agent::EpsilonConfig::Kind::Adaptive;
    e.min = r.get_double("min");
    e.max = r.get_double("max");
    e.adapt_rate = r.get_double("adapt_rate", e.adapt_rate);
    if (e.min > e.max) r.fail("min", "must not exceed max");
    if (e.adapt_rate <= 0 || e.adapt_rate > 1) r.fail("adapt_rate", "must be in (0, 1]");
  } else {
    r.fail("schedule", "expected fixed, linear or adaptive, got '" + kind + "'");
  }
  for (const char* k : {"value", "start", "end", "min", "max"})
    if (r.has(k)) {
      const double v = r.get_double(k);
      if (v < 0 || v > 1) r.fail(k, "must be in [0, 1]");
    }
  r.finish();
  return e;
}

static double positive(const YamlReader& r, const std::string& k, double fallback) {
  const double v = r.get_double(k, fallback);
  if (v <= 0) r.fail(k, "must be positive");
  return v;
}
static double unit(const YamlReader& r, const std::string& k, double fallback) { return r.get_double_in(k, fallback, 0, 1); }
static int count(const YamlReader& r, const std::string& k, long long fallback, long long lo, long long hi) {
  const long long v = r.get_int(k, fallback);
  if (v < lo || v > hi) r.fail(k, "must be in " + std::to_string(lo) + ".." + std::to_string(hi));
  return static_cast<int>(v);
}

static AgentConfig parse_agent(const YamlReader& r) {
  AgentConfig a;
  a.type = r.get_string("type");
  // A changed agent.type (--set agent.type=q_learning on a DDPG config) is named as the mistake,
  // not the first key the other family does not know.
  static const std::vector<std::string> tabular_keys = {"alpha", "planning_steps", "q_init"};
  static const std::vector<std::string> deep_keys = {"hidden", "actor_lr", "critic_lr", "tau", "batch", "buffer", "warmup",
                                                     "updates_per_step", "action_l2", "replay", "noise",
                                                     "policy_noise", "noise_clip", "policy_delay"};
  static const std::vector<std::string> td3_keys = {"policy_noise", "noise_clip", "policy_delay"};
  auto present = [&](const std::vector<std::string>& keys) {
    std::string found;
    for (const auto& k : keys)
      if (r.has(k)) found += (found.empty() ? "" : ", ") + k;
    return found;
  };
  if (a.is_tabular() || a.type == "ddpg" || a.type == "td3") {
    const std::string wrong = present(a.is_tabular() ? deep_keys : tabular_keys);
    if (!wrong.empty())
      r.fail("type", "'" + a.type + "' is " + (a.is_tabular() ? "tabular" : "a deep learner") + ", but this agent section has " +
                         (a.is_tabular() ? "DDPG/TD3" : "tabular") + " keys (" + wrong + "): start from a config of that kind (" +
                         (a.is_tabular() ? "experiments/paper/grid_q_learning.yaml" : "experiments/paper/grid_improved_ddpg.yaml") +
                         ") instead of changing agent.type");
    if (a.type == "ddpg")
      for (const auto& k : td3_keys)
        if (r.has(k)) r.fail(k, "only for agent.type td3");
  }
  if (a.is_tabular()) {
    auto& t = a.tabular;
    t.kind = a.type == "q_learning" ? agent::TabularConfig::Kind::QLearning
             : a.type == "sarsa"    ? agent::TabularConfig::Kind::Sarsa
                                    : agent::TabularConfig::Kind::DynaQ;
    t.alpha = unit(r, "alpha", t.alpha);
    t.gamma = unit(r, "gamma", t.gamma);
    if (t.kind == agent::TabularConfig::Kind::DynaQ) t.planning_steps = count(r, "planning_steps", 25, 0, 100000);
    t.q_init = r.get_double_in("q_init", 0.0, -1e6, 1e6);
    t.epsilon = parse_epsilon(r.child("epsilon"));
  } else if (a.type == "ddpg" || a.type == "td3") {
    auto& d = a.ddpg;
    d.td3 = a.type == "td3";
    d.hidden = count(r, "hidden", d.hidden, 1, 4096);
    d.actor_lr = positive(r, "actor_lr", d.actor_lr);
    d.critic_lr = positive(r, "critic_lr", d.critic_lr);
    // No upper bound: a rate too high for the network ends in the divergence error (NaN weights
    // or TD errors stop the run with its last checkpoint kept), never in a crash.
    d.gamma = unit(r, "gamma", d.gamma);
    d.tau = unit(r, "tau", d.tau);
    d.batch = count(r, "batch", d.batch, 1, 65536);
    d.buffer = count(r, "buffer", d.buffer, 1, 100000000);
    d.warmup = count(r, "warmup", d.warmup, 0, 100000000);
    d.updates_per_step = count(r, "updates_per_step", d.updates_per_step, 0, 1000);
    d.action_l2 = r.get_double_in("action_l2", d.action_l2, 0, 1e6);
    if (r.has("replay")) {
      const YamlReader p = r.child("replay");
      const std::string kind = p.get_string("kind");
      if (kind != "uniform" && kind != "prioritized") p.fail("kind", "expected uniform or prioritized, got '" + kind + "'");
      d.prioritized = kind == "prioritized";
      // Priorities are (|TD| + eps)^alpha: alpha 1000 overflowed them (Schaul et al. 2016 use 0.6 and 0.7).
      d.per_alpha = p.get_double_in("alpha", d.per_alpha, 0, 1);
      d.per_beta0 = unit(p, "beta0", d.per_beta0);
      d.per_beta_steps = count(p, "beta_steps", d.per_beta_steps, 1, 1000000000);
      d.per_eps = p.get_double_in("eps", d.per_eps, 1e-12, 1);
      p.finish();
    }
    if (r.has("noise")) {
      const YamlReader p = r.child("noise");
      const std::string kind = p.get_string("kind");
      if (kind != "gaussian" && kind != "ou") p.fail("kind", "expected gaussian or ou, got '" + kind + "'");
      d.ou_noise = kind == "ou";
      d.noise_sigma = p.get_double_in("sigma", d.noise_sigma, 0, 100);
      d.ou.sigma = d.noise_sigma;
      d.ou.theta = p.get_double_in("theta", d.ou.theta, 0, 1000);
      d.ou.mu = p.get_double_in("mu", d.ou.mu, -1, 1);
      d.ou.dt = p.get_double_in("dt", d.ou.dt, 1e-6, 10, "seconds");
      // x += theta (mu - x) dt + ...: the discretized process grows without bound for theta dt >= 2.
      if (d.ou.theta * d.ou.dt > 1)
        p.fail("theta", "theta * dt must be at most 1 (here " + shortest_text(d.ou.theta * d.ou.dt) + "); the discretized process diverges beyond 2");
      if (!d.ou_noise)
        for (const char* k : {"theta", "mu", "dt"})
          if (p.has(k)) p.fail(k, "only for kind: ou");
      p.finish();
    }
    if (r.has("epsilon")) d.epsilon = parse_epsilon(r.child("epsilon"));
    if (d.td3) {
      d.policy_noise = r.get_double_in("policy_noise", d.policy_noise, 0, 10);
      d.noise_clip = r.get_double_in("noise_clip", d.noise_clip, 0, 10);
      d.policy_delay = count(r, "policy_delay", d.policy_delay, 1, 1000);
    }
  } else {
    r.fail("type", "unknown agent '" + a.type + "' (expected q_learning, sarsa, dyna_q, ddpg or td3)");
  }
  r.finish();
  return a;
}

// input_exists with the key's place named when the system cannot look the path up.
static bool exists_at(const std::string& where, const std::string& path) {
  try {
    return input_exists(path);
  } catch (const InputError& e) {
    throw InputError(where + ": " + e.what());
  }
}

// env.worlds: {generate: {...}} (docs/formats.md#generated-worlds).
static WorldMix parse_mix(const YamlReader& worlds) {
  const YamlReader g = worlds.child("generate");
  WorldMix m;
  const YAML::Node kinds = g.raw("kinds");
  if (!kinds.IsSequence()) g.fail("kinds", "expected a list of generators, for example [cave, rooms, maze, pillars, corridor]");
  for (std::size_t i = 0; i < kinds.size(); ++i) {
    if (!kinds[i].IsScalar()) throw InputError(g.where("kinds", i) + ": expected a generator's name");
    m.kinds.push_back(kinds[i].Scalar());
  }
  m.seed = g.get_uint64("seed", 0);
  m.count = g.get_int("count", 0);
  if (g.has("size")) {
    const auto sz = g.get_doubles("size", 2);
    for (double v : sz)
      if (v != std::floor(v) || v < 8 || v > 1000) g.fail("size", "expected [width, height], whole cells in 8..1000");
    m.width = static_cast<int>(sz[0]);
    m.height = static_cast<int>(sz[1]);
  }
  m.cell_m = g.get_double_in("cell", m.cell_m, 0.01, 10, "metres");
  if (g.has("params")) {
    const YamlReader ps = g.child("params");
    for (const auto& kv : g.raw("params")) {
      const std::string kind = kv.first.Scalar();
      const YamlReader k = ps.child(kind);
      for (const auto& pv : kv.second) {
        const std::string name = pv.first.Scalar(), where = k.where(name);
        const YAML::Node v = k.raw(name);
        ParamRange r;
        if (v.IsSequence()) {
          if (v.size() != 2) throw InputError(where + ": expected a value or a range [lo, hi]");
          r.lo = YamlReader::as_double(v[0], where);
          r.hi = YamlReader::as_double(v[1], where);
        } else {
          r.lo = r.hi = YamlReader::as_double(v, where);
        }
        m.params[kind][name] = r;
      }
      k.finish();
    }
    ps.finish();
  }
  if (g.has("curriculum")) {
    const YamlReader c = g.child("curriculum");
    const long long levels = c.get_int("levels", m.curriculum.levels), window = c.get_int("window", m.curriculum.window);
    if (levels < 1 || levels > 100) c.fail("levels", "must be in 1..100 (1: no curriculum)");
    if (window < 1 || window > 100000) c.fail("window", "must be in 1..100000 episodes");
    m.curriculum.levels = static_cast<int>(levels);
    m.curriculum.window = static_cast<int>(window);
    m.curriculum.promote_at = c.get_double("promote_at", m.curriculum.promote_at);
    if (!(m.curriculum.promote_at > 0 && m.curriculum.promote_at <= 1)) c.fail("promote_at", "must be in (0, 1]");
    c.finish();
  }
  g.finish();
  worlds.finish();
  validate(m, worlds.where("generate"));
  return m;
}

static RunConfig parse_config(YAML::Node node, const std::string& file, const YamlReader::Overrides& overrides) {
  RunConfig c;
  c.file = file;
  YamlReader y(node, file, "", overrides);
  // A run folder's config keeps the absolute paths it was written with beside the relative ones
  // (provenance): used when the relative path is not there and the key was not overridden.
  const YAML::Node found = std::as_const(node)["provenance"];
  const YAML::Node prov = found && found.IsMap() ? found : YAML::Node();
  auto overridden = [&](const std::string& key) {
    if (overrides)
      for (const auto& o : *overrides)
        if (o.first == key || o.first.rfind(key + ".", 0) == 0) return true;
    return false;
  };
  auto stored_absolute = [&](const char* key, std::size_t i, bool list) -> std::string {
    if (!prov.IsMap() || overridden(list ? "env.worlds" : "world")) return "";
    const YAML::Node f = prov[key];
    if (!f) return "";
    if (list) return f.IsSequence() && i < f.size() && f[i].IsScalar() ? f[i].Scalar() : "";
    return f.IsScalar() ? f.Scalar() : "";
  };
  const fs::path base = fs::path(file).parent_path();
  c.world_text = y.get_string("world");
  const std::string world_fb = stored_absolute("world_absolute", 0, false);
  const std::string world = resolve_portable(c.world_text, base, world_fb);
  if (!exists_at(y.where("world"), world))
    y.fail("world", "file not found: " + world + (world_fb.empty() || world_fb == world ? "" : " (nor at " + world_fb + ", where the run was started)"));
  c.world = world;
  const std::uint64_t seed = y.get_uint64("seed", 0);
  c.seed = static_cast<std::uint64_t>(seed);
  c.agent = parse_agent(y.child("agent"));
  if (y.has("env")) {
    const YamlReader e = y.child("env");
    const std::string tier = e.get_string("tier", "grid");
    if (!parse_tier(tier, c.tier)) e.fail("tier", "expected grid or physics, got '" + tier + "'");
    const bool phys = c.tier == Tier::Physics;
    auto only = [&](const char* k, bool physics_key) {
      if (e.has(k) && physics_key != phys) e.fail(k, std::string("only for the ") + (physics_key ? "physics" : "grid") + " tier");
    };
    for (const char* k : {"worlds", "starts", "reverse", "route_hint", "route_ahead_m", "lidar_sectors", "blind_sectors", "lidar_motion", "localization", "randomize"})
      only(k, true);
    only("tabular_state", false);
    const std::string ts = e.get_string("tabular_state", "cell_phase");
    if (ts == "cell_phase") c.tabular_state = TabularState::CellPhase;
    else if (ts == "cell") c.tabular_state = TabularState::Cell;
    else e.fail("tabular_state", "expected cell_phase or cell, got '" + ts + "'");
    if (e.has("worlds") && e.raw("worlds").IsMap()) {
      c.generate = parse_mix(e.child("worlds"));
    } else if (e.has("worlds")) {
      const YAML::Node wl = e.raw("worlds");
      if (!wl.IsSequence() || wl.size() == 0) e.fail("worlds", "expected a non-empty list of world files, or {generate: ...}");
      for (std::size_t i = 0; i < wl.size(); ++i) {
        if (!wl[i].IsScalar()) throw InputError(e.where("worlds", i) + ": expected a world file");
        c.worlds_text.push_back(wl[i].Scalar());
        const std::string fb = stored_absolute("worlds_absolute", i, true);
        const std::string wf = resolve_portable(wl[i].Scalar(), base, fb);
        if (!exists_at(e.where("worlds", i), wf))
          throw InputError(e.where("worlds", i) + ": file not found: " + wf +
                           (fb.empty() || fb == wf ? "" : " (nor at " + fb + ", where the run was started)"));
        const bool folder = input_is_directory(wf);
        if (!folder && fs::path(wf).extension() != ".txt") {
          c.worlds.push_back(wf);
          continue;
        }
        // A folder (of `rlnav worlds generate`, say; its .yaml worlds in name order) or a world list
        // (a BARN split, say): listed one by one from here on, so a run folder's config names the
        // files it trained on.
        c.worlds_text.pop_back();
        std::vector<std::string> names;
        try {
          names = folder ? folder_worlds(wf) : read_world_list(wf);
        } catch (const InputError& x) {
          throw InputError(e.where("worlds", i) + ": " + x.what());
        }
        if (c.worlds.size() + names.size() > kMaxWorlds)
          throw InputError(e.where("worlds", i) + ": more than " + std::to_string(kMaxWorlds) + " worlds in all");
        const fs::path text_dir = folder ? fs::path(wl[i].Scalar()) : fs::path(wl[i].Scalar()).parent_path();
        const fs::path file_dir = folder ? fs::path(wf) : fs::path(wf).parent_path();
        for (const auto& n : names) {
          const bool rel = fs::path(n).is_relative();
          // A list's entries start with ../ (BARN's splits): normalized; a folder's names as they were.
          c.worlds_text.push_back(!rel ? n : folder ? (text_dir / n).string() : (text_dir / n).lexically_normal().string());
          c.worlds.push_back(!rel ? n : folder ? (file_dir / n).string() : (file_dir / n).lexically_normal().string());
        }
      }
    }
    RobotEnvConfig& r = c.robot;
    if (e.has("starts")) {
      const YamlReader st = e.child("starts");
      r.starts.random = st.get_bool("random", r.starts.random);
      r.starts.min_geodesic_m = positive(st, "min_geodesic_m", r.starts.min_geodesic_m);
      r.starts.clearance_m = st.get_double("clearance_m", r.starts.clearance_m);
      if (!(r.starts.clearance_m >= 0 && r.starts.clearance_m <= 100)) st.fail("clearance_m", "must be in [0, 100] metres");
      if (r.starts.min_geodesic_m > 1e6) st.fail("min_geodesic_m", "must be at most 1e6 metres");
      st.finish();
    }
    r.reverse = e.get_bool("reverse", r.reverse);
    r.route_hint = e.get_bool("route_hint", r.route_hint);
    r.lidar_motion = e.get_bool("lidar_motion", r.lidar_motion);
    const std::string loc = e.get_string("localization", r.localization.map ? "map" : "odometry");
    if (loc != "odometry" && loc != "map") e.fail("localization", "expected odometry or map, got '" + loc + "'");
    r.localization.map = loc == "map";
    if (e.has("randomize")) r.randomize = parse_randomization(e, "randomize");
    r.route_ahead_m = positive(e, "route_ahead_m", r.route_ahead_m);
    if (r.route_ahead_m > 100) e.fail("route_ahead_m", "must be at most 100 metres");
    r.state.lidar_sectors = count(e, "lidar_sectors", r.state.lidar_sectors, 1, 360);
    const std::string blind = e.get_string("blind_sectors", r.state.blind_from_map ? "map" : "far");
    if (blind != "far" && blind != "map") e.fail("blind_sectors", "expected far or map, got '" + blind + "'");
    r.state.blind_from_map = blind == "map";
    e.finish();
  }
  const bool phys = c.tier == Tier::Physics;
  if (y.has("reward")) {
    const YamlReader r = y.child("reward");
    for (const char* k : {"progress", "time", "proximity", "proximity_m", "heading"})
      if (r.has(k) && !phys) r.fail(k, "only for the physics tier (env.tier: physics)");
    if (r.has("step") && phys) r.fail("step", "only for the grid tier (the physics tier's time cost is 'time', per second)");
    auto bounded = [&](const char* k, double fallback) {
      const double v = r.get_double(k, fallback);
      if (!(std::abs(v) <= 1e6)) r.fail(k, "must be within +-1e6");
      return v;
    };
    if (phys) {
      NavTaskConfig& t = c.robot.task;
      t.goal = bounded("goal", t.goal);
      t.collision = bounded("collision", t.collision);
      t.progress = bounded("progress", t.progress);
      t.time = bounded("time", t.time);
      t.proximity = bounded("proximity", t.proximity);
      t.proximity_m = positive(r, "proximity_m", t.proximity_m);
      if (t.proximity_m > 100) r.fail("proximity_m", "must be in (0, 100] metres");
      t.heading = bounded("heading", t.heading);
      t.shaping = r.get_bool("shaping", t.shaping);
      t.shaping_scale = bounded("shaping_scale", t.shaping_scale);
    } else {
      c.reward.goal = bounded("goal", c.reward.goal);
      c.reward.collision = bounded("collision", c.reward.collision);
      c.reward.step = bounded("step", c.reward.step);
      c.reward.shaping = r.get_bool("shaping", c.reward.shaping);
      c.reward.shaping_scale = bounded("shaping_scale", c.reward.shaping_scale);
    }
    r.finish();
  }
  if (phys && c.agent.is_tabular())
    y.fail("agent", c.agent.type + " is tabular; the physics tier needs ddpg or td3 (continuous observations)");
  c.reward.shaping_gamma = c.agent.is_tabular() ? c.agent.tabular.gamma : c.agent.ddpg.gamma;
  // Physics: F = Phi(s') - Phi(s) (gamma_F = 1), exactly the geodesic progress term. With the
  // learner's gamma < 1 a 1500-step episode pays (1 - gamma) Phi(s) for every step spent anywhere
  // but the start, which taught DDPG to stall (docs/environments.md#the-physics-tier).
  c.robot.task.shaping_gamma = 1.0;
  if (y.has("prior")) {
    const YamlReader p = y.child("prior");
    c.prior.filter_illegal = p.get_bool("filter_illegal", false);
    if (p.has("filter_horizon_s") && !phys) p.fail("filter_horizon_s", "only for the physics tier");
    c.prior.filter_horizon_s = p.get_double("filter_horizon_s", c.prior.filter_horizon_s);
    if (!(c.prior.filter_horizon_s >= 0.05 && c.prior.filter_horizon_s <= 10)) p.fail("filter_horizon_s", "must be in [0.05, 10] seconds");
    c.robot.safety.horizon_s = c.prior.filter_horizon_s;
    if (p.has("filter_lead_s") && !phys) p.fail("filter_lead_s", "only for the physics tier");
    c.prior.filter_lead_s = p.get_double("filter_lead_s", c.prior.filter_lead_s);
    if (!(c.prior.filter_lead_s >= 0 && c.prior.filter_lead_s <= 10)) p.fail("filter_lead_s", "must be in [0, 10] seconds");
    c.robot.safety.lead_s = c.prior.filter_lead_s;
    if (p.has("filter_delay_s") && !phys) p.fail("filter_delay_s", "only for the physics tier");
    c.prior.filter_delay_s = p.get_double("filter_delay_s", c.prior.filter_delay_s);
    if (!(c.prior.filter_delay_s >= 0 && c.prior.filter_delay_s <= 2)) p.fail("filter_delay_s", "must be in [0, 2] seconds");
    c.robot.safety.delay_s = c.prior.filter_delay_s;
    if (p.has("filter_obstacle_speed") && !phys) p.fail("filter_obstacle_speed", "only for the physics tier");
    c.prior.filter_obstacle_speed = p.get_double("filter_obstacle_speed", c.prior.filter_obstacle_speed);
    if (!(c.prior.filter_obstacle_speed >= 0 && c.prior.filter_obstacle_speed <= 10))
      p.fail("filter_obstacle_speed", "must be in [0, 10] m/s");
    c.robot.safety.obstacle_speed = c.prior.filter_obstacle_speed;
    if (p.has("filter_reverse") && !phys) p.fail("filter_reverse", "only for the physics tier");
    c.prior.filter_reverse = p.get_bool("filter_reverse", c.prior.filter_reverse);
    if (c.prior.filter_reverse && c.robot.reverse)
      p.fail("filter_reverse", "the action box already reverses (env.reverse: true)");
    c.robot.filter_reverse = c.prior.filter_reverse;
    c.prior.demonstrations = count(p, "demonstrations", 0, 0, 100000);
    p.finish();
  }
  {
    const YamlReader t = y.child("train");
    c.train.episodes = count(t, "episodes", c.train.episodes, 1, 100000000);
    c.train.eval_every = count(t, "eval_every", c.train.eval_every, 1, 100000000);
    c.train.progress_every = count(t, "progress_every", 0, 0, 100000000);
    c.train.test_every = count(t, "test_every", c.train.test_every, 0, 100000000);
    c.train.test_episodes = count(t, "test_episodes", c.train.test_episodes, 1, 100000);
    c.train.keep_best = t.get_bool("keep_best", c.train.keep_best);
    if (c.train.keep_best && c.train.test_every <= 0) t.fail("keep_best", "needs train.test_every > 0 (the tests it chooses by)");
    c.train.stats_every = count(t, "stats_every", c.train.stats_every, 1, 100000000);
    c.train.checkpoint_every = count(t, "checkpoint_every", c.train.checkpoint_every, 1, 100000000);
    c.train.checkpoint_interval_s = t.get_double("checkpoint_interval_s", c.train.checkpoint_interval_s);
    if (!(c.train.checkpoint_interval_s >= 0 && c.train.checkpoint_interval_s <= 1e6))
      t.fail("checkpoint_interval_s", "must be in [0, 1e6] seconds");
    c.train.actors = count(t, "actors", 1, 1, 64);
    if (c.train.actors > 1 && c.agent.is_tabular())
      t.fail("actors", "parallel actors need a ddpg or td3 agent (a tabular learner learns from one episode at a time)");
    t.finish();
  }
  if (y.has("record")) {
    const YamlReader r = y.child("record");
    c.record.every = count(r, "every", 0, 0, 100000000);
    c.record.last = r.get_bool("last", c.record.last);
    c.record.eval = r.get_bool("eval", c.record.eval);
    c.record.lidar = r.get_bool("lidar", c.record.lidar);
    r.finish();
  }
  if (y.has("provenance")) y.raw("provenance");  // written by rlnav run into config.resolved.yaml; informational
  y.finish();
  c.robot.filter = c.prior.filter_illegal;
  if (c.worlds.empty() && !c.generate) {
    c.worlds = {c.world};
    c.worlds_text = {c.world_text};
  }
  c.node = YAML::Clone(node);
  c.node["world"] = c.world;
  return c;
}

RunConfig parse_run_config(YAML::Node node, const std::string& file) { return parse_config(std::move(node), file, nullptr); }

// A world given with --set is a path the user typed: relative to the working directory, not to the
// config's folder as the config's own `world:` is.
static std::string world_override_from_cwd(const std::string& o) {
  const auto eq = o.find('=');
  if (eq == std::string::npos) return o;
  const std::string key = o.substr(0, eq), value = o.substr(eq + 1);
  if (key != "world" && key != "env.worlds") return o;
  YAML::Node v = load_yaml_text(value, "--set " + key);
  auto abs = [](const YAML::Node& n) {
    if (!n.IsScalar() || n.Scalar().empty() || fs::path(n.Scalar()).is_absolute()) return n;
    std::error_code ec;
    const fs::path a = fs::absolute(n.Scalar(), ec);
    return ec ? n : YAML::Node(a.lexically_normal().string());
  };
  YAML::Emitter em;
  em << YAML::Flow << YAML::DoubleQuoted;
  if (v.IsSequence()) {
    YAML::Node out(YAML::NodeType::Sequence);
    for (const auto& x : v) out.push_back(abs(x));
    em << out;
  } else if (v.IsScalar()) {
    em << abs(v);
  } else {
    return o;
  }
  return key + "=" + em.c_str();
}

RunConfig load_run_config(const std::string& file, const std::vector<std::string>& overrides) {
  YAML::Node node = load_yaml_file(file);
  if (!node.IsMap()) throw InputError(file + ": expected a mapping of keys");
  auto sets = std::make_shared<std::vector<std::pair<std::string, std::string>>>();
  for (const auto& o : overrides) {
    apply_override(node, world_override_from_cwd(o));
    sets->emplace_back(o.substr(0, o.find('=')), o);
  }
  RunConfig c = parse_config(node, file, sets);
  c.overrides = overrides;
  return c;
}

namespace {

YAML::Node real(double v) { return YAML::Node(shortest_text(v)); }

YAML::Node epsilon_yaml(const agent::EpsilonConfig& e) {
  YAML::Node n;
  switch (e.kind) {
    case agent::EpsilonConfig::Kind::Fixed:
      n["schedule"] = "fixed";
      n["value"] = real(e.start);
      break;
    case agent::EpsilonConfig::Kind::Linear:
      n["schedule"] = "linear";
      n["start"] = real(e.start);
      n["end"] = real(e.end);
      n["decay_episodes"] = e.decay_episodes;
      break;
    case agent::EpsilonConfig::Kind::Adaptive:
      n["schedule"] = "adaptive";
      n["min"] = real(e.min);
      n["max"] = real(e.max);
      n["adapt_rate"] = real(e.adapt_rate);
      break;
  }
  return n;
}

}  // namespace

YAML::Node to_yaml(const RunConfig& c, bool as_written) {
  RLNAV_CHECK(!as_written || (!c.world_text.empty() && c.worlds_text.size() == c.worlds.size()));
  YAML::Node y;
  y["world"] = as_written ? c.world_text : c.world;
  y["seed"] = c.seed;
  YAML::Node a;
  a["type"] = c.agent.type;
  if (c.agent.is_tabular()) {
    const auto& t = c.agent.tabular;
    a["alpha"] = real(t.alpha);
    a["gamma"] = real(t.gamma);
    if (t.kind == agent::TabularConfig::Kind::DynaQ) a["planning_steps"] = t.planning_steps;
    a["q_init"] = real(t.q_init);
    a["epsilon"] = epsilon_yaml(t.epsilon);
  } else {
    const auto& d = c.agent.ddpg;
    a["hidden"] = d.hidden;
    a["actor_lr"] = real(d.actor_lr);
    a["critic_lr"] = real(d.critic_lr);
    a["gamma"] = real(d.gamma);
    a["tau"] = real(d.tau);
    a["batch"] = d.batch;
    a["buffer"] = d.buffer;
    a["warmup"] = d.warmup;
    a["updates_per_step"] = d.updates_per_step;
    a["action_l2"] = real(d.action_l2);
    YAML::Node r;
    r["kind"] = d.prioritized ? "prioritized" : "uniform";
    r["alpha"] = real(d.per_alpha);
    r["beta0"] = real(d.per_beta0);
    r["beta_steps"] = d.per_beta_steps;
    r["eps"] = real(d.per_eps);
    a["replay"] = r;
    YAML::Node n;
    n["kind"] = d.ou_noise ? "ou" : "gaussian";
    n["sigma"] = real(d.noise_sigma);
    if (d.ou_noise) {
      n["theta"] = real(d.ou.theta);
      n["mu"] = real(d.ou.mu);
      n["dt"] = real(d.ou.dt);
    }
    a["noise"] = n;
    a["epsilon"] = epsilon_yaml(d.epsilon);
    if (d.td3) {
      a["policy_noise"] = real(d.policy_noise);
      a["noise_clip"] = real(d.noise_clip);
      a["policy_delay"] = d.policy_delay;
    }
  }
  y["agent"] = a;
  const bool phys = c.tier == Tier::Physics;
  YAML::Node e;
  e["tier"] = to_string(c.tier);
  if (phys) {
    if (c.generate) {
      const WorldMix& m = *c.generate;
      YAML::Node g;
      for (const auto& k : m.kinds) g["kinds"].push_back(k);
      g["seed"] = m.seed;
      g["count"] = m.count;
      g["size"].push_back(m.width);
      g["size"].push_back(m.height);
      g["cell"] = real(m.cell_m);
      g["params"] = YAML::Node(YAML::NodeType::Map);
      for (const auto& [kind, ranges] : m.params)
        for (const auto& [k, r] : ranges) {
          YAML::Node range;
          range.push_back(real(r.lo));
          range.push_back(real(r.hi));
          g["params"][kind][k] = range;
        }
      if (m.curriculum.levels > 1) {
        g["curriculum"]["levels"] = m.curriculum.levels;
        g["curriculum"]["promote_at"] = real(m.curriculum.promote_at);
        g["curriculum"]["window"] = m.curriculum.window;
      }
      e["worlds"]["generate"] = g;
    }
    for (const auto& w : as_written ? c.worlds_text : c.worlds) e["worlds"].push_back(w);
    const RobotEnvConfig& r = c.robot;
    e["starts"]["random"] = r.starts.random;
    e["starts"]["min_geodesic_m"] = real(r.starts.min_geodesic_m);
    e["starts"]["clearance_m"] = real(r.starts.clearance_m);
    e["reverse"] = r.reverse;
    e["route_hint"] = r.route_hint;
    e["route_ahead_m"] = real(r.route_ahead_m);
    e["lidar_sectors"] = r.state.lidar_sectors;
    if (r.state.blind_from_map) e["blind_sectors"] = "map";  // absent: far (as older runs' resolved configs)
    e["lidar_motion"] = r.lidar_motion;
    if (r.localization.map) e["localization"] = "map";  // absent: odometry (the resolved configs of older runs stay as they were)
    if (r.randomize.any()) e["randomize"] = randomization_yaml(r.randomize);
  } else {
    e["tabular_state"] = c.tabular_state == TabularState::CellPhase ? "cell_phase" : "cell";
  }
  y["env"] = e;
  YAML::Node rw;
  if (phys) {
    const NavTaskConfig& t = c.robot.task;
    rw["goal"] = real(t.goal);
    rw["collision"] = real(t.collision);
    rw["progress"] = real(t.progress);
    rw["time"] = real(t.time);
    rw["proximity"] = real(t.proximity);
    rw["proximity_m"] = real(t.proximity_m);
    rw["heading"] = real(t.heading);
    rw["shaping"] = t.shaping;
    rw["shaping_scale"] = real(t.shaping_scale);
  } else {
    rw["goal"] = real(c.reward.goal);
    rw["collision"] = real(c.reward.collision);
    rw["step"] = real(c.reward.step);
    rw["shaping"] = c.reward.shaping;
    rw["shaping_scale"] = real(c.reward.shaping_scale);
  }
  y["reward"] = rw;
  y["prior"]["filter_illegal"] = c.prior.filter_illegal;
  if (phys) {
    y["prior"]["filter_horizon_s"] = real(c.prior.filter_horizon_s);
    y["prior"]["filter_lead_s"] = real(c.prior.filter_lead_s);
    y["prior"]["filter_reverse"] = c.prior.filter_reverse;
    // Written when set (the resolved configs of older runs stay as they were).
    if (c.prior.filter_obstacle_speed != PriorConfig{}.filter_obstacle_speed)
      y["prior"]["filter_obstacle_speed"] = real(c.prior.filter_obstacle_speed);
    if (c.prior.filter_delay_s != 0) y["prior"]["filter_delay_s"] = real(c.prior.filter_delay_s);
  }
  y["prior"]["demonstrations"] = c.prior.demonstrations;
  const TrainConfig& t = c.train;
  y["train"]["episodes"] = t.episodes;
  y["train"]["eval_every"] = t.eval_every;
  y["train"]["test_every"] = t.test_every;
  y["train"]["test_episodes"] = t.test_episodes;
  y["train"]["keep_best"] = t.keep_best;
  y["train"]["stats_every"] = t.stats_every;
  y["train"]["progress_every"] = t.progress_every;
  y["train"]["checkpoint_every"] = t.checkpoint_every;
  y["train"]["checkpoint_interval_s"] = real(t.checkpoint_interval_s);
  if (t.actors != 1) y["train"]["actors"] = t.actors;  // absent: 1 (older runs' configs stay as they were)
  y["record"]["every"] = c.record.every;
  y["record"]["last"] = c.record.last;
  y["record"]["eval"] = c.record.eval;
  y["record"]["lidar"] = c.record.lidar;
  return y;
}

namespace {
// key=value lines of a YAML tree, for naming what differs between two configs.
void flatten(const YAML::Node& n, const std::string& prefix, std::map<std::string, std::string>& out) {
  if (n.IsMap()) {
    for (const auto& kv : n) flatten(kv.second, prefix.empty() ? kv.first.as<std::string>() : prefix + "." + kv.first.as<std::string>(), out);
  } else if (n.IsSequence()) {
    for (std::size_t k = 0; k < n.size(); ++k) flatten(n[k], prefix + "[" + std::to_string(k) + "]", out);
  } else {
    out[prefix] = n.IsNull() ? "null" : n.Scalar();
  }
}

}  // namespace

std::vector<std::string> config_diff(const std::string& was, const std::string& now) {
  std::map<std::string, std::string> a, b;
  flatten(YAML::Load(was), "", a);
  flatten(YAML::Load(now), "", b);
  std::vector<std::string> d;
  for (const auto& [k, v] : a) {
    const auto it = b.find(k);
    if (it == b.end()) d.push_back(k + ": " + v + " -> (absent)");
    else if (it->second != v) d.push_back(k + ": " + v + " -> " + it->second);
  }
  for (const auto& [k, v] : b)
    if (!a.count(k)) d.push_back(k + ": (absent) -> " + v);
  return d;
}


bool is_operational_key(const std::string& key) {
  return key == "train.checkpoint_every" || key == "train.checkpoint_interval_s" || key == "train.progress_every";
}

std::string canonical_yaml(const RunConfig& c, bool as_written) {
  YAML::Emitter em;
  em << to_yaml(c, as_written);
  return std::string(em.c_str()) + "\n";
}

}  // namespace rlnav::exp
