#include "experiments/run.hpp"

#include <time.h>

#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <tuple>

#include "core/error.hpp"
#include "core/fs.hpp"
#include "experiments/progress.hpp"
#include "experiments/stats.hpp"
#include "rlnav_git_revision.hpp"
#include "sim/env/grid_env.hpp"
#include "sim/env/robot_env.hpp"
#include "sim/sensors/sensors.hpp"

namespace rlnav::exp {

namespace fs = std::filesystem;

std::string git_revision() { return RLNAV_GIT_REVISION; }

double spl(bool success, double reference_m, double path_m) {
  return success ? reference_m / std::max(reference_m, path_m) : 0.0;
}

static double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

std::unique_ptr<Env> make_env(const RunConfig& cfg) {
  if (cfg.tier == "physics") {
    std::vector<Scenario> sc;
    for (const auto& w : cfg.worlds) sc.push_back(load_scenario(w));
    return std::make_unique<RobotEnv>(std::move(sc), cfg.robot);
  }
  const auto world = load_world(cfg.world);
  auto env = std::make_unique<GridEnv>(world, cfg.reward, cfg.tabular_state);
  env->set_filter(cfg.prior.filter_illegal);
  return env;
}

std::unique_ptr<agent::Learner> make_learner(const RunConfig& cfg, const EnvSpec& spec) {
  const std::uint64_t seed = derive_seed(cfg.seed, "learner");
  if (cfg.agent.is_tabular()) {
    if (spec.num_states <= 0 || spec.num_actions <= 0)
      throw InputError(cfg.file + ": key 'agent.type': " + cfg.agent.type + " needs a tabular env (the " + spec.tier +
                       " tier has none)");
    return std::make_unique<agent::TabularLearner>(spec.num_states, spec.num_actions, cfg.agent.tabular, seed);
  }
  return agent::make_ddpg(spec.observation.size(), spec.action.size(), cfg.agent.ddpg, seed);
}

Recorder make_recorder(const RunConfig& cfg, const Env& env) {
  if (const auto* r = dynamic_cast<const RobotEnv*>(&env)) {
    const Scenario& s = r->scenario();
    return Recorder(env, cfg.record.lidar, s.sensors.lidar, s.robot->X_RL.at(s.sensors.lidar.frame), s.robot->file);
  }
  LidarConfig lc;
  if (cfg.record.lidar) lc = load_sensor_config(cfg.world).lidar;
  return Recorder(env, cfg.record.lidar, lc);
}

namespace {

agent::Observation view(const std::vector<float>& features, int state) {
  return {state, features.data(), static_cast<int>(features.size())};
}

void to_env(const agent::Action& a, EnvAction& out) {
  out.index = a.index;
  out.value.assign(a.value.data(), a.value.data() + a.value.size());
}

agent::Action to_agent(const EnvAction& a) {
  agent::Action out;
  if (!a.value.empty()) {
    out.value = Eigen::Map<const Eigen::VectorXf>(a.value.data(), static_cast<Eigen::Index>(a.value.size()));
  } else {
    out.index = a.index;
  }
  return out;
}

}  // namespace

EpisodeStats run_episode(Env& env, agent::Learner& learner, EpisodeMode mode, std::uint64_t seed, Recorder* recorder,
                         int episode, const char* kind) {
  EpisodeStats s;
  TimeStep ts = env.reset(seed);
  std::vector<float> obs = *ts.obs;
  int state = ts.state;
  if (recorder) recorder->begin(env, episode, kind);
  const bool learn = mode != EpisodeMode::Eval;
  if (learn) learner.begin_episode();
  EnvAction ea;
  for (;;) {
    const agent::Observation o = view(obs, state);
    agent::Action a;
    if (mode == EpisodeMode::Demo) {
      if (!env.expert_action(ea)) break;
      a = to_agent(ea);
    } else {
      // The learner is told the action it proposed: the filter is part of the dynamics it
      // learns, so a critic is never asked to extrapolate to proposals it saw replaced.
      a = learner.act(o, mode == EpisodeMode::Train);
      to_env(a, ea);
    }
    ts = env.step(ea);
    s.illegal += ts.info.illegal;
    s.filtered += ts.info.filtered;
    s.ret += ts.reward;
    if (learn) learner.observe(o, a, ts.reward, view(*ts.obs, ts.state), ts.terminated, ts.truncated);
    if (recorder) recorder->step(env, ts);
    obs = *ts.obs;
    state = ts.state;
    if (ts.terminated || ts.truncated) {
      s.outcome = ts.info.outcome;
      break;
    }
  }
  s.steps = ts.info.steps;
  s.path_m = ts.info.path_m;
  s.time_s = ts.info.time_s;
  if (mode == EpisodeMode::Train) learner.end_episode({s.success(), s.ret, s.steps});
  return s;
}

static std::string num(double v) {
  if (!std::isfinite(v)) return "";
  char b[40];
  std::snprintf(b, sizeof b, "%.9g", v);
  return b;
}

static std::string timestamp() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  localtime_r(&t, &tm);
  char b[32];
  std::strftime(b, sizeof b, "%Y%m%d-%H%M%S", &tm);
  return b;
}

