#include "experiments/study/jobs.hpp"

#include <gtest/gtest.h>

#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <thread>

#include "core/error.hpp"
#include "core/fs.hpp"
#include "test_util.hpp"

namespace rlnav::exp {

namespace fs = std::filesystem;

// A job's body runs in a child of this process: its return value, or the error it throws, is
// the exit status, and what it prints is its log.
TEST(Jobs, BodiesRunInChildrenWithExitStatusesAndLogs) {
  const auto d = test::temp_dir();
  std::vector<Job> jobs(5);
  for (std::size_t k = 0; k < jobs.size(); ++k) {
    jobs[k].label = "j" + std::to_string(k);
    jobs[k].dir = (d / jobs[k].label).string();
  }
  jobs[0].body = [](const volatile std::sig_atomic_t*) {
    std::printf("hello from %d\n", static_cast<int>(::getpid()));
    return 0;
  };
  jobs[1].body = [](const volatile std::sig_atomic_t*) -> int { throw InputError("bad key 'x'"); };
  jobs[2].body = [](const volatile std::sig_atomic_t*) -> int { throw NoAnswer("no route"); };
  jobs[3].body = [](const volatile std::sig_atomic_t*) -> int { throw std::runtime_error("disk full"); };
  jobs[4].argv = {"/bin/sh", "-c", "echo from sh; exit 7"};
  const int parent = static_cast<int>(::getpid());
  const auto failed = run_jobs(jobs, 2, "test");
  EXPECT_EQ(failed.size(), 4u);
  EXPECT_EQ(jobs[0].exit_status, 0);
  EXPECT_EQ(jobs[1].exit_status, 2);
  EXPECT_EQ(jobs[2].exit_status, 3);
  EXPECT_EQ(jobs[3].exit_status, 1);
  EXPECT_EQ(jobs[4].exit_status, 7);
  const std::string log0 = read_text_file(jobs[0].dir + ".log");
  EXPECT_EQ(log0.find("hello from " + std::to_string(parent)), std::string::npos);  // another process
  EXPECT_NE(log0.find("hello from"), std::string::npos);
  EXPECT_NE(read_text_file(jobs[1].dir + ".log").find("rlnav: error: bad key 'x'"), std::string::npos);
  EXPECT_NE(read_text_file(jobs[4].dir + ".log").find("from sh"), std::string::npos);
}

// The progress line after each job counts the jobs running then, its successor included (it read
// one less while two ran).
TEST(Jobs, ProgressCountsTheJobsThatRun) {
  const auto d = test::temp_dir();
  std::vector<Job> jobs(4);
  for (std::size_t k = 0; k < jobs.size(); ++k) {
    jobs[k].dir = (d / std::to_string(k)).string();
    jobs[k].body = [](const volatile std::sig_atomic_t*) { return 0; };
  }
  testing::internal::CaptureStderr();
  run_jobs(jobs, 2, "things");
  const std::string err = testing::internal::GetCapturedStderr();
  for (const char* line : {"things: 1/4 done, 0 failed, 2 running", "things: 2/4 done, 0 failed, 2 running",
                           "things: 3/4 done, 0 failed, 1 running", "things: 4/4 done, 0 failed, 0 running"})
    EXPECT_NE(err.find(line), std::string::npos) << line << " in\n" << err;
}

TEST(Jobs, SkippedJobsDoNotRunAndLogsAppendUnlessTruncated) {
  const auto d = test::temp_dir();
  std::vector<Job> jobs(2);
  jobs[0].dir = (d / "a").string();
  jobs[0].body = [](const volatile std::sig_atomic_t*) {
    std::printf("line\n");
    return 0;
  };
  jobs[1].dir = (d / "b").string();
  jobs[1].skip = true;
  jobs[1].body = [](const volatile std::sig_atomic_t*) { return 9; };
  run_jobs(jobs, 1);
  run_jobs(jobs, 1);
  EXPECT_EQ(read_text_file(jobs[0].dir + ".log"), "line\nline\n");
  EXPECT_FALSE(fs::exists(jobs[1].dir + ".log"));
  EXPECT_EQ(jobs[1].exit_status, -1);
  jobs[0].truncate_log = true;
  run_jobs(jobs, 1);
  EXPECT_EQ(read_text_file(jobs[0].dir + ".log"), "line\n");
}

// SIGTERM to a child raises its stop flag (a run checkpoints and returns); it exits as it chooses.
TEST(Jobs, ASignalAsksTheChildToStop) {
  const auto d = test::temp_dir();
  std::vector<Job> jobs(1);
  jobs[0].dir = (d / "s").string();
  const std::string ready = (d / "ready").string();
  jobs[0].body = [ready](const volatile std::sig_atomic_t* stop) {
    write_file_atomic(ready, std::to_string(::getpid()));
    for (int k = 0; k < 600 && !*stop; ++k) std::this_thread::sleep_for(std::chrono::milliseconds(50));
    return *stop ? 128 + static_cast<int>(*stop) : 1;
  };
  std::thread killer([&] {
    for (int k = 0; k < 600 && !fs::exists(ready); ++k) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    ::kill(std::stoi(read_text_file(ready)), SIGTERM);
  });
  run_jobs(jobs, 1);
  killer.join();
  EXPECT_EQ(jobs[0].exit_status, 128 + SIGTERM);
}

}  // namespace rlnav::exp
