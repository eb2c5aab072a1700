#pragma once
// A recorded physics episode as an MCAP file for Foxglove (docs/export.md#episodes-in-foxglove):
// JSON messages on channels with Foxglove's schemas (the map, the transforms of the EKF pose and of
// ground truth, the lidar, the robot and the moving obstacles, the route and the driven path, the
// outcome) and rlnav's own (sonar ranges, commands proposed and executed, rewards).
#include <string>

#include "experiments/run/recording.hpp"

namespace rlnav::exp {

// The file's bytes. The recording's world (and robot) must load; a recording without lidar gets
// noise-free scans cast from its poses, as the Recorder casts them. InputError for a grid recording.
std::string episode_mcap(const EpisodeRecord& r, const std::string& source);

}  // namespace rlnav::exp