RunResult run_training(const RunConfig& cfg, const RunOptions& opt) {
  if (cfg.agent.is_tabular() && cfg.prior.demonstrations > 0)
    throw InputError(cfg.file + ": key 'prior.demonstrations': only for ddpg and td3 agents");
  auto env_p = make_env(cfg), eval_p = make_env(cfg);
  Env &env = *env_p, &eval_env = *eval_p;
  auto learner = make_learner(cfg, env.spec());
  const double cell = env.world().map.resolution;

  const std::string stem = fs::path(cfg.file).stem().string();
  RunResult res;
  res.reference_m = env.reference_length_m();
  res.dir = !opt.out_dir.empty() ? opt.out_dir : "runs/" + stem + "__seed" + std::to_string(cfg.seed) + "__" + timestamp();
  std::error_code ec;
  if (fs::exists(fs::path(res.dir) / "episodes.csv", ec))
    throw InputError(res.dir + ": already holds a run (episodes.csv); choose another --out or remove it");
  fs::create_directories(res.dir, ec);
  if (ec) throw InputError(res.dir + ": cannot create run folder (" + ec.message() + ")");

  YAML::Node resolved = YAML::Clone(cfg.node);
  resolved["seed"] = cfg.seed;
  resolved["provenance"]["git_revision"] = git_revision();
  resolved["provenance"]["config_file"] = cfg.file;
  YAML::Emitter em;
  em << resolved;
  write_file_atomic(fs::path(res.dir) / "config.resolved.yaml", std::string(em.c_str()) + "\n");

  std::ofstream csv(fs::path(res.dir) / "episodes.csv", std::ios::trunc);
  if (!csv) throw std::runtime_error(res.dir + "/episodes.csv: cannot create");
  csv << csv_header();
  std::ofstream train_csv(fs::path(res.dir) / "train.csv", std::ios::trunc), eval_csv;
  if (!train_csv) throw std::runtime_error(res.dir + "/train.csv: cannot create");
  train_csv << "episode,updates,critic_loss,actor_loss,mean_q,epsilon,noise_scale\n";
  learner->set_stats_every(cfg.train.stats_every);
  std::vector<agent::LearnerStats> stats;
  if (cfg.train.test_every > 0) {
    eval_csv.open(fs::path(res.dir) / "eval.csv", std::ios::trunc);
    if (!eval_csv) throw std::runtime_error(res.dir + "/eval.csv: cannot create");
    eval_csv << "episode,test_episodes,success_rate,success_ci_low,success_ci_high,wall_rate,obstacle_rate,"
                "time_limit_rate,diverged_rate,spl,mean_path_m,mean_time_to_goal_s\n";
  }
  auto test_env = cfg.train.test_every > 0 ? make_env(cfg) : nullptr;

  const auto t0 = std::chrono::steady_clock::now();
  const double cpu0 = cpu_seconds();
  long long env_steps_all = 0;
  if (cfg.prior.demonstrations > 0) {
    const std::uint64_t demo_seed = derive_seed(cfg.seed, "demo");
    for (int d = 0; d < cfg.prior.demonstrations; ++d)
      env_steps_all += run_episode(env, *learner, EpisodeMode::Demo, demo_seed + static_cast<std::uint64_t>(d)).steps;
  }

  Progress progress(opt.label.empty() ? stem : opt.label, cfg.train.episodes, opt.quiet, cfg.train.progress_every);
  const std::uint64_t env_seed = derive_seed(cfg.seed, "env"), eval_seed = derive_seed(cfg.seed, "eval");
  int recent[kConvergeRun] = {};
  int recent_sum = 0;
  long long total_steps = 0;
  const RecordConfig& rc = cfg.record;
  Recorder recorder = make_recorder(cfg, env);
  const fs::path rec_dir = fs::path(res.dir) / "recordings";
  auto record_name = [&](const char* kind, int ep) {
    char b[64];
    std::snprintf(b, sizeof b, "%s_%06d.json", kind, ep);
    return (rec_dir / b).string();
  };
  for (int ep = 1; ep <= cfg.train.episodes; ++ep) {
    EpisodeRow row;
    row.episode = ep;
    row.epsilon = learner->epsilon();
    const bool record = (rc.every > 0 && ep % rc.every == 0) || (rc.last && ep == cfg.train.episodes);
    if (record) fs::create_directories(rec_dir);
    const EpisodeStats tr = run_episode(env, *learner, EpisodeMode::Train, env_seed + static_cast<std::uint64_t>(ep),
                                        record ? &recorder : nullptr, ep, "train");
    if (record) save_record(record_name("train", ep), recorder.record());
    const double ref = env.reference_length_m();
    row.steps = tr.steps;
    row.ret = tr.ret;
    row.success = tr.success();
    row.collision = is_collision(tr.outcome) ? to_string(tr.outcome) : "none";
    row.outcome = to_string(tr.outcome);
    row.illegal_actions = tr.illegal;
    row.filtered_actions = tr.filtered;
    row.path_length = tr.path_m / cell;
    row.path_m = tr.path_m;
    row.time_s = tr.time_s;
    row.spl = spl(tr.success(), ref, tr.path_m);
    total_steps += tr.steps;
    env_steps_all += tr.steps;
    if (ep % cfg.train.eval_every == 0) {
      const bool rec_eval = record && rc.eval;
      const EpisodeStats ev = run_episode(eval_env, *learner, EpisodeMode::Eval, eval_seed,
                                          rec_eval ? &recorder : nullptr, ep, "eval");
      if (rec_eval) save_record(record_name("eval", ep), recorder.record());
      const double eref = eval_env.reference_length_m();
      env_steps_all += ev.steps;
      row.evaluated = true;
      row.eval_success = ev.success();
      row.eval_path_length = ev.path_m / cell;
      row.eval_return = ev.ret;
      row.eval_steps = ev.steps;
      row.eval_collision = is_collision(ev.outcome) ? to_string(ev.outcome) : "none";
      row.eval_outcome = to_string(ev.outcome);
      row.eval_path_m = ev.path_m;
      row.eval_time_s = ev.time_s;
      row.eval_spl = spl(ev.success(), eref, ev.path_m);
      row.eval_reference_m = eref;
    }
    stats.clear();
    learner->drain_stats(stats);
    for (const auto& st : stats)
      train_csv << ep << "," << st.updates << "," << num(st.critic_loss) << "," << num(st.actor_loss) << ","
                << num(st.mean_q) << "," << num(st.epsilon) << "," << num(st.noise_scale) << "\n";
    if (test_env && ep % cfg.train.test_every == 0) {
      const EvalSummary t = evaluate(*test_env, *learner, cfg.train.test_episodes, cfg.seed, cfg);
      env_steps_all += t.steps;
      eval_csv << ep << "," << t.episodes << "," << num(t.success_rate) << "," << num(t.success_lo) << ","
               << num(t.success_hi) << "," << num(t.rate(t.wall)) << "," << num(t.rate(t.obstacle)) << ","
               << num(t.rate(t.time_limit)) << "," << num(t.rate(t.diverged)) << "," << num(t.spl) << ","
               << num(t.mean_path_m) << "," << num(t.mean_time_to_goal_s) << "\n";
      eval_csv.flush();
    }
    row.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    row.cpu_time_s = cpu_seconds() - cpu0;
    csv << csv_row(row);
    csv.flush();  // a run's progress is readable while it runs
    train_csv.flush();
    recent_sum += (row.eval_success ? 1 : 0) - recent[ep % kConvergeRun];
    recent[ep % kConvergeRun] = row.eval_success ? 1 : 0;
    res.rows.push_back(row);
    progress.update(ep, recent_sum / static_cast<double>(std::min(ep, kConvergeRun)));
  }
  csv.close();
  if (!csv) throw std::runtime_error(res.dir + "/episodes.csv: write failed");
  train_csv.close();
  if (!train_csv) throw std::runtime_error(res.dir + "/train.csv: write failed");
  if (eval_csv.is_open()) {
    eval_csv.close();
    if (!eval_csv) throw std::runtime_error(res.dir + "/eval.csv: write failed");
  }
  progress.finish(cfg.train.episodes, recent_sum / static_cast<double>(std::min(cfg.train.episodes, kConvergeRun)));

  std::ostringstream ck;
  learner->save(ck);
  write_file_atomic(fs::path(res.dir) / "checkpoint.bin", ck.str());

  res.metrics = compute_metrics(res.rows, res.reference_m);
  res.total_steps = total_steps;
  const RunMetrics& m = res.metrics;
  nlohmann::json j;
  j["config_file"] = cfg.file;
  j["world"] = cfg.world;
  j["agent"] = cfg.agent.type;
  j["seed"] = cfg.seed;
  j["git_revision"] = git_revision();
  j["episodes"] = m.episodes;
  j["final_success"] = m.final_success;
  j["converged"] = m.converged;
  j["episodes_to_converge"] = m.episodes_to_converge;
  j["path_ratio"] = std::isfinite(m.path_ratio) ? nlohmann::json(m.path_ratio) : nlohmann::json(nullptr);
  j["cpu_s_to_converge"] = m.cpu_s_to_converge;
  j["illegal_action_rate"] = m.illegal_action_rate;
  j["optimal_length_cells"] = res.reference_m / cell;
  j["reference_length_m"] = res.reference_m;
  j["total_steps"] = total_steps;
  j["wall_time_s"] = res.rows.back().wall_time_s;
  j["cpu_time_s"] = res.rows.back().cpu_time_s;
  j["steps_per_cpu_second"] = res.rows.back().cpu_time_s > 0 ? static_cast<double>(total_steps) / res.rows.back().cpu_time_s : 0.0;
  // Every env step of the run (demonstrations, training, evaluations) over its wall time.
  j["env_steps"] = env_steps_all;
  j["steps_per_second"] = res.rows.back().wall_time_s > 0 ? static_cast<double>(env_steps_all) / res.rows.back().wall_time_s : 0.0;
  j["tier"] = cfg.tier;
  write_file_atomic(fs::path(res.dir) / "summary.json", j.dump(2) + "\n");
  return res;
}

