#include "sim/render/video.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cstdint>
#include <cstdio>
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

void require_writable_output(const std::string& file, const std::string& extension) {
  fs::path p(file);
  std::string ext = p.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext != extension)
    throw InputError(file + ": the file name must end in " + extension + " (got '" + p.extension().string() + "')");
  std::error_code ec;
  if (fs::is_directory(p, ec)) throw InputError(file + ": is a folder");
  const fs::path parent = p.parent_path().empty() ? fs::path(".") : p.parent_path();
  fs::create_directories(parent, ec);
  if (ec) throw InputError(file + ": cannot create its folder (" + ec.message() + ")");
  if (::access(parent.c_str(), W_OK | X_OK) != 0)
    throw InputError(file + ": its folder " + parent.string() + " is not writable (" + std::strerror(errno) + ")");
}

void check_mp4(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error(file + ": cannot read it back");
  in.seekg(0, std::ios::end);
  const auto size = static_cast<std::uint64_t>(in.tellg());
  in.seekg(0);
  // The top-level boxes (ISO/IEC 14496-12, 4.2): 32-bit size + type, size 1: 64-bit size follows.
  // A file cut short (a full disk) leaves no moov or a box that runs past the end.
  std::uint64_t at = 0;
  bool ftyp = false, moov = false;
  while (at < size) {
    unsigned char h[16];
    if (size - at < 8) throw std::runtime_error(file + ": broken MP4 (a box header cut off at byte " + std::to_string(at) + ")");
    in.seekg(static_cast<std::streamoff>(at));
    in.read(reinterpret_cast<char*>(h), 8);
    std::uint64_t len = (std::uint64_t{h[0]} << 24) | (std::uint64_t{h[1]} << 16) | (std::uint64_t{h[2]} << 8) | h[3];
    const std::string type(reinterpret_cast<const char*>(h + 4), 4);
    if (len == 1) {
      if (size - at < 16) throw std::runtime_error(file + ": broken MP4 (a box header cut off)");
      in.read(reinterpret_cast<char*>(h + 8), 8);
      len = 0;
      for (int i = 8; i < 16; ++i) len = len << 8 | h[i];
    }
    if (len < 8 || len > size - at)
      throw std::runtime_error(file + ": broken MP4 (box '" + type + "' at byte " + std::to_string(at) + " runs past the end: the disk full?)");
    if (at == 0) ftyp = type == "ftyp";
    moov = moov || type == "moov";
    at += len;
  }
  if (!ftyp || !moov) throw std::runtime_error(file + ": broken MP4 (no " + std::string(ftyp ? "moov" : "ftyp") + " box: the disk full?)");
}

namespace {
// A new file from a mkstemps template, closed; its name.
std::string make_temp(const fs::path& dir, const std::string& stem, const std::string& suffix) {
  std::string t = (dir / (stem + "XXXXXX" + suffix)).string();
  const int fd = ::mkstemps(t.data(), static_cast<int>(suffix.size()));
  if (fd < 0) throw InputError(t + ": cannot create (" + std::string(std::strerror(errno)) + ")");
  // mkstemps makes it 0600; the video gets the mode any new file gets here (0644 under umask 022).
  const mode_t mask = ::umask(0);
  ::umask(mask);
  if (::fchmod(fd, 0666 & ~mask) != 0) {
  }
  ::close(fd);
  return t;
}
}  // namespace

