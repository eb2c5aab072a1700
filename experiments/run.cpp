#include "experiments/run.hpp"

#include <time.h>

#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/error.hpp"
#include "core/fs.hpp"
#include "experiments/progress.hpp"
#include "rlnav_git_revision.hpp"
#include "sim/plan/astar.hpp"
#include "sim/world/moves.hpp"

namespace rlnav::exp {

namespace fs = std::filesystem;

std::string git_revision() { return RLNAV_GIT_REVISION; }

static double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

std::unique_ptr<agent::Learner> make_learner(const RunConfig& cfg, const GridEnv& env) {
  const std::uint64_t seed = derive_seed(cfg.seed, "learner");
  if (cfg.agent.is_tabular())
    return std::make_unique<agent::TabularLearner>(env.num_states(), env.num_actions(), cfg.agent.tabular, seed);
  return agent::make_ddpg(env.feature_dim(), 2, cfg.agent.ddpg, seed);
}

static agent::Observation view(const GridObservation& o) {
  return {o.state, o.features.data(), static_cast<int>(o.features.size())};
}

static void set_move(agent::Action& a, int move) {
  if (a.index >= 0) {
    a.index = move;
  } else {
    a.value.resize(2);
    a.value[0] = static_cast<float>(std::cos(move * M_PI / 4.0));
    a.value[1] = static_cast<float>(std::sin(move * M_PI / 4.0));
  }
}

// The legal move nearest in angle; ties go counter-clockwise. -1 when boxed in.
static int nearest_legal(const GridEnv& env, int move) {
  for (int k = 1; k <= 4; ++k)
    for (int s : {k, -k}) {
      const int m = ((move + s) % kNumMoves + kNumMoves) % kNumMoves;
      if (env.legal(m)) return m;
    }
  return -1;
}

static int to_move(const agent::Action& a) {
  if (a.index >= 0) return a.index;
  RLNAV_CHECK(a.value.size() >= 2);
  return move_from_direction(a.value[0], a.value[1]);
}

EpisodeStats run_episode(GridEnv& env, agent::Learner& learner, bool explore, bool filter_illegal,
                         std::uint64_t seed, GridRecorder* recorder, int episode, const char* kind) {
  EpisodeStats s;
  GridObservation obs = env.reset(seed);
  if (recorder) recorder->begin(env, episode, kind);
  if (explore) learner.begin_episode();
  for (;;) {
    const agent::Observation o = view(obs);
    // The learner is told the action it proposed: the filter is part of the dynamics it
    // learns, so a critic is never asked to extrapolate to proposals it saw replaced.
    const agent::Action a = learner.act(o, explore);
    int move = to_move(a);
    if (!env.legal(move)) {
      ++s.illegal;
      if (filter_illegal) {
        const int m = nearest_legal(env, move);
        if (m >= 0) {
          move = m;
          ++s.filtered;
        }
      }
    }
    GridStep st = env.step(move);
    s.ret += st.reward;
    if (explore) learner.observe(o, a, st.reward, view(st.obs), st.terminated, st.truncated);
    if (recorder) recorder->step(env, move, st.reward, st.info, st.terminated, st.truncated);
    obs = std::move(st.obs);
    if (st.terminated || st.truncated) {
      s.steps = st.info.steps;
      s.success = st.info.goal_reached;
      s.collision = st.info.collision;
      s.path_length = st.info.path_length;
      break;
    }
  }
  if (explore) learner.end_episode({s.success, s.ret, s.steps});
  return s;
}

// A priori knowledge: planner episodes along the static A* path, fed as ordinary transitions.
static void feed_demonstrations(GridEnv& env, agent::Learner& learner, const GridPath& path, int count,
                                std::uint64_t seed) {
  for (int d = 0; d < count; ++d) {
    GridObservation obs = env.reset(seed + static_cast<std::uint64_t>(d));
    learner.begin_episode();
    for (std::size_t i = 1; i < path.cells.size(); ++i) {
      int move = -1;
      for (int m = 0; m < kNumMoves; ++m)
        if (path.cells[i - 1].x + kMoveDx[m] == path.cells[i].x && path.cells[i - 1].y + kMoveDy[m] == path.cells[i].y)
          move = m;
      RLNAV_CHECK(move >= 0);
      agent::Action a;
      set_move(a, move);
      const agent::Observation o = view(obs);
      GridStep st = env.step(move);
      learner.observe(o, a, st.reward, view(st.obs), st.terminated, st.truncated);
      obs = std::move(st.obs);
      if (st.terminated || st.truncated) break;
    }
  }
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
  const auto world = load_world(cfg.world);
  GridEnv env(world, cfg.reward, cfg.tabular_state), eval_env(world, cfg.reward, cfg.tabular_state);
  const auto opt_path = astar(world->map, world->start, world->goal);
  RLNAV_CHECK(opt_path.has_value());  // GridEnv's constructor checked reachability
  auto learner = make_learner(cfg, env);

  const std::string stem = fs::path(cfg.file).stem().string();
  RunResult res;
  res.optimal_length = opt_path->length;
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

  const auto t0 = std::chrono::steady_clock::now();
  const double cpu0 = cpu_seconds();
  if (cfg.prior.demonstrations > 0)
    feed_demonstrations(env, *learner, *opt_path, cfg.prior.demonstrations, derive_seed(cfg.seed, "demo"));

  Progress progress(opt.label.empty() ? stem : opt.label, cfg.train.episodes, opt.quiet, cfg.train.progress_every);
  const std::uint64_t env_seed = derive_seed(cfg.seed, "env"), eval_seed = derive_seed(cfg.seed, "eval");
  int recent[kConvergeRun] = {};
  int recent_sum = 0;
  long long total_steps = 0;
  const RecordConfig& rc = cfg.record;
  GridRecorder recorder(env, cfg.world, rc.lidar);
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
    const EpisodeStats tr = run_episode(env, *learner, true, cfg.prior.filter_illegal,
                                        env_seed + static_cast<std::uint64_t>(ep), record ? &recorder : nullptr, ep, "train");
    if (record) save_record(record_name("train", ep), recorder.record());
    row.steps = tr.steps;
    row.ret = tr.ret;
    row.success = tr.success;
    row.collision = to_string(tr.collision);
    row.illegal_actions = tr.illegal;
    row.filtered_actions = tr.filtered;
    row.path_length = tr.path_length;
    total_steps += tr.steps;
    if (ep % cfg.train.eval_every == 0) {
      const bool rec_eval = record && rc.eval;
      const EpisodeStats ev = run_episode(eval_env, *learner, false, cfg.prior.filter_illegal, eval_seed,
                                          rec_eval ? &recorder : nullptr, ep, "eval");
      if (rec_eval) save_record(record_name("eval", ep), recorder.record());
      row.evaluated = true;
      row.eval_success = ev.success;
      row.eval_path_length = ev.path_length;
      row.eval_return = ev.ret;
      row.eval_steps = ev.steps;
      row.eval_collision = to_string(ev.collision);
    }
    row.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    row.cpu_time_s = cpu_seconds() - cpu0;
    csv << csv_row(row);
    recent_sum += (row.eval_success ? 1 : 0) - recent[ep % kConvergeRun];
    recent[ep % kConvergeRun] = row.eval_success ? 1 : 0;
    res.rows.push_back(row);
    progress.update(ep, recent_sum / static_cast<double>(std::min(ep, kConvergeRun)));
  }
  csv.close();
  if (!csv) throw std::runtime_error(res.dir + "/episodes.csv: write failed");
  progress.finish(cfg.train.episodes, recent_sum / static_cast<double>(std::min(cfg.train.episodes, kConvergeRun)));

