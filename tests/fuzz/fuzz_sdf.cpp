// Gazebo SDF worlds as BARN writes them: the cylinder reader, then the BARN conversion with a
// straight path through the field's middle.
#include "fuzz_util.hpp"
#include "sim/gen/barn.hpp"
#include "sim/world/sdf.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  rlnav::fuzz::expect_clean([&] {
    const rlnav::SdfWorld w = rlnav::parse_sdf_world(text, "w.world");
    rlnav::NpyArray path;
    path.shape = {30, 2};
    for (int c = 0; c < 30; ++c) path.data.push_back(15), path.data.push_back(c);
    rlnav::barn_world(w, "w.world", path, "p.npy", rlnav::BarnLayout::Arena, 0.155, 0.22, 3);
  });
  return 0;
}
