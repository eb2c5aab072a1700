#include "experiments/run/progress.hpp"

#include <unistd.h>

#include <cstdio>

namespace rlnav::exp {

Progress::Progress(std::string label, int total, bool quiet, int every, int first)
    : label_(std::move(label)), total_(total), quiet_(quiet), tty_(::isatty(2) != 0),
      every_(every > 0 ? every : std::max(1, total / 10)), first_(first), start_(std::chrono::steady_clock::now()), last_(start_) {}

void Progress::update(int done, double success_rate) {
  if (quiet_) return;
  const auto now = std::chrono::steady_clock::now();
  if (tty_) {
    if (now - last_ < std::chrono::milliseconds(100)) return;
    last_ = now;
    print(done, success_rate, false);
  } else if (done % every_ == 0 && done < total_) {
    print(done, success_rate, false);
  }
}

void Progress::finish(int done, double success_rate) {
  if (quiet_) return;
  print(done, success_rate, true);
}

void Progress::print(int done, double success_rate, bool final) {
  const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double rate = el > 0 ? (done - first_) / el : 0.0;
  const double eta = rate > 0 ? (total_ - done) / rate : 0.0;
  std::fprintf(stderr, "%s%s: episode %d/%d  %.1f ep/s  ETA %.1fs  greedy success (last 20) %.2f%s",
               tty_ ? "\r" : "", label_.c_str(), done, total_, rate, final ? 0.0 : eta, success_rate,
               tty_ && !final ? "   " : "\n");
  std::fflush(stderr);
}

}  // namespace rlnav::exp
