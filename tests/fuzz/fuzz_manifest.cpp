// Sweep manifests (experiments/study/manifest.*): read, then each trial's status from its folder
// and its Slurm status file, as `sweep status` and a resume do. Input: manifest.json, then
// "\n%%\n" and status/0.json.
#include <filesystem>

#include "experiments/study/manifest.hpp"
#include "fuzz_util.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto [manifest, status] = rlnav::fuzz::split(std::string(reinterpret_cast<const char*>(data), size));
  const auto dir = rlnav::fuzz::scratch() / "sweep";
  std::filesystem::create_directories(dir / "status");
  rlnav::fuzz::write("sweep/manifest.json", manifest);
  rlnav::fuzz::write("sweep/status/0.json", status);
  rlnav::fuzz::expect_clean([&] {
    auto m = rlnav::exp::read_manifest(dir.string());
    for (auto& e : m.entries) {
      rlnav::exp::trial_status(dir.string(), e);
      rlnav::exp::merge_status(dir.string(), e);
    }
  });
  return 0;
}
