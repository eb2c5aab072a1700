#include "sim/render/video.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "core/error.hpp"

extern char** environ;

namespace rlnav {

namespace fs = std::filesystem;

std::string find_on_path(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::stringstream ss(path ? path : "/usr/bin:/bin");
  std::string dir;
  while (std::getline(ss, dir, ':')) {
    if (dir.empty()) continue;
    const fs::path p = fs::path(dir) / name;
    if (::access(p.c_str(), X_OK) == 0 && !fs::is_directory(p)) return p.string();
  }
  return {};
}

std::string find_ffmpeg() {
  if (const char* e = std::getenv("RLNAV_FFMPEG"); e && *e) return ::access(e, X_OK) == 0 ? std::string(e) : std::string();
  return find_on_path("ffmpeg");
}

Mp4Writer::Mp4Writer(const std::string& file, int width, int height, double fps)
    : file_(file), width_(width), height_(height) {
  if (width < 2 || height < 2 || width % 2 || height % 2)
    throw InputError(file + ": video size " + std::to_string(width) + "x" + std::to_string(height) +
                     " must be even in both directions (yuv420p)");
  if (!(fps > 0 && fps <= 1000)) throw InputError(file + ": frame rate must be in (0, 1000]");
  const std::string ffmpeg = find_ffmpeg();
  if (ffmpeg.empty())
    throw InputError("ffmpeg not found (install Debian's ffmpeg, or point RLNAV_FFMPEG at one); needed for " + file);
  // A dead ffmpeg must surface as an error from write(), not kill us with SIGPIPE.
  ::signal(SIGPIPE, SIG_IGN);
  std::error_code ec;
  const fs::path parent = fs::path(file).parent_path();
  if (!parent.empty()) fs::create_directories(parent, ec);
  if (ec) throw InputError(file + ": cannot create its folder (" + ec.message() + ")");
  log_ = file + ".ffmpeg.log";
  int pipefd[2];
  if (::pipe2(pipefd, O_CLOEXEC) != 0) throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
  char rate[32];
  std::snprintf(rate, sizeof rate, "%.6g", fps);
  const std::string size = std::to_string(width) + "x" + std::to_string(height);
  std::vector<std::string> args = {ffmpeg, "-hide_banner", "-loglevel", "error", "-nostdin", "-y",
                                   "-f", "rawvideo", "-pix_fmt", "rgb24", "-s", size, "-r", rate, "-i", "-",
                                   "-an", "-c:v", "libx264", "-preset", "veryfast", "-crf", "18",
                                   "-pix_fmt", "yuv420p", "-movflags", "+faststart", file};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, pipefd[0], 0);
  posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 2, log_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  const int rc = posix_spawn(&pid_, ffmpeg.c_str(), &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  ::close(pipefd[0]);
  if (rc != 0) {
    ::close(pipefd[1]);
    throw std::runtime_error("cannot start " + ffmpeg + ": " + std::strerror(rc));
  }
  fd_ = pipefd[1];
}

std::string Mp4Writer::fail_message() {
  std::ifstream in(log_);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  if (text.size() > 1500) text = "..." + text.substr(text.size() - 1500);
  return text.empty() ? "(no message)" : text;
}

void Mp4Writer::write(const Image& frame) {
  RLNAV_CHECK(fd_ >= 0);
  RLNAV_CHECK(frame.width == width_ && frame.height == height_);
  const char* p = reinterpret_cast<const char*>(frame.rgb.data());
  std::size_t left = frame.rgb.size();
  while (left > 0) {
    const ssize_t n = ::write(fd_, p, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      ::close(fd_);
      fd_ = -1;
      int status = 0;
      ::waitpid(pid_, &status, 0);
      pid_ = -1;
      throw std::runtime_error(file_ + ": ffmpeg stopped reading frames: " + fail_message());
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  ++frames_;
}

void Mp4Writer::close() {
  if (fd_ >= 0) {
    ::close(fd_);
    fd_ = -1;
  }
  if (pid_ < 0) return;
  int status = 0;
  while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
  }
  pid_ = -1;
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw std::runtime_error(file_ + ": ffmpeg failed: " + fail_message());
  if (frames_ == 0) throw std::runtime_error(file_ + ": no frames were written");
  std::error_code ec;
  fs::remove(log_, ec);
}

Mp4Writer::~Mp4Writer() {
  if (fd_ >= 0) ::close(fd_);
  if (pid_ > 0) {
    int status = 0;
    ::waitpid(pid_, &status, 0);
  }
}

}  // namespace rlnav
