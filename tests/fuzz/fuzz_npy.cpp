// NumPy .npy files (BARN's path files), and the BARN conversion of a path read from one.
#include "fuzz_util.hpp"
#include "sim/gen/barn.hpp"
#include "sim/world/npy.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  rlnav::fuzz::expect_clean([&] {
    const rlnav::NpyArray a = rlnav::parse_npy(bytes, "p.npy");
    std::size_t n = 1;
    for (std::size_t d : a.shape) n *= d;
    if (n != a.data.size()) std::abort();  // the shape describes the data
    rlnav::barn_world(rlnav::SdfWorld{}, "w.world", a, "p.npy", rlnav::BarnLayout::Field, 0.155, 0.22, 3);
  });
  return 0;
}
