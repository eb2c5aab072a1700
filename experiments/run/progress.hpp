#pragma once
// Training progress on stderr: one refreshing line on a terminal, plain periodic lines otherwise.
#include <chrono>
#include <string>

namespace rlnav::exp {

class Progress {
 public:
  // first: episodes already done before this process (a resumed run), for the rate and ETA.
  Progress(std::string label, int total, bool quiet, int every = 0, int first = 0);
  void update(int done, double success_rate);
  void finish(int done, double success_rate);

 private:
  void print(int done, double success_rate, bool final);
  std::string label_;
  int total_;
  bool quiet_, tty_;
  int every_, first_;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace rlnav::exp
