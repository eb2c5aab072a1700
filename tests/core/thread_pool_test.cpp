#include "core/thread_pool.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <thread>
#include <vector>

#include "core/error.hpp"

namespace rlnav {

TEST(ThreadPool, RunsEveryTaskOnceOnAnyNumberOfThreads) {
  for (int threads : {1, 2, 3}) {
    ThreadPool pool(threads);
    EXPECT_EQ(pool.threads(), threads);
    for (int n : {0, 1, 2, 5, 100}) {
      std::vector<int> hits(static_cast<std::size_t>(n), 0);
      pool.run(n, [&](int i) { ++hits[static_cast<std::size_t>(i)]; });
      for (int i = 0; i < n; ++i) EXPECT_EQ(hits[static_cast<std::size_t>(i)], 1) << threads << " threads, task " << i;
    }
  }
}

// The threads share the tasks: while one task waits for another, a second thread must be
// running it (with one thread per task there is no deadlock whatever the order).
TEST(ThreadPool, TasksRunOnSeveralThreadsAtOnce) {
  ThreadPool pool(2);
  std::atomic<int> arrived{0};
  pool.run(2, [&](int) {
    ++arrived;
    while (arrived.load() < 2) std::this_thread::yield();
  });
  EXPECT_EQ(arrived.load(), 2);
}

// Task i runs on thread i mod threads(), the caller's being 0: an env stepped as task i stays on
// one thread from run to run.
TEST(ThreadPool, ATaskAlwaysRunsOnTheSameThread) {
  ThreadPool pool(3);
  std::vector<std::thread::id> first(7), now(7);
  pool.run(7, [&](int i) { first[static_cast<std::size_t>(i)] = std::this_thread::get_id(); });
  for (int rep = 0; rep < 20; ++rep) {
    pool.run(7, [&](int i) { now[static_cast<std::size_t>(i)] = std::this_thread::get_id(); });
    EXPECT_EQ(now, first);
  }
  EXPECT_EQ(first[0], std::this_thread::get_id());
  for (int i = 0; i < 7; ++i)
    for (int j = 0; j < 7; ++j) EXPECT_EQ(first[static_cast<std::size_t>(i)] == first[static_cast<std::size_t>(j)], i % 3 == j % 3) << i << " " << j;
}

TEST(ThreadPool, RethrowsATasksExceptionAfterTheRest) {
  ThreadPool pool(2);
  std::atomic<int> ran{0};
  EXPECT_THROW(pool.run(10,
                        [&](int i) {
                          ++ran;
                          if (i == 3) throw std::runtime_error("task 3");
                        }),
               std::runtime_error);
  EXPECT_EQ(ran.load(), 10);
  std::atomic<int> after{0};
  pool.run(3, [&](int) { ++after; });  // still usable
  EXPECT_EQ(after.load(), 3);
}

}  // namespace rlnav