  std::ostringstream ck;
  learner->save(ck);
  write_file_atomic(fs::path(res.dir) / "checkpoint.bin", ck.str());

  res.metrics = compute_metrics(res.rows, res.optimal_length);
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
  j["optimal_length_cells"] = res.optimal_length;
  j["total_steps"] = total_steps;
  j["wall_time_s"] = res.rows.back().wall_time_s;
  j["cpu_time_s"] = res.rows.back().cpu_time_s;
  j["steps_per_cpu_second"] = res.rows.back().cpu_time_s > 0 ? static_cast<double>(total_steps) / res.rows.back().cpu_time_s : 0.0;
  write_file_atomic(fs::path(res.dir) / "summary.json", j.dump(2) + "\n");
  return res;
}

EpisodeRecord greedy_episode(const std::string& checkpoint, const std::string& world_file, bool lidar) {
  const fs::path dir = fs::path(checkpoint).parent_path();
  const std::string cfg_file = (dir / "config.resolved.yaml").string();
  if (!fs::exists(checkpoint)) throw InputError(checkpoint + ": checkpoint not found");
  if (!fs::exists(cfg_file))
    throw InputError(checkpoint + ": no config.resolved.yaml beside it (a checkpoint is read with its run folder's config)");
  RunConfig cfg = load_run_config(cfg_file);
  if (!world_file.empty()) cfg.world = world_file;
  const auto world = load_world(cfg.world);
  GridEnv env(world, cfg.reward, cfg.tabular_state);
  auto learner = make_learner(cfg, env);
  std::istringstream in(read_text_file(checkpoint));
  try {
    learner->load(in);
  } catch (const std::runtime_error& e) {
    throw InputError(checkpoint + ": " + e.what());
  }
  GridRecorder recorder(env, cfg.world, lidar);
  run_episode(env, *learner, false, cfg.prior.filter_illegal, derive_seed(cfg.seed, "eval"), &recorder,
              cfg.train.episodes, "greedy");
  return recorder.record();
}

}  // namespace rlnav::exp