LoadedRun load_checkpoint(const std::string& checkpoint, const std::vector<std::string>& worlds, bool random_pairs) {
  const fs::path dir = fs::path(checkpoint).parent_path();
  const std::string cfg_file = (dir / "config.resolved.yaml").string();
  if (!fs::exists(checkpoint)) throw InputError(checkpoint + ": checkpoint not found");
  if (!fs::exists(cfg_file))
    throw InputError(checkpoint + ": no config.resolved.yaml beside it (a checkpoint is read with its run folder's config)");
  LoadedRun r;
  r.cfg = load_run_config(cfg_file);
  if (!worlds.empty()) {
    for (const auto& w : worlds)
      if (!fs::exists(w)) throw InputError("--world " + w + ": file not found");
    r.cfg.world = fs::absolute(worlds.front()).lexically_normal().string();
    r.cfg.worlds.clear();
    for (const auto& w : worlds) r.cfg.worlds.push_back(fs::absolute(w).lexically_normal().string());
  }
  if (random_pairs && r.cfg.tier != "physics")
    throw InputError("--random-pairs: only for physics-tier runs (the grid tier has one start)");
  // The world's start and goal unless asked for pairs, whatever the run trained on.
  r.cfg.robot.starts.random = random_pairs;
  r.env = make_env(r.cfg);
  r.learner = make_learner(r.cfg, r.env->spec());
  std::istringstream in(read_text_file(checkpoint));
  try {
    r.learner->load(in);
  } catch (const std::runtime_error& e) {
    throw InputError(checkpoint + ": " + e.what());
  }
  return r;
}

