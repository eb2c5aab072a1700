// The xacro leftovers we resolve before urdfdom parses (sim/robot/urdf_text.*): arguments,
// properties and ${...} expressions.
#include "fuzz_util.hpp"
#include "sim/robot/urdf_text.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  rlnav::fuzz::expect_clean([&] { rlnav::expand_xacro_leftovers(text, "r.urdf"); });
  return 0;
}
