#pragma once
// `rlnav reproduce paper`: every algorithm of the comparison, N seeds each, as parallel
// `rlnav run` processes; then summary.csv, report.md and learning_curves.png.
#include <string>
#include <vector>

namespace rlnav::exp {

struct ReproduceOptions {
  std::string out = "reproduce/paper";
  int seeds = 10;
  int jobs = 0;        // 0: the core count
  int episodes = 0;    // 0: each config's own budget
  std::vector<std::string> only;
  std::string rlnav_exe;    // the rlnav binary that runs each `rlnav run` (absolute path)
  std::string configs_dir;  // default: the source tree's experiments/paper
};

int reproduce_paper(const ReproduceOptions& o);

}  // namespace rlnav::exp
