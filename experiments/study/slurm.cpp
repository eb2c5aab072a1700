#include "experiments/study/slurm.hpp"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/error.hpp"
#include "core/fs.hpp"
#include "experiments/run/results.hpp"
#include "core/serial.hpp"
#include "experiments/run/run_dir.hpp"
#include "experiments/study/summary.hpp"
#include "experiments/study/sweep.hpp"

extern char** environ;

namespace rlnav::exp {

namespace fs = std::filesystem;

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

}  // namespace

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

void check_script_values(const std::string& out, const SlurmConfig& c) {
  // Whatever reaches the batch script is quoted; a control character would still split its lines.
  const std::pair<const char*, const std::string*> values[] = {{"--out", &out},           {"--time", &c.time},
                                                              {"--mem", &c.mem},         {"--partition", &c.partition},
                                                              {"--account", &c.account}, {"--qos", &c.qos}};
  for (const auto& [what, v] : values)
    if (has_control_character(*v)) throw InputError(std::string(what) + ": a control character (a newline, say) in '" + *v + "'");
  for (const auto& l : c.extra)
    if (has_control_character(l)) throw InputError("slurm extra: a control character in '" + l + "'");
}

int submit_slurm(const std::string& out, const SweepSpec& spec, Manifest& m, const SweepOptions& o) {
  const SlurmConfig& c = o.slurm_set ? o.slurm : spec.slurm;
  check_script_values(out, c);
  const std::string dir = fs::absolute(out).lexically_normal().string();
  std::vector<int> todo;
  for (Entry& e : m.entries) {
    merge_status(dir, e);
    const TrialStatus now = trial_status(dir, e);
    if (now == TrialStatus::Done) continue;
    if (now == TrialStatus::Failed && (!o.retry_failed || e.attempts >= spec.max_attempts)) continue;
    if (now == TrialStatus::Failed) {
      e.status = TrialStatus::Pending;  // a retry: the task sees it as not failed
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
    if (RunDir(d).state() == RunDir::State::Finished) continue;
    st["attempts"] = st.value("attempts", 0) + 1;
    st["status"] = "running";
    if (const char* j = std::getenv("SLURM_ARRAY_JOB_ID")) st["slurm_job"] = std::string(j) + "_" + std::to_string(index);
    write_file_atomic(status_file(dir, id), st.dump() + "\n");
    RunResult r;
    try {
      r = run_trial(dir, e.t, stop);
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

bool wait_for_slurm(const std::string& dir, double poll_s, const volatile std::sig_atomic_t* stop) {
  std::ifstream jobs(fs::path(dir) / "slurm" / "jobs.jsonl");
  std::string last;
  for (std::string l; std::getline(jobs, l);)
    if (!l.empty()) last = l;
  if (last.empty()) return true;  // nothing was submitted (every trial was done)
  const std::string jobs_file = (fs::path(dir) / "slurm" / "jobs.jsonl").string();
  const auto j = parse_json_input(last, jobs_file, "a Slurm job list");
  if (!j.is_object()) throw InputError(jobs_file + ": not a Slurm job list (a line is not an object)");
  const std::string ids = j.value("array_job", std::string()) + "," + j.value("summary_job", std::string());
  const Manifest m = read_manifest(dir);
  std::size_t shown = SIZE_MAX;
  const auto t0 = std::chrono::steady_clock::now();
  while (!(stop && *stop)) {
    const std::string q = capture({"squeue", "-h", "-j", ids, "-o", "%i"});
    std::size_t done = 0;
    for (const Entry& e : m.entries) done += trial_status(dir, e) == TrialStatus::Done;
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

void print_slurm_jobs(const std::string& dir) {
  // Slurm submissions: what the scheduler says of them now.
  std::ifstream jobs(fs::path(dir) / "slurm" / "jobs.jsonl");
  std::string ids;
  for (std::string l; std::getline(jobs, l);) {
    try {
      const auto j = parse_json_input(l, "jobs.jsonl", "a Slurm job list");
      if (!j.is_object()) continue;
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
}

}  // namespace rlnav::exp
