// Meshes through our loader and assimp (sim/robot/mesh.*): the first byte picks the format.
#include "fuzz_util.hpp"
#include "sim/robot/mesh.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  static const char* const ext[] = {".stl", ".obj", ".ply", ".dae"};
  const std::string file =
      rlnav::fuzz::write(std::string("mesh") + ext[data[0] % 4], std::string(reinterpret_cast<const char*>(data + 1), size - 1));
  rlnav::fuzz::expect_clean([&] { rlnav::load_mesh(file); });
  return 0;
}
