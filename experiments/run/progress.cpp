#include "experiments/run/progress.hpp"

#include <unistd.h>

#include <cstdio>

namespace rlnav::exp {

Progress::Progress(std::string label, int total, bool quiet, int every, int first)
    : label_(std::move(label)), total_(total), quiet_(quiet), tty_(::isatty(2) != 0),
      every_(every > 0 ? every : std::max(1, total / 10)), first_(first), start_(std::chrono::steady_clock::now()), last_(start_) {}

void Progress::update(int done, const ProgressStatus& s) {
  if (quiet_) return;
  const auto now = std::chrono::steady_clock::now();
  if (tty_) {
    if (now - last_ < std::chrono::milliseconds(100)) return;
    last_ = now;
    print(done, s, false);
  } else if (done % every_ == 0 && done < total_) {
    print(done, s, false);
  }
}

void Progress::finish(int done, const ProgressStatus& s) {
  if (quiet_) return;
  print(done, s, true);
}

void Progress::print(int done, const ProgressStatus& s, bool final) {
  const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double rate = el > 0 ? (done - first_) / el : 0.0;
  const double eta = rate > 0 ? (total_ - done) / rate : 0.0;
  char kept[96] = "";
  if (s.kept_episode > 0) std::snprintf(kept, sizeof kept, "  kept: episode %d, test %.2f", s.kept_episode, s.kept_success);
  std::fprintf(stderr, "%s%s: episode %d/%d  %.1f ep/s  ETA %.1fs  greedy success %.2f (last %d evaluations, one episode each)%s%s",
               tty_ ? "\r" : "", label_.c_str(), done, total_, rate, final ? 0.0 : eta, s.success, s.evaluations, kept,
               tty_ && !final ? "   " : "\n");
  std::fflush(stderr);
}

}  // namespace rlnav::exp
