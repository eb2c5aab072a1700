#pragma once
// A fixed pool of threads that runs fn(i) for i in [0, n), the caller working too. Task i always
// runs on thread i % threads() (the caller is thread 0), so an env stepped as the same task
// stays on one core with its caches: a shared counter that let tasks move between threads cost
// VectorEnv a tenth of its speed. Callers keep results deterministic by making the tasks of one
// run() independent of each other.
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace rlnav {

class ThreadPool {
 public:
  // InputError when a thread cannot start (a memory or process limit); the started ones are
  // stopped, never left waiting.
  explicit ThreadPool(int threads);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;
  int threads() const { return threads_; }
  // Returns when every task has run; the first exception a task threw is rethrown.
  void run(int n, const std::function<void(int)>& fn);

 private:
  void call(int i);
  void work(int t);
  void loop(int t);
  void stop_all();
  std::vector<std::thread> workers_;
  int threads_ = 1;
  std::mutex m_;
  std::condition_variable cv_, done_cv_;
  // Written under m_; read without it while spinning (a training tick's run() follows the last
  // by tens of microseconds, less than a sleeping thread takes to wake).
  std::atomic<std::uint64_t> gen_{0};
  std::atomic<int> pending_{0};
  bool stop_ = false;
  const std::function<void(int)>* fn_ = nullptr;
  int n_ = 0;
  std::exception_ptr error_;
};

}  // namespace rlnav
