// ASCII maps (sim/world/grid_map.*): '#'/'.'/'S'/'G' text.
#include "fuzz_util.hpp"
#include "sim/world/grid_map.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  rlnav::fuzz::expect_clean([&] { rlnav::parse_ascii_map(text, "fuzz.txt"); });
  return 0;
}
