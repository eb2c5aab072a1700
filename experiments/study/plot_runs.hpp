#pragma once
// `rlnav plot RUN... [--out FILE.png]` (docs/cli.md#plot): learning curves of run folders side by
// side, without a sweep. Any run folder is read (a copied one, an unfinished one): its episodes.csv.
#include <string>
#include <vector>

namespace rlnav::exp {

// Writes `out_png` and beside it the curves it draws (`out_png` with .csv: run, episode, success,
// return, steps, wall_time_s), one line per run; returns the CSV's path. InputError naming the
// folder when one has no episodes; NoAnswer when no python3 with matplotlib is found (the CSV is
// written all the same).
std::string plot_runs(const std::vector<std::string>& run_dirs, const std::string& out_png);

}  // namespace rlnav::exp
