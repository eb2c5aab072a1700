// ROS map_server maps: the YAML and its PGM image, one input as "YAML\n%%\nPGM".
#include "fuzz_util.hpp"
#include "sim/world/grid_map.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto [yaml, pgm] = rlnav::fuzz::split(std::string(reinterpret_cast<const char*>(data), size));
  rlnav::fuzz::write("map.pgm", pgm);
  const std::string file = rlnav::fuzz::write("map.yaml", yaml);
  rlnav::fuzz::expect_clean([&] { rlnav::load_ros_map(file); });
  return 0;
}