EvalSummary evaluate(Env& env, agent::Learner& learner, int episodes, std::uint64_t seed, const RunConfig& cfg,
                     const std::string& record_dir, int record) {
  RLNAV_CHECK(episodes > 0);
  EvalSummary s;
  s.episodes = episodes;
  const std::uint64_t base = derive_seed(seed, "test");
  std::optional<Recorder> rec;
  if (!record_dir.empty() && record > 0) {
    rec.emplace(make_recorder(cfg, env));
    fs::create_directories(record_dir);
  }
  double path = 0, time = 0, spl_sum = 0;
  for (int i = 0; i < episodes; ++i) {
    const bool keep = rec && i < record;
    const EpisodeStats e = run_episode(env, learner, EpisodeMode::Eval, base + static_cast<std::uint64_t>(i),
                                       keep ? &*rec : nullptr, i, "eval");
    if (keep) {
      char b[64];
      std::snprintf(b, sizeof b, "test_%06d.json", i);
      save_record((fs::path(record_dir) / b).string(), rec->record());
    }
    s.steps += e.steps;
    switch (e.outcome) {
      case Outcome::Goal:
        ++s.successes;
        path += e.path_m;
        time += e.time_s;
        break;
      case Outcome::Wall: ++s.wall; break;
      case Outcome::Obstacle: ++s.obstacle; break;
      case Outcome::TimeLimit: ++s.time_limit; break;
      case Outcome::Diverged: ++s.diverged; break;
      case Outcome::None: break;
    }
    spl_sum += spl(e.success(), env.reference_length_m(), e.path_m);
  }
  s.success_rate = s.rate(s.successes);
  std::tie(s.success_lo, s.success_hi) = wilson_ci(s.successes, episodes);
  s.spl = spl_sum / episodes;
  s.mean_path_m = s.successes ? path / s.successes : std::nan("");
  s.mean_time_to_goal_s = s.successes ? time / s.successes : std::nan("");
  return s;
}

EpisodeRecord greedy_episode(const std::string& checkpoint, const std::string& world_file, bool lidar) {
  LoadedRun r = load_checkpoint(checkpoint, world_file.empty() ? std::vector<std::string>{} : std::vector<std::string>{world_file});
  RunConfig rc = r.cfg;
  rc.record.lidar = lidar;
  Recorder recorder = make_recorder(rc, *r.env);
  run_episode(*r.env, *r.learner, EpisodeMode::Eval, derive_seed(r.cfg.seed, "eval"), &recorder, r.cfg.train.episodes,
              "greedy");
  return recorder.record();
}

}  // namespace rlnav::exp
