#include "experiments/run/trainer.hpp"

#include <signal.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <thread>

#include <cerrno>
#include <cstring>

#include "core/error.hpp"
#include "core/fs.hpp"
#include "core/serial.hpp"
#include "core/text.hpp"
#include "core/thread_pool.hpp"
#include "experiments/run/checkpoint.hpp"
#include "experiments/run/episode.hpp"
#include "experiments/run/loop_state.hpp"
#include "experiments/run/make.hpp"
#include "experiments/run/progress.hpp"
#include "experiments/run/run_dir.hpp"
#include "experiments/run/stats.hpp"
#include "rlnav_git_revision.hpp"
#include "sim/env/robot_env.hpp"
#include "sim/gen/mix.hpp"

namespace rlnav::exp {

namespace fs = std::filesystem;

std::string git_revision() { return RLNAV_GIT_REVISION; }

static double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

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

long long env_ll(const char* name) {
  const char* v = std::getenv(name);
  return v ? std::atoll(v) : 0;
}

class Trainer {
 public:
  Trainer(const RunConfig& cfg, std::string dir, const RunOptions& opt) : cfg_(cfg), opt_(opt), rd_(dir) {
    res_.dir = std::move(dir);
  }

  // A fresh run: creates and locks the folder, writes the resolved config and an initial checkpoint.
  void start() {
    std::error_code ec;
    fs::create_directories(res_.dir, ec);
    if (ec) throw InputError(res_.dir + ": cannot create run folder (" + ec.message() + ")");
    lock_ = std::make_unique<DirLock>(res_.dir, RunDir::lock_name(), "run folder");
    if (const std::string f = rd_.held_run_file(); !f.empty())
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
    lock_ = std::make_unique<DirLock>(res_.dir, RunDir::lock_name(), "run folder");
    const std::string ck = rd_.checkpoint().string();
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
    } catch (const InputError&) {
      throw;  // the config's (a lowered budget), named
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
      std::ofstream log(rd_.resume_log(), std::ios::app);
      log << timestamp() << ": resumed at episode " << L_.episode << " with a changed config:" << changes_ << "\n";
      log.close();
      if (!log) throw std::runtime_error(res_.dir + "/resume_changes.log: write failed");
      write_resolved_config();
    }
    // Cut the CSVs back to the checkpoint: nothing after it survives, nothing before it is lost.
    const fs::path names[3] = {rd_.episodes(), rd_.train(), rd_.evals()};
    for (int k = 0; k < 3; ++k) {
      const fs::path& f = names[k];
      if (k == 2 && cfg_.train.test_every <= 0) continue;
      const auto size = fs::exists(f, ec) ? fs::file_size(f, ec) : 0;
      if (k == 0 && size > 0) {
        // Rows of another schema would be appended under this header: refused.
        std::ifstream csv(f);
        std::string head;
        std::getline(csv, head);
        if (csv.eof() && csv_header().rfind(head, 0) == 0)
          throw InputError(f.string() + ": cut short inside its header (" + std::to_string(size) +
                           " bytes): the run folder was changed");
        if (head + "\n" != csv_header())
          throw InputError(f.string() + ": its columns are not this rlnav's (schema_version " + std::to_string(kResultsSchema) +
                           "): the run was started by another version; continue it with that one");
      }
      if (!fs::exists(f) || size < T_.bytes[k])
        throw InputError(f.string() + ": shorter than at the checkpoint (" + std::to_string(size) + " < " +
                         std::to_string(T_.bytes[k]) + " bytes): the run folder was changed");
      if (k == 0) cut_bytes_ = size - T_.bytes[k];
      fs::resize_file(f, T_.bytes[k], ec);
      if (ec) throw std::runtime_error(f.string() + ": cannot cut back to the checkpoint (" + ec.message() + ")");
    }
    // Temp files of a write the kill interrupted.
    for (const auto& e : fs::directory_iterator(res_.dir))
      if (e.path().filename().string().find(".tmp") != std::string::npos) fs::remove(e.path(), ec);
    open_files(false);
    resumed_ = true;
    // Where it continues and what is redone, said once (also under --quiet: it is no progress line).
    if (!finished())
      std::fprintf(stderr, "rlnav: resuming %s from its checkpoint %s (%zu episodes kept%s; %llu bytes of episodes.csv "
                           "written after it are recomputed)\n",
                   res_.dir.c_str(), last_checkpoint_.c_str(), L_.rows.size(),
                   L_.phase == LoopState::InEpisode ? (", " + std::to_string(L_.actions.size()) + " steps replayed").c_str() : "",
                   static_cast<unsigned long long>(cut_bytes_));
  }

