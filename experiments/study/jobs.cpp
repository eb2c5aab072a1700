#include "experiments/study/jobs.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <stdexcept>

#include "core/error.hpp"

extern char** environ;

namespace rlnav::exp {

namespace {

volatile std::sig_atomic_t g_child_stop = 0;

// In a job's child: the first SIGINT/SIGTERM asks the work to stop (a run checkpoints), a second
// one ends the child at once, as `rlnav run` does.
extern "C" void on_child_stop(int sig) {
  if (g_child_stop != 0) ::_exit(128 + sig);
  g_child_stop = sig;
}

[[noreturn]] void child_main(Job& j, const std::string& log) {
  const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_CLOEXEC | (j.truncate_log ? O_TRUNC : O_APPEND), 0644);
  if (fd < 0) ::_exit(127);
  ::dup2(fd, 1);
  ::dup2(fd, 2);
  ::close(fd);
  struct sigaction sa {};
  sa.sa_handler = on_child_stop;
  sigemptyset(&sa.sa_mask);
  ::sigaction(SIGINT, &sa, nullptr);
  ::sigaction(SIGTERM, &sa, nullptr);
  int rc = 1;
  try {
    rc = j.body(&g_child_stop);
  } catch (const InputError& e) {
    std::fprintf(stderr, "rlnav: error: %s\n", e.what());
    rc = 2;
  } catch (const NoAnswer& e) {
    std::fprintf(stderr, "rlnav: %s\n", e.what());
    rc = 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rlnav: failed: %s\n", e.what());
    rc = 1;
  }
  std::fflush(nullptr);
  ::_exit(rc);
}

std::string log_of(const Job& j) { return j.log.empty() ? j.dir + ".log" : j.log; }

pid_t start(Job& j) {
  const std::string log = log_of(j);
  if (j.body) {
    std::fflush(nullptr);  // nothing buffered here is written twice by the child
    const pid_t pid = ::fork();
    if (pid < 0) throw std::runtime_error(std::string("cannot start a job: fork failed: ") + std::strerror(errno));
    if (pid == 0) child_main(j, log);
    return pid;
  }
  std::vector<char*> av;
  for (auto& a : j.argv) av.push_back(a.data());
  av.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  // Appended: a resumed job's log follows its first part.
  posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | (j.truncate_log ? O_TRUNC : O_APPEND), 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  pid_t pid;
  const int rc = posix_spawn(&pid, av[0], &fa, nullptr, av.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) throw std::runtime_error(std::string("cannot start ") + av[0] + ": " + std::strerror(rc));
  return pid;
}

}  // namespace

std::vector<std::string> run_jobs(std::vector<Job>& todo, int jobs, const std::string& what,
                                  const std::function<void(const Job&)>& on_change) {
  std::map<pid_t, Job*> running;
  std::vector<std::string> failed;
  std::size_t next = 0, done = 0, ran = 0;
  const auto t0 = std::chrono::steady_clock::now();
  bool finished_one = false;
  // After a job ends and its successor has started, so `running` counts what really runs.
  const auto report = [&] {
    const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    // The ETA at the throughput of the jobs that ran here (skipped ones cost nothing).
    const double eta = el / static_cast<double>(ran) * static_cast<double>(todo.size() - done);
    std::fprintf(stderr, "%s%s: %zu/%zu done, %zu failed, %zu running, %.0fs elapsed, ETA %.0fs%s", ::isatty(2) ? "\r" : "",
                 what.c_str(), done, todo.size(), failed.size(), running.size(), el, eta,
                 ::isatty(2) && done < todo.size() ? "   " : "\n");
    std::fflush(stderr);
    finished_one = false;
  };
  while (done < todo.size()) {
    while (next < todo.size() && static_cast<int>(running.size()) < jobs) {
      Job& j = todo[next++];
      if (j.skip) {
        ++done;
        continue;
      }
      RLNAV_CHECK(j.body || !j.argv.empty());
      running[start(j)] = &j;
      j.running = true;
      if (on_change) on_change(j);
    }
    if (finished_one) report();
    if (running.empty()) continue;  // the rest were skipped
    int status = 0;
    const pid_t pid = ::waitpid(-1, &status, 0);
    if (pid < 0) throw std::runtime_error("waitpid failed");
    auto it = running.find(pid);
    if (it == running.end()) continue;
    Job& j = *it->second;
    j.running = false;
    j.exit_status = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    if (j.exit_status != 0)
      failed.push_back(j.label + " seed " + std::to_string(j.seed) + " (log " + log_of(j) + ")");
    running.erase(it);
    ++done;
    ++ran;
    if (on_change) on_change(j);
    finished_one = true;
  }
  if (finished_one) report();
  return failed;
}

std::string find_python() {
  const char* env = std::getenv("RLNAV_PYTHON");
  std::vector<std::string> cands;
  if (env && *env) cands.push_back(env);
  cands.insert(cands.end(), {"/usr/bin/python3", "python3"});
  for (const auto& c : cands) {
    // Spawned with an argument vector (never a shell string), output discarded.
    std::string exe = c, flag = "-c", code = "import matplotlib";
    char* av[] = {exe.data(), flag.data(), code.data(), nullptr};
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&fa, 2, "/dev/null", O_WRONLY, 0);
    pid_t pid;
    const int rc = posix_spawnp(&pid, av[0], &fa, nullptr, av, environ);
    posix_spawn_file_actions_destroy(&fa);
    if (rc != 0) continue;
    int st = 0;
    if (::waitpid(pid, &st, 0) == pid && WIFEXITED(st) && WEXITSTATUS(st) == 0) return c;
  }
  return "";
}

}  // namespace rlnav::exp
