#include "experiments/study/plot_runs.hpp"

#include <filesystem>
#include <set>
#include <sstream>

#include "core/error.hpp"
#include "core/fs.hpp"
#include "core/text.hpp"
#include "experiments/run/metrics.hpp"
#include "experiments/run/results.hpp"
#include "experiments/run/run_dir.hpp"
#include "experiments/study/jobs.hpp"

namespace rlnav::exp {

namespace fs = std::filesystem;

std::string plot_runs(const std::vector<std::string>& run_dirs, const std::string& out_png) {
  if (run_dirs.empty()) throw InputError("plot: give at least one run folder");
  if (fs::path(out_png).extension() != ".png") throw InputError("--out " + out_png + ": expected a .png file");
  // Labels: the folder's name, or with its parent where two runs share a name.
  std::vector<std::string> labels;
  std::multiset<std::string> names;
  for (const auto& d : run_dirs) names.insert(fs::path(d).lexically_normal().filename().string());
  std::ostringstream csv;
  csv << "run,episode,success,return,steps,wall_time_s\n";
  for (const auto& d : run_dirs) {
    if (!input_is_directory(d)) throw InputError(d + ": not a run folder (no such directory)");
    const RunDir rd(d);
    if (!input_exists(rd.episodes())) throw InputError(d + ": not a run folder (no episodes.csv)");
    const std::vector<EpisodeRow> rows = read_episodes(rd.episodes().string());
    if (rows.empty()) throw InputError(rd.episodes().string() + ": no episodes yet");
    const fs::path p = fs::absolute(d).lexically_normal();
    const std::string name = (p.has_filename() ? p : p.parent_path()).filename().string();
    std::string label = names.count(name) > 1 ? (p.parent_path().filename() / name).string() : name;
    for (char& c : label)
      if (c == ',' || c == '"' || c == '\n' || c == '\r') c = '_';  // a CSV field as it is
    for (const CurvePoint& c : learning_curve(rows))
      csv << label << "," << c.episode << "," << csv_number(c.success, "%.6g") << "," << csv_number(c.ret, "%.6g") << ","
          << csv_number(c.steps, "%.6g") << "," << csv_number(c.wall_time_s, "%.6g") << "\n";
  }
  const std::string csv_file = (fs::path(out_png).replace_extension(".csv")).string();
  write_file_atomic(csv_file, csv.str());
  const std::string python = find_python();
  if (python.empty())
    throw NoAnswer("no python3 with matplotlib found (install Debian's python3-matplotlib, or set RLNAV_PYTHON); the curves are in " +
                   csv_file);
  std::vector<Job> p(1);
  p[0].label = "plot";
  p[0].dir = (fs::path(out_png).replace_extension("")).string() + ".plot";
  p[0].truncate_log = true;
  p[0].argv = {python, data_file("tools/plot_runs.py"), csv_file, out_png};
  if (!run_jobs(p, 1, "plot").empty())
    throw std::runtime_error("plotting failed (log " + p[0].dir + ".log)");
  std::error_code ec;
  fs::remove(p[0].dir + ".log", ec);  // nothing to keep once the figure is there
  return csv_file;
}

}  // namespace rlnav::exp
