// World files (sim/world/world.*): the YAML beside a small ASCII map `m.txt`.
#include "fuzz_util.hpp"
#include "sim/world/world.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const bool once = [] {
    rlnav::fuzz::write("m.txt", "########\n#S.....#\n#..##..#\n#.....G#\n########\n");
    return true;
  }();
  (void)once;
  const std::string file = rlnav::fuzz::write("world.yaml", std::string(reinterpret_cast<const char*>(data), size));
  rlnav::fuzz::expect_clean([&] { rlnav::load_world(file); });
  return 0;
}
