#pragma once
// Training progress on stderr: one refreshing line on a terminal, plain periodic lines otherwise.
#include <chrono>
#include <string>

namespace rlnav::exp {

// What the line says of learning: the greedy success of the last `evaluations` one-episode
// evaluations (train.eval_every apart), and the policy train.keep_best keeps so far.
struct ProgressStatus {
  double success = 0;
  int evaluations = 0;
  int kept_episode = 0;  // 0: none (or no keep_best)
  double kept_success = 0;
};

class Progress {
 public:
  // first: episodes already done before this process (a resumed run), for the rate and ETA.
  Progress(std::string label, int total, bool quiet, int every = 0, int first = 0);
  void update(int done, const ProgressStatus& s);
  void finish(int done, const ProgressStatus& s);

 private:
  void print(int done, const ProgressStatus& s, bool final);
  std::string label_;
  int total_;
  bool quiet_, tty_;
  int every_, first_;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace rlnav::exp
