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

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <map>
#include <streambuf>

#include "core/error.hpp"
#include "core/text.hpp"
#include "core/fs.hpp"
#include "core/serial.hpp"
#include "experiments/checkpoint.hpp"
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
    // Sizes are checked before anything is allocated (README, "Limits").
    if (spec.num_states * spec.num_actions > kMaxTabularEntries)
      throw InputError(cfg.file + ": key 'env.tabular_state': " + std::to_string(spec.num_states) + " states x " +
                       std::to_string(spec.num_actions) + " actions exceed the Q-table limit of " +
                       std::to_string(kMaxTabularEntries) + " entries (the moving obstacles' motion repeats only " +
                       "after many steps; tabular_state: cell, or simpler speed ratios)");
    return std::make_unique<agent::TabularLearner>(static_cast<int>(spec.num_states), spec.num_actions, cfg.agent.tabular, seed);
  }
  // The replay buffer holds s, a, r, s2 and flags per transition as floats (plus PER's tree).
  const double floats = 2.0 * static_cast<double>(spec.observation.size()) + static_cast<double>(spec.action.size()) + 3.0;
  const double bytes = static_cast<double>(cfg.agent.ddpg.buffer) * (floats * 4.0 + 16.0);
  if (bytes > kMaxReplayBytes)
    throw InputError(cfg.file + ": key 'agent.buffer': " + std::to_string(cfg.agent.ddpg.buffer) + " transitions of " +
                     std::to_string(spec.observation.size()) + "-float observations take " +
                     std::to_string(static_cast<long long>(bytes / (1 << 20))) + " MiB; the limit is " +
                     std::to_string(static_cast<long long>(kMaxReplayBytes / (1 << 20))) + " MiB");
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

namespace {

void check_observation(const Env& env, const TimeStep& ts) {
  const std::vector<float>& o = *ts.obs;
  for (std::size_t i = 0; i < o.size(); ++i)
    if (!std::isfinite(o[i])) {
      const auto& names = env.spec().observation.names;
      throw std::runtime_error("step " + std::to_string(ts.info.steps) + ": observation '" +
                               (i < names.size() ? names[i] : std::to_string(i)) + "' is not finite (" +
                               std::to_string(o[i]) + ")");
    }
  if (!std::isfinite(ts.reward)) throw std::runtime_error("step " + std::to_string(ts.info.steps) + ": reward is not finite");
}

}  // namespace

EpisodeStats run_episode(Env& env, agent::Learner& learner, EpisodeMode mode, std::uint64_t seed, Recorder* recorder,
                         int episode, const char* kind, EpisodeControl* ctl) {
  EpisodeStats s;
  TimeStep ts = env.reset(seed);
  check_observation(env, ts);
  std::vector<float> obs = *ts.obs;
  int state = ts.state;
  if (recorder) recorder->begin(env, episode, kind);
  const bool learn = mode != EpisodeMode::Eval;
  const bool resumed = ctl && ctl->replay && !ctl->replay->empty();
  if (learn && !resumed) learner.begin_episode();
  auto account = [&](const EnvAction& a) {
    s.illegal += ts.info.illegal;
    s.filtered += ts.info.filtered;
    s.ret += ts.reward;
    if (recorder) recorder->step(env, ts);
    if (ctl && ctl->log) ctl->log->push_back(a);
    obs = *ts.obs;
    state = ts.state;
    if (ctl && ctl->step_counter && ++*ctl->step_counter == ctl->kill_after_steps) ::raise(SIGKILL);
  };
  bool done = false;
  if (resumed)
    for (const EnvAction& a : *ctl->replay) {
      ts = env.step(a);
      // The checkpoint was taken between steps, so no replayed step may end the episode.
      if (ts.terminated || ts.truncated)
        throw std::runtime_error("resume: the replayed episode ended at step " + std::to_string(ts.info.steps) +
                                 " before the checkpoint's " + std::to_string(ctl->replay->size()) +
                                 " steps (the env is not deterministic, or the world files changed)");
      account(a);
    }
  EnvAction ea;
  while (!done) {
    if (ctl && ctl->stop && *ctl->stop) {
      ctl->interrupted = true;
      break;
    }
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
    check_observation(env, ts);
    if (learn) learner.observe(o, a, ts.reward, view(*ts.obs, ts.state), ts.terminated, ts.truncated);
    done = ts.terminated || ts.truncated;
    if (done) s.outcome = ts.info.outcome;
    account(ea);
  }
  s.steps = ts.info.steps;
  s.path_m = ts.info.path_m;
  s.time_s = ts.info.time_s;
  if (mode == EpisodeMode::Train && !(ctl && ctl->interrupted)) learner.end_episode({s.success(), s.ret, s.steps});
  return s;
}

static std::string num(double v) { return csv_number(v); }

static std::string timestamp() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  localtime_r(&t, &tm);
  char b[32];
  std::strftime(b, sizeof b, "%Y%m%d-%H%M%S", &tm);
  return b;
}

