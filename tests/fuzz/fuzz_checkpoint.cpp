// Checkpoints (experiments/run/checkpoint.*, the learners' load/load_state): the input is the payload,
// sealed with matching lengths and checksums so the fuzzer reaches the sections and the learner
// state; read as `rlnav eval` does (the policy) and as a resume does (the whole training state)
// for the learner the first byte picks.
#include <memory>
#include <sstream>

#include "experiments/run/checkpoint.hpp"
#include "experiments/run/config.hpp"
#include "experiments/run/run.hpp"
#include "fuzz_util.hpp"

namespace {
const char* const kAgents[] = {
    "  type: dyna_q\n  planning_steps: 2\n  epsilon: {schedule: fixed, value: 0.2}\n",
    "  type: sarsa\n  epsilon: {schedule: linear, start: 0.5, end: 0.1, decay_episodes: 3}\n",
    ("  type: ddpg\n  hidden: 8\n  batch: 4\n  warmup: 4\n  buffer: 64\n  replay: {kind: prioritized}\n"
     "  noise: {kind: ou, sigma: 0.3}\n  epsilon: {schedule: adaptive, min: 0.0, max: 0.3}\n"),
    "  type: td3\n  hidden: 8\n  batch: 4\n  warmup: 4\n  buffer: 64\n",
};
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace rlnav;
  static std::unique_ptr<agent::Learner> learners[4];
  static const bool once = [] {
    fuzz::write("m.txt", "######\n#....#\n#....#\n######\n");
    fuzz::write("w.yaml", "map: m.txt\ncell_size: 0.25\nstart: {cell: [1, 1]}\ngoal: {cell: [4, 2]}\nmax_steps: 20\n");
    for (int k = 0; k < 4; ++k) {
      std::filesystem::create_directories(fuzz::scratch() / ("run" + std::to_string(k)));
      const std::string cfg = fuzz::write("run" + std::to_string(k) + "/config.resolved.yaml",
                                          "world: ../w.yaml\nseed: 1\ntrain: {episodes: 3}\nagent:\n" + std::string(kAgents[k]));
      const auto c = exp::load_run_config(cfg);
      learners[k] = exp::make_learner(c, exp::make_env(c)->spec());
    }
    return true;
  }();
  (void)once;
  if (size < 1) return 0;
  const int k = data[0] % 4;
  const std::string file = fuzz::write("run" + std::to_string(k) + "/checkpoint.bin",
                                       exp::seal_checkpoint(std::string_view(reinterpret_cast<const char*>(data + 1), size - 1)));
  fuzz::expect_clean([&] { exp::load_checkpoint(file); });
  fuzz::expect_clean([&] {
    const exp::Checkpoint c = exp::read_checkpoint(file);
    std::istringstream in(std::string(c.learner()));
    try {
      learners[k]->load_state(in);
    } catch (const std::runtime_error& e) {
      throw InputError(e.what());  // as the resume path reports a bad learner state
    }
  });
  return 0;
}
