#pragma once
// H.264 MP4 through the ffmpeg command line: raw RGB frames on a pipe, yuv420p out, so any
// player shows it. One writer, one file.
#include <string>
#include <sys/types.h>

#include "sim/render/image.hpp"

namespace rlnav {

// The ffmpeg to use: $RLNAV_FFMPEG, else `ffmpeg` on PATH. Empty when there is none.
std::string find_ffmpeg();
// Any executable by name on PATH; empty when absent.
std::string find_on_path(const std::string& name);

class Mp4Writer {
 public:
  // InputError (exit 2) when ffmpeg is missing or the size is odd; std::runtime_error when it
  // cannot be started.
  Mp4Writer(const std::string& file, int width, int height, double fps);
  ~Mp4Writer();  // closes without waiting for errors; call close() to know
  Mp4Writer(const Mp4Writer&) = delete;
  Mp4Writer& operator=(const Mp4Writer&) = delete;

  void write(const Image& frame);
  // Ends the stream and waits for ffmpeg; std::runtime_error with ffmpeg's last words on failure.
  void close();
  int frames() const { return frames_; }

 private:
  std::string file_, log_;
  int width_, height_, frames_ = 0;
  int fd_ = -1;
  pid_t pid_ = -1;
  std::string fail_message();
};

}  // namespace rlnav