namespace {

// The training-time test set (eval.csv, train.keep_best) has seeds of its own, apart from those
// `rlnav eval --seed S` draws for any S a user would pick, so a kept policy is never chosen on the
// episodes it is then scored on.
std::uint64_t validation_seed(std::uint64_t run_seed) { return derive_seed(run_seed, "validation"); }

constexpr std::uint32_t kLoopMagic = 0x4c4f5033;  // "LOP3": with the kept policy
const char* const kRunFiles[] = {"episodes.csv", "train.csv", "eval.csv", "checkpoint.bin", "summary.json",
                                 "config.resolved.yaml"};

// Where the loop stands between two steps; everything here is identical between identical runs.
struct LoopState {
  enum Phase : std::uint8_t { Start = 0, InEpisode = 1, TrainDone = 2, EvalDone = 3 };
  int episode = 1;      // the training episode to run, or in progress
  int demos_done = 0;   // while < prior.demonstrations, the episode in progress is a demonstration
  Phase phase = Start;
  std::vector<EnvAction> actions;  // InEpisode: the steps taken so far
  EpisodeRow row;                  // TrainDone / EvalDone: the row so far
  int recent[kConvergeRun] = {};
  int recent_sum = 0;
  long long total_steps = 0, env_steps_all = 0;
  long long demo_steps = 0, test_steps = 0;  // parts of env_steps_all
  std::vector<EpisodeRow> rows;
  // train.keep_best: the policy (Learner::save) of the best test so far, and its scores.
  std::string best_policy;
  int best_episode = 0;
  double best_success = -1, best_spl = -1;
};

void put_row(std::ostream& o, const EpisodeRow& r) {
  put(o, r.episode);
  put(o, r.steps);
  put(o, r.ret);
  put<std::uint8_t>(o, r.success);
  put_string(o, r.collision);
  put(o, r.illegal_actions);
  put(o, r.filtered_actions);
  put(o, r.path_length);
  put_string(o, r.outcome);
  put(o, r.path_m);
  put(o, r.time_s);
  put(o, r.spl);
  put(o, r.epsilon);
  put<std::uint8_t>(o, r.evaluated);
  put<std::uint8_t>(o, r.eval_success);
  put(o, r.eval_path_length);
  put(o, r.eval_return);
  put(o, r.eval_steps);
  put_string(o, r.eval_collision);
  put_string(o, r.eval_outcome);
  put(o, r.eval_path_m);
  put(o, r.eval_time_s);
  put(o, r.eval_spl);
  put(o, r.eval_reference_m);
}

EpisodeRow get_row(std::istream& i) {
  EpisodeRow r;
  get(i, r.episode);
  get(i, r.steps);
  get(i, r.ret);
  r.success = get<std::uint8_t>(i) != 0;
  r.collision = get_string(i, 64);
  get(i, r.illegal_actions);
  get(i, r.filtered_actions);
  get(i, r.path_length);
  r.outcome = get_string(i, 64);
  get(i, r.path_m);
  get(i, r.time_s);
  get(i, r.spl);
  get(i, r.epsilon);
  r.evaluated = get<std::uint8_t>(i) != 0;
  r.eval_success = get<std::uint8_t>(i) != 0;
  get(i, r.eval_path_length);
  get(i, r.eval_return);
  get(i, r.eval_steps);
  r.eval_collision = get_string(i, 64);
  r.eval_outcome = get_string(i, 64);
  get(i, r.eval_path_m);
  get(i, r.eval_time_s);
  get(i, r.eval_spl);
  get(i, r.eval_reference_m);
  return r;
}

std::string encode_loop(const LoopState& L) {
  std::ostringstream o;
  put(o, kLoopMagic);
  put(o, L.episode);
  put(o, L.demos_done);
  put<std::uint8_t>(o, L.phase);
  put<std::uint64_t>(o, L.actions.size());
  for (const auto& a : L.actions) {
    put(o, a.index);
    put_vector(o, a.value);
  }
  put_row(o, L.row);
  put(o, L.recent);
  put(o, L.recent_sum);
  put(o, L.total_steps);
  put(o, L.env_steps_all);
  put(o, L.demo_steps);
  put(o, L.test_steps);
  put<std::uint64_t>(o, L.rows.size());
  for (const auto& r : L.rows) put_row(o, r);
  put_string(o, L.best_policy);
  put(o, L.best_episode);
  put(o, L.best_success);
  put(o, L.best_spl);
  return o.str();
}

LoopState decode_loop(const std::string& s, const RunConfig& cfg) {
  std::istringstream i(s);
  LoopState L;
  if (get<std::uint32_t>(i) != kLoopMagic) throw std::runtime_error("loop state has an unknown format");
  get(i, L.episode);
  get(i, L.demos_done);
  const auto ph = get<std::uint8_t>(i);
  if (ph > LoopState::EvalDone) throw std::runtime_error("loop state has an unknown phase");
  L.phase = static_cast<LoopState::Phase>(ph);
  const auto na = get<std::uint64_t>(i);
  if (na > 100000000) throw std::runtime_error("loop state has too many actions");
  L.actions.resize(na);
  for (auto& a : L.actions) {
    get(i, a.index);
    get_vector(i, a.value, 1024);
  }
  L.row = get_row(i);
  get(i, L.recent);
  get(i, L.recent_sum);
  get(i, L.total_steps);
  get(i, L.env_steps_all);
  get(i, L.demo_steps);
  get(i, L.test_steps);
  const auto nr = get<std::uint64_t>(i);
  if (nr > static_cast<std::uint64_t>(cfg.train.episodes)) throw std::runtime_error("loop state has more rows than episodes");
  for (std::uint64_t k = 0; k < nr; ++k) L.rows.push_back(get_row(i));
  L.best_policy = get_string(i, 1ull << 32);
  get(i, L.best_episode);
  get(i, L.best_success);
  get(i, L.best_spl);
  if (L.best_episode < 0 || L.best_episode >= L.episode + 1 || (L.best_episode > 0) != !L.best_policy.empty())
    throw std::runtime_error("loop state has an inconsistent kept policy");
  if (L.episode < 1 || L.episode > cfg.train.episodes + 1 || L.rows.size() != static_cast<std::size_t>(L.episode - 1) ||
      L.demos_done < 0 || L.demos_done > cfg.prior.demonstrations)
    throw std::runtime_error("loop state is inconsistent with the config (episode " + std::to_string(L.episode) + ")");
  return L;
}

// Elapsed times and file sizes: they differ between identical runs, so outside the state hash.
struct Times {
  double wall_s = 0, cpu_s = 0;
  std::uint64_t bytes[3] = {0, 0, 0};   // episodes.csv, train.csv, eval.csv
  std::vector<double> row_wall, row_cpu;
};

std::string encode_times(const Times& t) {
  std::ostringstream o;
  put(o, t.wall_s);
  put(o, t.cpu_s);
  put(o, t.bytes);
  put_vector(o, t.row_wall);
  put_vector(o, t.row_cpu);
  return o.str();
}

Times decode_times(const std::string& s) {
  std::istringstream i(s);
  Times t;
  get(i, t.wall_s);
  get(i, t.cpu_s);
  get(i, t.bytes);
  get_vector(i, t.row_wall);
  get_vector(i, t.row_cpu);
  return t;
}

// An input stream over bytes already in memory (a checkpoint's learner section), without a copy.
struct MemBuf : std::streambuf {
  MemBuf(const char* p, std::size_t n) {
    char* b = const_cast<char*>(p);
    setg(b, b, b + n);
  }
};

long long env_ll(const char* name) {
  const char* v = std::getenv(name);
  return v ? std::atoll(v) : 0;
}

class Trainer {
 public:
  Trainer(const RunConfig& cfg, std::string dir, const RunOptions& opt) : cfg_(cfg), opt_(opt) {
    res_.dir = std::move(dir);
  }