  bool finished() const { return L_.episode > cfg_.train.episodes; }

  // The last kConvergeRun evaluations (rows without one are skipped) and the kept policy so far.
  ProgressStatus progress_status() const {
    ProgressStatus p;
    int succ = 0;
    for (auto it = L_.rows.rbegin(); it != L_.rows.rend() && p.evaluations < kConvergeRun; ++it)
      if (it->evaluated) {
        ++p.evaluations;
        succ += it->eval_success;
      }
    p.success = p.evaluations ? static_cast<double>(succ) / p.evaluations : 0.0;
    if (cfg_.train.keep_best && L_.best_episode > 0) {
      p.kept_episode = L_.best_episode;
      p.kept_success = L_.best_success;
    }
    return p;
  }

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
  // train.actors > 1: the actors (actor 0 steps env_) and the threads that step them.
  struct Actor {
    CheckedEnv* env = nullptr;
    std::unique_ptr<CheckedEnv> own;
    std::optional<Recorder> rec;
    bool recording = false;
    EpisodeStats s;
    TimeStep ts;
    std::vector<float> obs;
    int state = -1;
    agent::Action a;
    EnvAction ea;
  };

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
      res_.already_finished = rd_.state() == RunDir::State::Finished;
      finish();
      return res_;
    }
    kill_steps_ = env_ll("RLNAV_FAULT_KILL_AFTER_STEPS");
    kill_ckpt_ = env_ll("RLNAV_FAULT_KILL_IN_CHECKPOINT");
    EpisodeControl ctl;
    ctl.stop = opt_.stop;
    ctl.step_counter = &steps_here_;
    ctl.kill_after_steps = kill_steps_;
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
    if (cfg_.train.actors > 1) return run_actors(progress, ctl);
    const std::uint64_t env_seed = derive_seed(cfg_.seed, "env");
    const RecordConfig& rc = cfg_.record;
    for (; L_.episode <= cfg_.train.episodes;) {
      const int ep = L_.episode;
      EpisodeRow& row = L_.row;
      const bool record = records(ep);
      if (L_.phase == LoopState::Start || L_.phase == LoopState::InEpisode) {
        if (L_.phase == LoopState::Start) {
          row = EpisodeRow{};
          row.episode = ep;
          row.epsilon = learner_->epsilon();
        }
        if (record) fs::create_directories(rd_.recordings());
        set_curriculum_level(*env_, curriculum_now());
        std::vector<EnvAction> log;
        ctl.replay = &L_.actions;
        ctl.log = &log;
        ctl.interrupted = false;
        const EpisodeStats tr = run_episode(*env_, *learner_, EpisodeMode::Train, env_seed + static_cast<std::uint64_t>(ep),
                                            record ? &*recorder_ : nullptr, ep, "train", &ctl);
        if (ctl.interrupted) return interrupt(std::move(log), "episode " + std::to_string(ep) + ", step " + std::to_string(tr.steps));
        L_.actions.clear();
        if (record) save_record(rd_.recording("train", ep).string(), recorder_->record());
        fill_train_row(row, tr, *env_);
        L_.phase = LoopState::TrainDone;
        learner_->check_finite();
      }
      ctl.replay = nullptr;
      ctl.log = nullptr;
      if (L_.phase == LoopState::TrainDone) {
        if (ep % cfg_.train.eval_every == 0 && !greedy_eval(row, ep, record && rc.eval, ctl))
          return interrupt({}, "the greedy evaluation after episode " + std::to_string(ep));
        L_.phase = LoopState::EvalDone;
      }
      // EvalDone: the test set, then every line of this episode at once.
      std::string eval_line;
      if (!test_and_keep(ep, ctl, eval_line)) return interrupt({}, "the test evaluation after episode " + std::to_string(ep));
      commit_row(row, eval_line, progress);
      const bool last = ep == cfg_.train.episodes;
      bool wrote = false;
      if (checkpoint_due(ep)) {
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
    progress.finish(cfg_.train.episodes, progress_status());
    finish();
    return res_;
  }

  // train.actors > 1, on a fixed schedule, so that a run with K actors is the same run to run
  // whatever the threads do (docs/run-folders.md#parallel-actors). Each tick the actors act, in
  // actor order, on the policy as it stands; then the envs step in parallel while the learner
  // runs the updates that the previous tick's transitions owe; then the transitions are stored,
  // in actor order. An idle actor starts the next episode at once. Finished episodes are written
  // in episode order, each with its greedy evaluation and test at that point, which run to their
  // end: a stop is taken between ticks.
  RunResult run_actors(Progress& progress, EpisodeControl& ctl) {
    const int K = cfg_.train.actors;
    RLNAV_CHECK(static_cast<int>(L_.slots.size()) == K && learner_->can_run_actors());
    ctl.stop = nullptr;
    ctl.replay = nullptr;
    ctl.log = nullptr;
    const std::uint64_t env_seed = derive_seed(cfg_.seed, "env");
    for (int k = 0; k < K; ++k)
      if (L_.slots[static_cast<std::size_t>(k)].episode > 0) start_actor(k, env_seed);
    std::vector<int> active;
    for (bool due = false;;) {
      for (auto it = next_finished(); it != L_.finished.end(); it = next_finished()) {
        EpisodeRow row = *it;
        L_.finished.erase(it);
        const int ep = row.episode;
        learner_->end_episode({row.success, row.ret, row.steps});
        learner_->check_finite();
        // Without a stop in ctl, neither can be interrupted.
        const bool evaluated = ep % cfg_.train.eval_every != 0 || greedy_eval(row, ep, records(ep) && cfg_.record.eval, ctl);
        std::string eval_line;
        const bool tested = test_and_keep(ep, ctl, eval_line);
        RLNAV_CHECK(evaluated && tested);
        commit_row(row, eval_line, progress);
        due |= checkpoint_due(ep);
      }
      for (int k = 0; k < K && L_.next_episode <= cfg_.train.episodes; ++k) {
        ActorSlot& S = L_.slots[static_cast<std::size_t>(k)];
        if (S.episode != 0) continue;
        S.episode = L_.next_episode++;
        S.level = curriculum_now();
        S.row = EpisodeRow{};
        S.row.episode = S.episode;
        S.row.epsilon = learner_->epsilon();
        S.actions.clear();
        start_actor(k, env_seed);
      }
      if (due) {
        checkpoint();
        due = false;
      }
      if (finished()) break;
      if (opt_.stop && *opt_.stop) {
        checkpoint();
        res_.interrupted = *opt_.stop;
        res_.stopped_at = describe(L_);
        res_.episodes_done = L_.episode - 1;
        return res_;
      }
      active.clear();
      for (int k = 0; k < K; ++k)
        if (L_.slots[static_cast<std::size_t>(k)].episode != 0) active.push_back(k);
      RLNAV_CHECK(!active.empty());
      for (int k : active) {
        Actor& A = actors_[static_cast<std::size_t>(k)];
        A.a = learner_->act_as(k, observation_view(A.obs, A.state));
        to_env_action(A.a, A.ea);
      }
      // Lanes, each on a thread of its own (ThreadPool keeps task t on thread t, so an env stays
      // on its core's caches): with updates owed, the last thread learns and the others step the
      // envs (actor k on lane k mod their number); otherwise every thread steps envs.
      const int T = pool_->threads();
      const bool learn = learner_->owed_updates() > 0;
      const int env_lanes = learn && T > 1 ? T - 1 : T;
      pool_->run(T, [&](int lane) {
        for (int k : active)
          if (k % env_lanes == lane) {
            Actor& A = actors_[static_cast<std::size_t>(k)];
            A.ts = A.env->step(A.ea);
          }
        if (learn && lane == T - 1) learner_->learn();
      });
      for (int k : active) {
        Actor& A = actors_[static_cast<std::size_t>(k)];
        ActorSlot& S = L_.slots[static_cast<std::size_t>(k)];
        learner_->store(observation_view(A.obs, A.state), A.a, A.ts.reward, observation_view(*A.ts.obs, A.ts.state),
                        A.ts.terminated, A.ts.truncated);
        const bool done = A.ts.terminated || A.ts.truncated;
        if (done) A.s.outcome = A.ts.info.outcome;
        account(A, S, true);
        if (done) finish_actor(A, S);
      }
    }
    progress.finish(cfg_.train.episodes, progress_status());
    finish();
    return res_;
  }

  std::vector<EpisodeRow>::iterator next_finished() {
    return std::find_if(L_.finished.begin(), L_.finished.end(), [&](const EpisodeRow& r) { return r.episode == L_.episode; });
  }

  // The slot's episode from its reset; a resumed one replays the steps its checkpoint logged (the
  // env alone: the learner's state, noise included, is the checkpoint's).
  void start_actor(int k, std::uint64_t env_seed) {
    Actor& A = actors_[static_cast<std::size_t>(k)];
    ActorSlot& S = L_.slots[static_cast<std::size_t>(k)];
    const int ep = S.episode;
    A.recording = records(ep);
    if (A.recording) fs::create_directories(rd_.recordings());
    set_curriculum_level(*A.env, S.level);
    A.s = EpisodeStats{};
    A.ts = A.env->reset(env_seed + static_cast<std::uint64_t>(ep));
    A.obs = *A.ts.obs;
    A.state = A.ts.state;
    if (A.recording) A.rec->begin(*A.env, ep, "train");
    if (S.actions.empty()) {
      learner_->begin_actor_episode(k);
      return;
    }
    for (const EnvAction& a : S.actions) {
      A.ea = a;
      A.ts = A.env->step(a);
      check_replayed_step(A.ts, S.actions.size(), "the replayed episode " + std::to_string(ep));
      account(A, S, false);
    }
  }

  void account(Actor& A, ActorSlot& S, bool log) {
    add_step(A.s, A.ts);
    if (A.recording) A.rec->step(*A.env, A.ts, &A.ea);
    if (log) S.actions.push_back(A.ea);
    A.obs = *A.ts.obs;
    A.state = A.ts.state;
    if (++steps_here_ == kill_steps_) ::raise(SIGKILL);
  }

  void finish_actor(Actor& A, ActorSlot& S) {
    close_episode(A.s, A.ts);
    if (A.recording) save_record(rd_.recording("train", S.episode).string(), A.rec->record());
    fill_train_row(S.row, A.s, *A.env);
    L_.finished.push_back(S.row);
    S = ActorSlot{};
  }

  // The training part of an episode's row.
  void fill_train_row(EpisodeRow& row, const EpisodeStats& tr, const CheckedEnv& env) {
    const double ref = env.reference_length_m();
    const double cell = env.scene_info().world->map.resolution;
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
  }

  // The greedy evaluation after episode ep, into its row; false when it was interrupted.
  bool greedy_eval(EpisodeRow& row, int ep, bool record, EpisodeControl& ctl) {
    ctl.interrupted = false;
    const EpisodeStats ev =
        run_episode(*eval_env_, *learner_, EpisodeMode::Eval, derive_seed(cfg_.seed, "eval"), record ? &*recorder_ : nullptr, ep, "eval", &ctl);
    if (ctl.interrupted) return false;
    if (record) save_record(rd_.recording("eval", ep).string(), recorder_->record());
    const double eref = eval_env_->reference_length_m();
    const double cell = eval_env_->scene_info().world->map.resolution;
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
    return true;
  }

  // The test set after episode ep when it is due (and train.keep_best's choice); false when it
  // was interrupted.
  bool test_and_keep(int ep, EpisodeControl& ctl, std::string& eval_line) {
    if (!test_env_ || ep % cfg_.train.test_every != 0) return true;
    ctl.interrupted = false;
    // train.actors > 1: the test's episodes shared among the actors' threads (the same summary).
    const EvalSummary t =
        test_envs_.empty() ? evaluate(*test_env_, *learner_, cfg_.train.test_episodes, validation_seed(cfg_.seed), cfg_, {}, 0, &ctl)
                           : evaluate_parallel(test_envs_, *learner_, cfg_.train.test_episodes, validation_seed(cfg_.seed), *pool_);
    if (t.interrupted) return false;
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
    eval_line = csv_row(EvalRow{ep, t});
    return true;
  }

  // Every line of the episode at once, then the next episode; the last ends with train.keep_best's
  // policy (its replay, optimiser state and schedules as they ended), so the final checkpoint is
  // the policy the record chose.
  void commit_row(EpisodeRow& row, const std::string& eval_line, Progress& progress) {
    const int ep = row.episode;
    RLNAV_CHECK(ep == L_.episode);
    stats_.clear();
    learner_->drain_stats(stats_);
    std::ostringstream tl;
    for (const auto& st : stats_)
      tl << csv_row(TrainRow{ep, st});
    row.wall_time_s = wall_now();
    row.cpu_time_s = cpu_now();
    append(csv_, rd_.episodes(), csv_row(row));
    append(train_csv_, rd_.train(), tl.str());
    if (!eval_line.empty()) append(eval_csv_, rd_.evals(), eval_line);
    L_.recent_sum += (row.eval_success ? 1 : 0) - L_.recent[ep % kConvergeRun];
    L_.recent[ep % kConvergeRun] = row.eval_success ? 1 : 0;
    L_.rows.push_back(row);
    L_.row = EpisodeRow{};
    L_.phase = LoopState::Start;
    ++L_.episode;
    progress.update(ep, progress_status());
    if (opt_.on_episode) opt_.on_episode(ep, cfg_.train.episodes, progress_status());
    if (ep == cfg_.train.episodes && cfg_.train.keep_best && !L_.best_policy.empty()) {
      std::istringstream pol(L_.best_policy);
      learner_->load(pol);
    }
  }

  bool checkpoint_due(int ep) const {
    return ep == cfg_.train.episodes ||
           (ep % cfg_.train.checkpoint_every == 0 && wall_now() - last_checkpoint_wall_ >= cfg_.train.checkpoint_interval_s);
  }

  // Where a checkpoint of this loop state stands, for messages.
  std::string describe(const LoopState& L) const {
    if (L.demos_done < cfg_.prior.demonstrations) return "in the demonstrations";
    if (L.phase != LoopState::Start) return "in episode " + std::to_string(L.episode);
    std::string flight;
    for (const ActorSlot& a : L.slots)
      if (a.episode != 0) flight += (flight.empty() ? "" : ", ") + std::to_string(a.episode) + " at step " + std::to_string(a.actions.size());
    if (!flight.empty()) flight = " (in flight: episode " + flight + ")";
    return (L.episode == 1 ? "before the first episode" : "after episode " + std::to_string(L.episode - 1)) + flight;
  }

  std::string provenance_file() const {
    const YAML::Node p = cfg_.node["provenance"];
    if (resumed_ && p && p.IsMap() && p["config_file"] && p["config_file"].IsScalar()) return p["config_file"].Scalar();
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
    recorder_.emplace(make_recorder(cfg_));
    if (cfg_.train.actors > 1) {
      if (!learner_->can_run_actors()) throw InputError(cfg_.file + ": key 'train.actors': this agent has no parallel actors");
      const int K = cfg_.train.actors;
      learner_->set_actors(K);
      actors_.resize(static_cast<std::size_t>(K));
      for (int k = 0; k < K; ++k) {
        Actor& A = actors_[static_cast<std::size_t>(k)];
        if (k > 0) A.own = make_env(cfg_);
        A.env = k == 0 ? env_.get() : A.own.get();
        A.rec.emplace(make_recorder(cfg_));
      }
      // A thread per actor beside the learner's, no more than the machine has.
      const int hw = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
      pool_ = std::make_unique<ThreadPool>(std::min(K + 1, hw));
      if (L_.slots.empty()) L_.slots.resize(static_cast<std::size_t>(K));
      if (test_env_) {
        test_envs_.push_back(test_env_.get());
        for (int k = 1; k < K; ++k) test_envs_.push_back(extra_test_envs_.emplace_back(make_env(cfg_)).get());
      }
    }
  }

  std::vector<bool> training_successes() const {
    std::vector<bool> s;
    for (const auto& r : L_.rows) s.push_back(r.success);
    return s;
  }

  // The curriculum's level from the training episodes so far (so a resumed run has it too); the
  // test and greedy evaluations always draw from the whole distribution.
  int curriculum_now() const {
    if (!cfg_.generate || cfg_.generate->curriculum.levels <= 1) return 0;
    return curriculum_level(cfg_.generate->curriculum, training_successes());
  }
  void set_curriculum_level(CheckedEnv& env, int level) {
    if (!cfg_.generate || cfg_.generate->curriculum.levels <= 1) return;
    if (auto* r = dynamic_cast<RobotEnv*>(&env.inner())) r->set_level(level);
  }

  bool records(int ep) const {
    const RecordConfig& rc = cfg_.record;
    return (rc.every > 0 && ep % rc.every == 0) || (rc.last && ep == cfg_.train.episodes);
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
    write_file_atomic(rd_.config(), std::string(em.c_str()) + "\n");
  }

  void open_files(bool fresh) {
    const auto mode = fresh ? std::ios::trunc : std::ios::app;
    auto open = [&](std::ofstream& f, const fs::path& file, const std::string& header) {
      f.open(file, std::ios::out | mode);
      if (!f) throw std::runtime_error(file.string() + ": cannot open for writing (" + std::strerror(errno) + ")");
      if (fresh) append(f, file, header);
    };
    open(csv_, rd_.episodes(), csv_header());
    open(train_csv_, rd_.train(), train_csv_header());
    if (cfg_.train.test_every > 0) open(eval_csv_, rd_.evals(), eval_csv_header());
  }

  // Flushed at once: a run's progress is readable while it runs, and a full disk is noticed here.
  void append(std::ofstream& f, const fs::path& file, const std::string& text) {
    f << text;
    f.flush();
    if (!f) throw std::runtime_error(file.string() + ": write failed (" + std::strerror(errno) +
                                     "); the last checkpoint is intact, resume with rlnav run --resume " + res_.dir);
  }

  double wall_now() const { return base_wall_ + std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count(); }
  double cpu_now() const { return base_cpu_ + cpu_seconds() - cpu0_; }

  std::uint64_t size_of(const std::ofstream& f, const fs::path& file) const {
    if (!f.is_open()) return 0;
    std::error_code ec;
    const auto n = fs::file_size(file, ec);
    return ec ? 0 : n;
  }

  void checkpoint() {
    Times t;
    t.wall_s = wall_now();
    t.cpu_s = cpu_now();
    t.bytes[0] = size_of(csv_, rd_.episodes());
    t.bytes[1] = size_of(train_csv_, rd_.train());
    t.bytes[2] = size_of(eval_csv_, rd_.evals());
    for (const auto& r : L_.rows) {
      t.row_wall.push_back(r.wall_time_s);
      t.row_cpu.push_back(r.cpu_time_s);
    }
    CheckpointSections s{canonical_yaml(cfg_, true), encode_loop(L_), encode_times(t)};
    last_checkpoint_wall_ = t.wall_s;
    ++checkpoints_;
    res_.checkpoints_written = static_cast<int>(checkpoints_);
    const std::uint64_t kill = kill_ckpt_ > 0 && checkpoints_ == kill_ckpt_ ? 4096 : 0;
    const auto st = write_checkpoint(rd_.checkpoint().string(), s, *learner_, kill);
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
    if (cfg_.train.keep_best && L_.best_episode > 0) {
      res_.kept_episode = L_.best_episode;
      res_.kept_success = L_.best_success;
      res_.test_episodes = cfg_.train.test_episodes;
    }
    if (!res_.already_finished) write_summary();
    if (lock_) lock_->remove();  // a finished folder keeps no lock file
  }

  void write_summary() {
    const RunMetrics& m = res_.metrics;
    const double cell = env_->scene_info().world->map.resolution;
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
    // What final_success averages: one greedy episode after each evaluated episode of the last window.
    j["final_success_evaluations"] = m.final_evaluations;
    j["final_success_window"] = std::min(m.episodes, kFinalWindow);
    // The policy the final checkpoint holds (what eval and render use).
    j["checkpoint_policy"] = cfg_.train.keep_best && L_.best_episode > 0 ? "kept" : "final";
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
    if (cfg_.generate && cfg_.generate->curriculum.levels > 1) {
      std::vector<int> promoted;
      j["curriculum_level"] = curriculum_level(cfg_.generate->curriculum, training_successes(), &promoted);
      j["curriculum_promoted_after"] = promoted;  // the training episodes after which the level went up
    }
    j["steps_to_converge"] = m.steps_to_converge;
    j["steps_per_second"] = lastrow.wall_time_s > 0 ? static_cast<double>(L_.env_steps_all) / lastrow.wall_time_s : 0.0;
    j["tier"] = to_string(cfg_.tier);
    j["resumed"] = resumed_;
    j["checkpoint_bytes"] = res_.checkpoint_bytes;
    j["checkpoint_write_s"] = res_.checkpoint_seconds;
    rd_.write_summary(j);
  }

  RunConfig cfg_;
  RunOptions opt_;
  RunResult res_;
  RunDir rd_;
  std::unique_ptr<DirLock> lock_;
  std::unique_ptr<CheckedEnv> env_, eval_env_, test_env_;
  std::unique_ptr<agent::Learner> learner_;
  std::optional<Recorder> recorder_;
  std::vector<Actor> actors_;
  std::unique_ptr<ThreadPool> pool_;
  std::vector<std::unique_ptr<CheckedEnv>> extra_test_envs_;
  std::vector<Env*> test_envs_;  // test_env_ and the extra ones
  std::vector<agent::LearnerStats> stats_;
  std::ofstream csv_, train_csv_, eval_csv_;
  LoopState L_;
  Times T_;
  bool resumed_ = false, changed_ = false;
  std::uint64_t cut_bytes_ = 0;  // episodes.csv written after the checkpoint, cut on resume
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
  const std::string file = RunDir(dir).config().string();
  std::error_code ec;
  if (!fs::exists(file, ec)) throw InputError(dir + ": no config.resolved.yaml (not a run folder)");
  const RunConfig cfg = load_run_config(file, r.overrides);
  Trainer t(cfg, dir, opt);
  t.resume(r);
  return t.run();
}

}  // namespace rlnav::exp
