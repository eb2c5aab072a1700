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

// Before any work: `file` ends in `extension` (".mp4", ".png"), is not a folder, and its folder
// exists or can be made and is writable; InputError naming the file otherwise.
void require_writable_output(const std::string& file, const std::string& extension);
// A finished MP4's top-level boxes: ftyp first, a moov, none running past the end (a file cut
// short by a full disk); std::runtime_error naming the file otherwise.
void check_mp4(const std::string& file);

class Mp4Writer {
 public:
  // InputError (exit 2) when ffmpeg is missing, the size is odd or `file` is not a writable .mp4
  // path (require_writable_output); std::runtime_error when it cannot be started. FILE appears
  // only after a successful close(), whole and checked (check_mp4).
  Mp4Writer(const std::string& file, int width, int height, double fps);
  ~Mp4Writer();  // closes without waiting for errors; call close() to know
  Mp4Writer(const Mp4Writer&) = delete;
  Mp4Writer& operator=(const Mp4Writer&) = delete;

  void write(const Image& frame);
  // Ends the stream and waits for ffmpeg; std::runtime_error with ffmpeg's last words on failure.
  void close();
  int frames() const { return frames_; }

 private:
  std::string file_, tmp_, log_;
  int width_, height_, frames_ = 0;
  int fd_ = -1;
  pid_t pid_ = -1;
  std::string fail_message();
  void discard();  // removes the temp video and log
};

}  // namespace rlnav