  // A fresh run: creates and locks the folder, writes the resolved config and an initial checkpoint.
  void start() {
    std::error_code ec;
    fs::create_directories(res_.dir, ec);
    if (ec) throw InputError(res_.dir + ": cannot create run folder (" + ec.message() + ")");
    lock_ = std::make_unique<DirLock>(res_.dir, ".rlnav.lock", "run folder");
    for (const char* f : kRunFiles)
      if (fs::exists(fs::path(res_.dir) / f, ec))
        throw InputError(res_.dir + ": already holds run files (" + f + "); continue it with rlnav run --resume " + res_.dir +
                         ", or choose another --out");
    // The folder's files name the worlds relative to it where that survives a move (portable_path).
    cfg_.world_text = portable_path(cfg_.world, res_.dir);
    cfg_.worlds_text.clear();
    for (const auto& w : cfg_.worlds) cfg_.worlds_text.push_back(portable_path(w, res_.dir));
    build();
    write_resolved_config();
    open_files(true);
    checkpoint();
  }

  // A resumed run: locks the folder, checks and reads the checkpoint, cuts the CSVs back to it.
  void resume(const ResumeOptions& ro) {
    std::error_code ec;
    if (!fs::is_directory(res_.dir, ec)) throw InputError(res_.dir + ": no such run folder");
    lock_ = std::make_unique<DirLock>(res_.dir, ".rlnav.lock", "run folder");
    const std::string ck = (fs::path(res_.dir) / "checkpoint.bin").string();
    if (!fs::exists(ck, ec))
      throw InputError(res_.dir + ": no checkpoint.bin to resume from (not a run folder, or the run was killed before "
                                  "its first checkpoint: start it again)");
    Checkpoint c = read_checkpoint(ck);
    // Checkpoints name the worlds as the folder's config does (older ones: absolute paths).
    const std::string now = canonical_yaml(cfg_, true);
    if (now != c.sections.config && canonical_yaml(cfg_) != c.sections.config) {
      const auto diff = config_diff(c.sections.config, now);
      std::string list;
      bool results_change = false;
      for (const auto& d : diff) {
        list += "\n  " + d;
        results_change |= !is_operational_key(d.substr(0, d.find(':')));
      }
      if (results_change && !ro.allow_config_change)
        throw InputError(res_.dir + ": the config differs from the checkpoint's:" + list +
                         "\n(resuming with changed settings needs --allow-config-change)");
      changes_ = list;
      changed_ = true;
    }
    try {
      L_ = decode_loop(c.sections.loop, cfg_);
      T_ = decode_times(c.sections.times);
    } catch (const std::runtime_error& e) {
      throw InputError(ck + ": " + e.what());
    }
    last_checkpoint_ = describe(L_);
    if (T_.row_wall.size() != L_.rows.size() || T_.row_cpu.size() != L_.rows.size())
      throw InputError(ck + ": timing section does not match the loop state");
    for (std::size_t k = 0; k < L_.rows.size(); ++k) {
      L_.rows[k].wall_time_s = T_.row_wall[k];
      L_.rows[k].cpu_time_s = T_.row_cpu[k];
    }
    build();
    MemBuf mb(c.data.data() + c.learner_offset, c.data.size() - c.learner_offset);
    std::istream in(&mb);
    try {
      learner_->load_state(in);
    } catch (const std::runtime_error& e) {
      throw InputError(ck + ": " + e.what());
    }
    if (in.peek() != std::char_traits<char>::eof()) throw InputError(ck + ": learner state has trailing bytes");
    if (changed_) {
      std::ofstream log(fs::path(res_.dir) / "resume_changes.log", std::ios::app);
      log << timestamp() << ": resumed at episode " << L_.episode << " with a changed config:" << changes_ << "\n";
      log.close();
      if (!log) throw std::runtime_error(res_.dir + "/resume_changes.log: write failed");
      write_resolved_config();
    }
    // Cut the CSVs back to the checkpoint: nothing after it survives, nothing before it is lost.
    const char* names[3] = {"episodes.csv", "train.csv", "eval.csv"};
    for (int k = 0; k < 3; ++k) {
      const fs::path f = fs::path(res_.dir) / names[k];
      if (k == 2 && cfg_.train.test_every <= 0) continue;
      const auto size = fs::exists(f, ec) ? fs::file_size(f, ec) : 0;
      if (k == 0 && size > 0) {
        // Rows of another schema would be appended under this header: refused.
        std::ifstream csv(f);
        std::string head;
        std::getline(csv, head);
        if (head + "\n" != csv_header())
          throw InputError(f.string() + ": its columns are not this rlnav's (schema_version " + std::to_string(kResultsSchema) +
                           "): the run was started by another version; continue it with that one");
      }
      if (!fs::exists(f) || size < T_.bytes[k])
        throw InputError(f.string() + ": shorter than at the checkpoint (" + std::to_string(size) + " < " +
                         std::to_string(T_.bytes[k]) + " bytes): the run folder was changed");
      fs::resize_file(f, T_.bytes[k], ec);
      if (ec) throw std::runtime_error(f.string() + ": cannot cut back to the checkpoint (" + ec.message() + ")");
    }
    // Temp files of a write the kill interrupted.
    for (const auto& e : fs::directory_iterator(res_.dir))
      if (e.path().filename().string().find(".tmp") != std::string::npos) fs::remove(e.path(), ec);
    open_files(false);
    resumed_ = true;
  }

