#pragma once
// A recording as the renderer's frames (docs/formats.md#recordings).
#include <vector>

#include "experiments/run/recording.hpp"
#include "sim/render/scene.hpp"

namespace rlnav::exp {

// The frames of a recording, one per pose; text overlays episode, step and return.
std::vector<Frame> to_frames(const EpisodeRecord& r, bool overlay = true);

}  // namespace rlnav::exp
