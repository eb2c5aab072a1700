// Episode recordings (experiments/run/recording.*, experiments/media/frames.*): load, then turn into frames as `render` does.
#include "experiments/media/frames.hpp"
#include "experiments/run/recording.hpp"
#include "fuzz_util.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string file = rlnav::fuzz::write("rec.json", std::string(reinterpret_cast<const char*>(data), size));
  rlnav::fuzz::expect_clean([&] {
    const auto r = rlnav::exp::load_record(file);
    rlnav::exp::to_frames(r);
  });
  return 0;
}