  bool finished() const { return L_.episode > cfg_.train.episodes; }

  // Failures inside the loop (non-finite values, a full disk) name the episode and leave the
  // last good checkpoint as it was.
  RunResult run() {
    try {
      return run_loop();
    } catch (const InputError&) {
      throw;
    } catch (const std::runtime_error& e) {
      std::string where = L_.demos_done < cfg_.prior.demonstrations
                              ? "demonstration " + std::to_string(L_.demos_done + 1)
                              : "episode " + std::to_string(L_.episode);
      throw std::runtime_error(where + ": " + e.what() + "\nthe run stopped; its last good checkpoint (" + last_checkpoint_ +
                               ") is intact: continue with rlnav run --resume " + res_.dir +
                               " (changed settings, a lower learning rate say, need --set ... --allow-config-change)");
    }
  }

 private:
  RunResult run_loop() {
    const std::string stem = fs::path(provenance_file()).stem().string();
    const auto t_start = std::chrono::steady_clock::now();
    const double cpu_start = cpu_seconds();
    base_wall_ = T_.wall_s;
    base_cpu_ = T_.cpu_s;
    t0_ = t_start;
    cpu0_ = cpu_start;
    last_checkpoint_wall_ = base_wall_;  // the start's (or the resumed) checkpoint, on this clock
    res_.reference_m = env_->reference_length_m();
    if (finished()) {
      res_.already_finished = fs::exists(fs::path(res_.dir) / "summary.json");
      finish();
      return res_;
    }
    kill_steps_ = env_ll("RLNAV_FAULT_KILL_AFTER_STEPS");
    kill_ckpt_ = env_ll("RLNAV_FAULT_KILL_IN_CHECKPOINT");
    EpisodeControl ctl;
    ctl.stop = opt_.stop;
    ctl.step_counter = &steps_here_;
    ctl.kill_after_steps = kill_steps_;
    const double cell = env_->world().map.resolution;

    // Demonstrations, before the first training episode.
    const std::uint64_t demo_seed = derive_seed(cfg_.seed, "demo");
    while (L_.demos_done < cfg_.prior.demonstrations) {
      std::vector<EnvAction> log;
      ctl.replay = &L_.actions;
      ctl.log = &log;
      ctl.interrupted = false;
      const EpisodeStats d = run_episode(*env_, *learner_, EpisodeMode::Demo,
                                         demo_seed + static_cast<std::uint64_t>(L_.demos_done), nullptr, 0, "demo", &ctl);
      if (ctl.interrupted) return interrupt(std::move(log), "demonstration " + std::to_string(L_.demos_done + 1));
      L_.actions.clear();
      L_.phase = LoopState::Start;
      L_.env_steps_all += d.steps;
      L_.demo_steps += d.steps;
      ++L_.demos_done;
      if (L_.demos_done == cfg_.prior.demonstrations) checkpoint();
    }

    Progress progress(opt_.label.empty() ? stem : opt_.label, cfg_.train.episodes, opt_.quiet, cfg_.train.progress_every,
                      L_.episode - 1);
    const std::uint64_t env_seed = derive_seed(cfg_.seed, "env"), eval_seed = derive_seed(cfg_.seed, "eval");
    const RecordConfig& rc = cfg_.record;
    const fs::path rec_dir = fs::path(res_.dir) / "recordings";
    auto record_name = [&](const char* kind, int ep) {
      char b[64];
      std::snprintf(b, sizeof b, "%s_%06d.json", kind, ep);
      return (rec_dir / b).string();
    };
    std::vector<agent::LearnerStats> stats;
    for (; L_.episode <= cfg_.train.episodes;) {
      const int ep = L_.episode;
      EpisodeRow& row = L_.row;
      const bool record = (rc.every > 0 && ep % rc.every == 0) || (rc.last && ep == cfg_.train.episodes);
      if (L_.phase == LoopState::Start || L_.phase == LoopState::InEpisode) {
        if (L_.phase == LoopState::Start) {
          row = EpisodeRow{};
          row.episode = ep;
          row.epsilon = learner_->epsilon();
        }
        if (record) fs::create_directories(rec_dir);
        std::vector<EnvAction> log;
        ctl.replay = &L_.actions;
        ctl.log = &log;
        ctl.interrupted = false;
        const EpisodeStats tr = run_episode(*env_, *learner_, EpisodeMode::Train, env_seed + static_cast<std::uint64_t>(ep),
                                            record ? &*recorder_ : nullptr, ep, "train", &ctl);
        if (ctl.interrupted) return interrupt(std::move(log), "episode " + std::to_string(ep) + ", step " + std::to_string(tr.steps));
        L_.actions.clear();
        if (record) save_record(record_name("train", ep), recorder_->record());
        const double ref = env_->reference_length_m();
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
        L_.total_steps += tr.steps;
        L_.env_steps_all += tr.steps;
        L_.phase = LoopState::TrainDone;
        learner_->check_finite();
      }
      ctl.replay = nullptr;
      ctl.log = nullptr;
      if (L_.phase == LoopState::TrainDone) {
        if (ep % cfg_.train.eval_every == 0) {
          const bool rec_eval = record && rc.eval;
          ctl.interrupted = false;
          const EpisodeStats ev = run_episode(*eval_env_, *learner_, EpisodeMode::Eval, eval_seed,
                                              rec_eval ? &*recorder_ : nullptr, ep, "eval", &ctl);
          if (ctl.interrupted) return interrupt({}, "the greedy evaluation after episode " + std::to_string(ep));
          if (rec_eval) save_record(record_name("eval", ep), recorder_->record());
          const double eref = eval_env_->reference_length_m();
          L_.env_steps_all += ev.steps;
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
        L_.phase = LoopState::EvalDone;
      }
      // EvalDone: the test set, then every line of this episode at once.
      std::string eval_line;
      if (test_env_ && ep % cfg_.train.test_every == 0) {
        ctl.interrupted = false;
        const EvalSummary t =
            evaluate(*test_env_, *learner_, cfg_.train.test_episodes, validation_seed(cfg_.seed), cfg_, {}, 0, &ctl);
        if (t.interrupted) return interrupt({}, "the test evaluation after episode " + std::to_string(ep));
        // Ties go to the later policy: it has trained longer on as good a record.
        const double spl_now = std::isfinite(t.spl) ? t.spl : 0.0;
        if (cfg_.train.keep_best &&
            (t.success_rate > L_.best_success || (t.success_rate == L_.best_success && spl_now >= L_.best_spl))) {
          std::ostringstream pol;
          learner_->save(pol);
          L_.best_policy = pol.str();
          L_.best_episode = ep;
          L_.best_success = t.success_rate;
          L_.best_spl = spl_now;
        }
        L_.env_steps_all += t.steps;
        L_.test_steps += t.steps;
        std::ostringstream e;
        e << ep << "," << t.episodes << "," << num(t.success_rate) << "," << num(t.success_lo) << "," << num(t.success_hi)
          << "," << num(t.rate(t.wall)) << "," << num(t.rate(t.obstacle)) << "," << num(t.rate(t.time_limit)) << ","
          << num(t.rate(t.diverged)) << "," << num(t.spl) << "," << num(t.mean_path_m) << ","
          << num(t.mean_time_to_goal_s) << "," << kResultsSchema << "\n";
        eval_line = e.str();
      }
      stats.clear();
      learner_->drain_stats(stats);
      std::ostringstream tl;
      for (const auto& st : stats)
        tl << ep << "," << st.updates << "," << num(st.critic_loss) << "," << num(st.actor_loss) << "," << num(st.mean_q)
           << "," << num(st.epsilon) << "," << num(st.noise_scale) << "," << kResultsSchema << "\n";
      row.wall_time_s = wall_now();
      row.cpu_time_s = cpu_now();
      append(csv_, "episodes.csv", csv_row(row));
      append(train_csv_, "train.csv", tl.str());
      if (!eval_line.empty()) append(eval_csv_, "eval.csv", eval_line);
      L_.recent_sum += (row.eval_success ? 1 : 0) - L_.recent[ep % kConvergeRun];
      L_.recent[ep % kConvergeRun] = row.eval_success ? 1 : 0;
      L_.rows.push_back(row);
      L_.row = EpisodeRow{};
      L_.phase = LoopState::Start;
      ++L_.episode;
      progress.update(ep, L_.recent_sum / static_cast<double>(std::min(ep, kConvergeRun)));
      const bool last = ep == cfg_.train.episodes;
      // train.keep_best: the run ends with the best tested policy (its replay, optimiser state and
      // schedules as they ended), so the final checkpoint is the policy the record chose.
      if (last && cfg_.train.keep_best && !L_.best_policy.empty()) {
        std::istringstream pol(L_.best_policy);
        learner_->load(pol);
      }
      bool wrote = false;
      if (last || (ep % cfg_.train.checkpoint_every == 0 &&
                   wall_now() - last_checkpoint_wall_ >= cfg_.train.checkpoint_interval_s)) {
        checkpoint();
        wrote = true;
      }
      if (!last && opt_.stop && *opt_.stop) {
        if (!wrote) checkpoint();
        res_.interrupted = *opt_.stop;
        res_.stopped_at = "the end of episode " + std::to_string(ep);
        res_.episodes_done = ep;
        return res_;
      }
    }
    progress.finish(cfg_.train.episodes, L_.recent_sum / static_cast<double>(std::min(cfg_.train.episodes, kConvergeRun)));
    finish();
    return res_;
  }

  // Where a checkpoint of this loop state stands, for messages.
  std::string describe(const LoopState& L) const {
    if (L.demos_done < cfg_.prior.demonstrations) return "in the demonstrations";
    if (L.phase != LoopState::Start) return "in episode " + std::to_string(L.episode);
    return L.episode == 1 ? "before the first episode" : "after episode " + std::to_string(L.episode - 1);
  }

  std::string provenance_file() const {
    const YAML::Node p = cfg_.node["provenance"];
    if (resumed_ && p && p["config_file"]) return p["config_file"].as<std::string>();
    return cfg_.file;
  }
  // The --set overrides the run started with (a resumed run: from its provenance).
  std::vector<std::string> provenance_overrides() const {
    const YAML::Node p = cfg_.node["provenance"];
    if (resumed_ && p && p["overrides"] && p["overrides"].IsSequence()) {
      std::vector<std::string> v;
      for (const auto& o : p["overrides"])
        if (o.IsScalar()) v.push_back(o.Scalar());
      v.insert(v.end(), cfg_.overrides.begin(), cfg_.overrides.end());  // a resume's own --set changes
      return v;
    }
    return cfg_.overrides;
  }

  void build() {
    if (cfg_.agent.is_tabular() && cfg_.prior.demonstrations > 0)
      throw InputError(cfg_.file + ": key 'prior.demonstrations': only for ddpg and td3 agents");
    env_ = make_env(cfg_);
    eval_env_ = make_env(cfg_);
    if (cfg_.train.test_every > 0) test_env_ = make_env(cfg_);
    learner_ = make_learner(cfg_, env_->spec());
    learner_->set_stats_every(cfg_.train.stats_every);
    recorder_.emplace(make_recorder(cfg_, *env_));
  }

  void write_resolved_config() {
    YAML::Node resolved = to_yaml(cfg_, true);
    resolved["provenance"]["world_absolute"] = cfg_.world;  // fallbacks when the relative paths are not there
    if (resolved["env"]["worlds"])
      for (const auto& w : cfg_.worlds) resolved["provenance"]["worlds_absolute"].push_back(w);
    resolved["provenance"]["git_revision"] = git_revision();
    resolved["provenance"]["config_file"] = provenance_file();
    for (const auto& o : provenance_overrides()) resolved["provenance"]["overrides"].push_back(o);
    YAML::Emitter em;
    em << resolved;
    write_file_atomic(fs::path(res_.dir) / "config.resolved.yaml", std::string(em.c_str()) + "\n");
  }

  void open_files(bool fresh) {
    const auto mode = fresh ? std::ios::trunc : std::ios::app;
    auto open = [&](std::ofstream& f, const char* name, const char* header) {
      f.open(fs::path(res_.dir) / name, std::ios::out | mode);
      if (!f) throw std::runtime_error(res_.dir + "/" + name + ": cannot open for writing (" + std::strerror(errno) + ")");
      if (fresh) append(f, name, header);
    };
    open(csv_, "episodes.csv", csv_header().c_str());
    open(train_csv_, "train.csv", "episode,updates,critic_loss,actor_loss,mean_q,epsilon,noise_scale,schema_version\n");
    if (cfg_.train.test_every > 0)
      open(eval_csv_, "eval.csv",
           "episode,test_episodes,success_rate,success_ci_low,success_ci_high,wall_rate,obstacle_rate,"
           "time_limit_rate,diverged_rate,spl,mean_path_m,mean_time_to_goal_s,schema_version\n");
  }

  // Flushed at once: a run's progress is readable while it runs, and a full disk is noticed here.
  void append(std::ofstream& f, const char* name, const std::string& text) {
    f << text;
    f.flush();
    if (!f) throw std::runtime_error(res_.dir + "/" + name + ": write failed (" + std::strerror(errno) +
                                     "); the last checkpoint is intact, resume with rlnav run --resume " + res_.dir);
  }

  double wall_now() const { return base_wall_ + std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count(); }
  double cpu_now() const { return base_cpu_ + cpu_seconds() - cpu0_; }

  std::uint64_t size_of(const std::ofstream& f, const char* name) const {
    if (!f.is_open()) return 0;
    std::error_code ec;
    const auto n = fs::file_size(fs::path(res_.dir) / name, ec);
    return ec ? 0 : n;
  }

  void checkpoint() {
    Times t;
    t.wall_s = wall_now();
    t.cpu_s = cpu_now();
    t.bytes[0] = size_of(csv_, "episodes.csv");
    t.bytes[1] = size_of(train_csv_, "train.csv");
    t.bytes[2] = size_of(eval_csv_, "eval.csv");
    for (const auto& r : L_.rows) {
      t.row_wall.push_back(r.wall_time_s);
      t.row_cpu.push_back(r.cpu_time_s);
    }
    CheckpointSections s{canonical_yaml(cfg_, true), encode_loop(L_), encode_times(t)};
    last_checkpoint_wall_ = t.wall_s;
    ++checkpoints_;
    res_.checkpoints_written = static_cast<int>(checkpoints_);
    const std::uint64_t kill = kill_ckpt_ > 0 && checkpoints_ == kill_ckpt_ ? 4096 : 0;
    const auto st = write_checkpoint((fs::path(res_.dir) / "checkpoint.bin").string(), s, *learner_, kill);
    last_checkpoint_ = describe(L_);
    res_.checkpoint_seconds = st.seconds;
    res_.checkpoint_bytes = st.bytes;
  }

  RunResult interrupt(std::vector<EnvAction> log, const std::string& where) {
    if (!log.empty()) {
      L_.actions = std::move(log);
      L_.phase = LoopState::InEpisode;
    } else if (L_.phase == LoopState::Start) {
      L_.actions.clear();  // stopped before the first step: the episode starts afresh
    }
    checkpoint();
    res_.interrupted = *opt_.stop;
    res_.stopped_at = where;
    res_.episodes_done = L_.episode - 1;
    return res_;
  }

  void finish() {
    csv_.close();
    train_csv_.close();
    if (eval_csv_.is_open()) eval_csv_.close();
    res_.rows = L_.rows;
    res_.episodes_done = static_cast<int>(L_.rows.size());
    res_.total_steps = L_.total_steps;
    res_.metrics = compute_metrics(res_.rows, res_.reference_m);
    if (res_.already_finished) return;
    const RunMetrics& m = res_.metrics;
    const double cell = env_->world().map.resolution;
    const EpisodeRow& lastrow = res_.rows.back();
    nlohmann::json j;
    j["schema_version"] = kResultsSchema;
    j["config_file"] = provenance_file();
    // The variant: which config with which overrides (agent alone says ddpg for every DDPG variant).
    j["config_name"] = fs::path(provenance_file()).stem().string();
    j["overrides"] = provenance_overrides();
    j["world"] = cfg_.world;
    j["agent"] = cfg_.agent.type;
    j["seed"] = cfg_.seed;
    j["git_revision"] = git_revision();
    j["episodes"] = m.episodes;
    j["final_success"] = m.final_success;
    j["converged"] = m.converged;
    j["episodes_to_converge"] = m.episodes_to_converge;
    j["path_ratio"] = std::isfinite(m.path_ratio) ? nlohmann::json(m.path_ratio) : nlohmann::json(nullptr);
    j["cpu_s_to_converge"] = m.cpu_s_to_converge;
    j["illegal_action_rate"] = m.illegal_action_rate;
    j["optimal_length_cells"] = res_.reference_m / cell;
    j["reference_length_m"] = res_.reference_m;
    j["total_steps"] = L_.total_steps;
    j["wall_time_s"] = lastrow.wall_time_s;
    j["cpu_time_s"] = lastrow.cpu_time_s;
    j["steps_per_cpu_second"] = lastrow.cpu_time_s > 0 ? static_cast<double>(L_.total_steps) / lastrow.cpu_time_s : 0.0;
    // Every env step of the run (demonstrations, training, evaluations) over its wall time.
    j["env_steps"] = L_.env_steps_all;
    j["demonstration_steps"] = L_.demo_steps;
    if (cfg_.train.keep_best) {
      // The final checkpoint's policy: that of the best test (null when no test ran).
      j["kept_policy_episode"] = L_.best_episode > 0 ? nlohmann::json(L_.best_episode) : nlohmann::json(nullptr);
      j["kept_policy_test_success"] = L_.best_episode > 0 ? nlohmann::json(L_.best_success) : nlohmann::json(nullptr);
    }
    j["test_steps"] = L_.test_steps;
    j["steps_to_converge"] = m.steps_to_converge;
    j["steps_per_second"] = lastrow.wall_time_s > 0 ? static_cast<double>(L_.env_steps_all) / lastrow.wall_time_s : 0.0;
    j["tier"] = cfg_.tier;
    j["resumed"] = resumed_;
    j["checkpoint_bytes"] = res_.checkpoint_bytes;
    j["checkpoint_write_s"] = res_.checkpoint_seconds;
    write_file_atomic(fs::path(res_.dir) / "summary.json", j.dump(2) + "\n");
  }

  RunConfig cfg_;
  RunOptions opt_;
  RunResult res_;
  std::unique_ptr<DirLock> lock_;
  std::unique_ptr<Env> env_, eval_env_, test_env_;
  std::unique_ptr<agent::Learner> learner_;
  std::optional<Recorder> recorder_;
  std::ofstream csv_, train_csv_, eval_csv_;
  LoopState L_;
  Times T_;
  bool resumed_ = false, changed_ = false;
  std::string last_checkpoint_ = "none", changes_;
  double last_checkpoint_wall_ = 0;  // wall_now() at the last checkpoint written
  // Set again when the loop starts; from construction on so that the first checkpoint's times are sane.
  std::chrono::steady_clock::time_point t0_ = std::chrono::steady_clock::now();
  double cpu0_ = 0, base_wall_ = 0, base_cpu_ = 0;
  long long steps_here_ = 0, kill_steps_ = 0, kill_ckpt_ = 0, checkpoints_ = 0;
};

}  // namespace

RunResult run_training(const RunConfig& cfg, const RunOptions& opt) {
  const std::string stem = fs::path(cfg.file).stem().string();
  std::string dir = opt.out_dir;
  if (dir.empty()) {
    // runs/<config>__seed<N>__<digest of the resolved config>__<time>, claimed with an atomic
    // mkdir: two runs of one config and seed started in the same second (two --set values in
    // parallel) get different folders, the digest telling configurations apart, a suffix the rest.
    char digest[20];
    std::snprintf(digest, sizeof digest, "%08llx", static_cast<unsigned long long>(hash64(canonical_yaml(cfg)) & 0xffffffffULL));
    const std::string base = "runs/" + stem + "__seed" + std::to_string(cfg.seed) + "__" + digest + "__" + timestamp();
    std::error_code ec;
    fs::create_directories("runs", ec);
    if (ec) throw InputError("runs: cannot create the folder for run folders (" + ec.message() + "); give --out");
    for (int k = 1; dir.empty(); ++k) {
      const std::string d = k == 1 ? base : base + "-" + std::to_string(k);
      if (fs::create_directory(d, ec)) dir = d;
      else if (ec) throw InputError(d + ": cannot create run folder (" + ec.message() + ")");
      RLNAV_CHECK(k < 100000);
    }
  }
  Trainer t(cfg, dir, opt);
  t.start();
  return t.run();
}

RunResult resume_training(const std::string& dir, const ResumeOptions& r, const RunOptions& opt) {
  const std::string file = (fs::path(dir) / "config.resolved.yaml").string();
  std::error_code ec;
  if (!fs::exists(file, ec)) throw InputError(dir + ": no config.resolved.yaml (not a run folder)");
  const RunConfig cfg = load_run_config(file, r.overrides);
  Trainer t(cfg, dir, opt);
  t.resume(r);
  return t.run();
}

LoadedRun load_checkpoint(const std::string& checkpoint, const std::vector<std::string>& worlds, bool random_pairs) {
  const fs::path dir = fs::path(checkpoint).parent_path();
  const std::string cfg_file = (dir / "config.resolved.yaml").string();
  if (!input_exists(checkpoint)) throw InputError(checkpoint + ": checkpoint not found");
  if (!input_exists(cfg_file))
    throw InputError(checkpoint + ": no config.resolved.yaml beside it (a checkpoint is read with its run folder's config)");
  LoadedRun r;
  // --world replaces the run's worlds before its config is read, so a run folder copied from
  // elsewhere, whose worlds are not at their old paths, still loads.
  std::vector<std::string> sets;
  if (!worlds.empty()) {
    std::vector<std::string> abs;
    for (const auto& w : worlds) {
      if (!input_exists(w)) throw InputError("--world " + w + ": file not found");
      abs.push_back(fs::absolute(w).lexically_normal().string());
    }
    YAML::Emitter one, list;
    one << abs.front();
    list << YAML::Flow << abs;
    sets.push_back(std::string("world=") + one.c_str());
    const YAML::Node n = YAML::Load(read_text_file(cfg_file));
    if (n["env"] && n["env"]["worlds"]) sets.push_back(std::string("env.worlds=") + list.c_str());
  }
  r.cfg = load_run_config(cfg_file, sets);
  if (!worlds.empty()) {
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
  try {
    if (is_full_checkpoint(checkpoint)) {
      const Checkpoint c = read_checkpoint(checkpoint);
      MemBuf mb(c.data.data() + c.learner_offset, c.data.size() - c.learner_offset);
      std::istream in(&mb);
      r.learner->load(in);  // the policy: the prefix of the training state
    } else {
      std::istringstream in(read_text_file(checkpoint, kMaxCheckpointBytes));
      r.learner->load(in);
    }
  } catch (const InputError&) {
    throw;
  } catch (const std::runtime_error& e) {
    throw InputError(checkpoint + ": " + e.what());
  }
  return r;
}

EvalSummary evaluate(Env& env, agent::Learner& learner, int episodes, std::uint64_t seed, const RunConfig& cfg,
                     const std::string& record_dir, int record, EpisodeControl* ctl) {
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
                                       keep ? &*rec : nullptr, i, "eval", ctl);
    if (ctl && ctl->interrupted) {
      s.interrupted = true;
      return s;
    }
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
