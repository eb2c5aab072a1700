#pragma once
// Filming episodes (docs/formats.md#recordings): a recording through the renderer into an
// H.264 MP4 and/or PNG frames.
#include <string>

#include "experiments/media/frames.hpp"
#include "experiments/run/recording.hpp"
#include "sim/render/renderer.hpp"

namespace rlnav::exp {

struct FilmOptions {
  RenderOptions render;
  std::string mp4;         // empty: no video
  std::string frames_dir;  // empty: no PNG frames (frame_000000.png, ...)
  std::string last_png;    // empty: none; else the last frame as a still
  double fps = 0;          // 0: the recording's (one frame per control step)
  bool overlay = true;
  std::vector<std::string> package_path;  // for the recording's URDF
};

struct FilmResult {
  int frames = 0;
  double seconds = 0;       // wall time of the whole film
  std::string gl;           // the renderer and GL version used
};

FilmResult film(const EpisodeRecord& r, const FilmOptions& o);

// The physics robot driving a constant command from the world's start for `seconds` (rounded to
// control steps), recorded with a noise-free lidar scan at every step when asked.
EpisodeRecord drive_episode(const std::string& world_file, const std::string& urdf, const std::vector<std::string>& package_path,
                            double v, double omega, double seconds, bool lidar);

}  // namespace rlnav::exp
