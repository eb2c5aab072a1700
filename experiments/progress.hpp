#pragma once
// Training progress on stderr: one refreshing line on a terminal, plain periodic lines otherwise.
#include <chrono>
#include <string>

namespace rlnav::exp {

class Progress {
 public:
  Progress(std::string label, int total, bool quiet, int every = 0);
  void update(int done, double success_rate);
  void finish(int done, double success_rate);

 private:
  void print(int done, double success_rate, bool final);
  std::string label_;
  int total_;
  bool quiet_, tty_;
  int every_;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace rlnav::exp
