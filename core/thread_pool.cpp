#include "core/thread_pool.hpp"

#include <string>
#include <system_error>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

#include "core/error.hpp"

namespace rlnav {

namespace {
// About 100 us of polling before a thread sleeps.
constexpr int kSpins = 4000;
inline void relax() {
#if defined(__x86_64__)
  _mm_pause();
#endif
}
}  // namespace

ThreadPool::ThreadPool(int threads) : threads_(threads) {
  RLNAV_CHECK(threads >= 1);
  try {
    for (int t = 1; t < threads; ++t) workers_.emplace_back([this, t] { loop(t); });
  } catch (const std::system_error& e) {
    stop_all();
    throw InputError("threads " + std::to_string(threads) + ": only " + std::to_string(workers_.size() + 1) +
                     " could start (" + e.what() + ")");
  }
}

ThreadPool::~ThreadPool() { stop_all(); }

void ThreadPool::stop_all() {
  {
    std::lock_guard<std::mutex> l(m_);
    stop_ = true;
    ++gen_;
  }
  cv_.notify_all();
  for (auto& w : workers_)
    if (w.joinable()) w.join();
}

void ThreadPool::run(int n, const std::function<void(int)>& fn) {
  if (n <= 0) return;
  if (workers_.empty() || n == 1) {  // nothing to share: no wake-ups
    fn_ = &fn;
    n_ = n;
    error_ = nullptr;
    for (int i = 0; i < n; ++i) call(i);
    fn_ = nullptr;
    if (error_) std::rethrow_exception(error_);
    return;
  }
  {
    std::lock_guard<std::mutex> l(m_);
    fn_ = &fn;
    n_ = n;
    pending_.store(static_cast<int>(workers_.size()), std::memory_order_relaxed);
    error_ = nullptr;
    gen_.fetch_add(1, std::memory_order_release);
  }
  cv_.notify_all();
  work(0);
  for (int i = 0; i < kSpins && pending_.load(std::memory_order_acquire) != 0; ++i) relax();
  std::unique_lock<std::mutex> l(m_);
  done_cv_.wait(l, [this] { return pending_.load(std::memory_order_acquire) == 0; });
  fn_ = nullptr;
  if (error_) std::rethrow_exception(error_);
}

void ThreadPool::call(int i) {
  try {
    (*fn_)(i);
  } catch (...) {
    std::lock_guard<std::mutex> l(m_);
    if (!error_) error_ = std::current_exception();
  }
}

void ThreadPool::work(int t) {
  for (int i = t; i < n_; i += threads_) call(i);
}

void ThreadPool::loop(int t) {
  std::uint64_t seen = 0;
  for (;;) {
    for (int i = 0; i < kSpins && gen_.load(std::memory_order_acquire) == seen; ++i) relax();
    {
      std::unique_lock<std::mutex> l(m_);
      cv_.wait(l, [&] { return gen_.load(std::memory_order_acquire) != seen; });
      seen = gen_.load(std::memory_order_relaxed);
      if (stop_) return;
    }
    work(t);
    if (pending_.fetch_sub(1, std::memory_order_acq_rel) == 1) {
      std::lock_guard<std::mutex> l(m_);  // the caller cannot miss this between its check and its wait
      done_cv_.notify_one();
    }
  }
}

}  // namespace rlnav