Mp4Writer::Mp4Writer(const std::string& file, int width, int height, double fps)
    : file_(file), width_(width), height_(height) {
  if (width < 2 || height < 2 || width % 2 || height % 2)
    throw InputError(file + ": video size " + std::to_string(width) + "x" + std::to_string(height) +
                     " must be even in both directions (yuv420p)");
  if (!(fps > 0 && fps <= 1000)) throw InputError(file + ": frame rate must be in (0, 1000]");
  require_writable_output(file, ".mp4");
  const std::string ffmpeg = find_ffmpeg();
  if (ffmpeg.empty())
    throw InputError("ffmpeg not found (install Debian's ffmpeg, or point RLNAV_FFMPEG at one); needed for " + file);
  // A dead ffmpeg must surface as an error from write(), not kill us with SIGPIPE.
  ::signal(SIGPIPE, SIG_IGN);
  // ffmpeg writes a temp file beside FILE, renamed over it only once checked: a failed or cut
  // short video never replaces a good one. Its messages go to a temp file of our own (never
  // FILE.ffmpeg.log, which may be the user's).
  const fs::path parent = fs::path(file).parent_path().empty() ? fs::path(".") : fs::path(file).parent_path();
  tmp_ = make_temp(parent, "." + fs::path(file).filename().string() + ".", ".part");
  std::error_code ec;
  try {
    log_ = make_temp(fs::temp_directory_path(ec), "rlnav-ffmpeg-", ".log");
  } catch (...) {
    fs::remove(tmp_, ec);
    throw;
  }
  int pipefd[2];
  if (::pipe2(pipefd, O_CLOEXEC) != 0) {
    discard();
    throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
  }
  char rate[32];
  std::snprintf(rate, sizeof rate, "%.6g", fps);
  const std::string size = std::to_string(width) + "x" + std::to_string(height);
  std::vector<std::string> args = {ffmpeg, "-hide_banner", "-loglevel", "error", "-nostdin", "-y",
                                   "-f", "rawvideo", "-pix_fmt", "rgb24", "-s", size, "-r", rate, "-i", "-",
                                   "-an", "-c:v", "libx264", "-preset", "veryfast", "-crf", "18",
                                   "-pix_fmt", "yuv420p", "-movflags", "+faststart", "-f", "mp4", tmp_};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, pipefd[0], 0);
  posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 2, log_.c_str(), O_WRONLY | O_TRUNC, 0644);
  const int rc = posix_spawn(&pid_, ffmpeg.c_str(), &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  ::close(pipefd[0]);
  if (rc != 0) {
    ::close(pipefd[1]);
    discard();
    throw std::runtime_error("cannot start " + ffmpeg + ": " + std::strerror(rc));
  }
  fd_ = pipefd[1];
}

void Mp4Writer::discard() {
  std::error_code ec;
  if (!tmp_.empty()) fs::remove(tmp_, ec);
  if (!log_.empty()) fs::remove(log_, ec);
  tmp_.clear();
  log_.clear();
}

std::string Mp4Writer::fail_message() {
  std::ifstream in(log_);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  if (text.size() > 1500) text = "..." + text.substr(text.size() - 1500);
  return text;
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
      const std::string msg = fail_message();
      discard();
      throw std::runtime_error(file_ + ": ffmpeg stopped reading frames: " + (msg.empty() ? "(no message)" : msg));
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
  // With -loglevel error any message is an error: ffmpeg exits 0 after "Error writing trailer"
  // on a full disk.
  const std::string msg = fail_message();
  try {
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || !msg.empty())
      throw std::runtime_error(file_ + ": ffmpeg failed: " + (msg.empty() ? "(no message)" : msg));
    if (frames_ == 0) throw std::runtime_error(file_ + ": no frames were written");
    check_mp4(tmp_);
    const int fd = ::open(tmp_.c_str(), O_RDONLY);
    if (fd < 0 || ::fsync(fd) != 0) {
      const int e = errno;
      if (fd >= 0) ::close(fd);
      throw std::runtime_error(file_ + ": cannot sync (" + std::string(std::strerror(e)) + ")");
    }
    ::close(fd);
    std::error_code ec;
    fs::rename(tmp_, file_, ec);
    if (ec) throw std::runtime_error(file_ + ": cannot rename the finished video into place (" + ec.message() + ")");
    tmp_.clear();
  } catch (...) {
    discard();
    throw;
  }
  discard();
}

Mp4Writer::~Mp4Writer() {
  if (fd_ >= 0) ::close(fd_);
  if (pid_ > 0) {
    int status = 0;
    ::waitpid(pid_, &status, 0);
  }
  discard();
}

}  // namespace rlnav
