// Run configs with --set overrides (experiments/run/config.*): "key=value" lines, "%%", the config.
// Beside it: a small world `w.yaml` on an ASCII map.
#include <sstream>
#include <vector>

#include "experiments/run/config.hpp"
#include "fuzz_util.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const bool once = [] {
    rlnav::fuzz::write("m.txt", "########\n#......#\n#..##..#\n#......#\n########\n");
    rlnav::fuzz::write("w.yaml", "map: m.txt\ncell_size: 0.25\nstart: {cell: [1, 1]}\ngoal: {cell: [6, 3]}\nmax_steps: 50\n");
    return true;
  }();
  (void)once;
  auto [sets, cfg] = rlnav::fuzz::split(std::string(reinterpret_cast<const char*>(data), size));
  if (cfg.empty()) std::swap(sets, cfg);
  std::vector<std::string> overrides;
  std::istringstream in(sets);
  for (std::string l; std::getline(in, l);)
    if (!l.empty()) overrides.push_back(l);
  const std::string file = rlnav::fuzz::write("c.yaml", cfg);
  rlnav::fuzz::expect_clean([&] { rlnav::exp::load_run_config(file, overrides); });
  return 0;
}
