#include "core/fs.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

#include "core/error.hpp"

namespace rlnav {

namespace detail {
void check_failed(const char* cond, const char* file, int line) {
  std::fprintf(stderr, "rlnav: internal check failed: %s (%s:%d)\n", cond, file, line);
  std::abort();
}
}  // namespace detail

namespace {

const char* kind_of(mode_t m) {
  if (S_ISDIR(m)) return "a directory";
  if (S_ISFIFO(m)) return "a FIFO";
  if (S_ISCHR(m)) return "a character device";
  if (S_ISBLK(m)) return "a block device";
  if (S_ISSOCK(m)) return "a socket";
  return "not a regular file";
}

std::string limit_text(std::uint64_t n) {
  return n >= (1ull << 30) ? std::to_string(n >> 30) + " GiB" : std::to_string(n >> 20) + " MiB";
}

// Opens without blocking on a FIFO and checks what the descriptor is (symlinks followed).
int open_regular(const std::filesystem::path& path, std::uint64_t max_bytes, struct stat& st) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    const int e = errno;
    if (e == ENOENT) throw InputError(path.string() + ": file not found");
    throw InputError(path.string() + ": cannot open file (" + std::strerror(e) + ")");
  }
  if (::fstat(fd, &st) != 0) {
    ::close(fd);
    throw InputError(path.string() + ": cannot stat file");
  }
  if (!S_ISREG(st.st_mode)) {
    ::close(fd);
    throw InputError(path.string() + ": is " + kind_of(st.st_mode) + ", expected a regular file");
  }
  if (static_cast<std::uint64_t>(st.st_size) > max_bytes) {
    ::close(fd);
    throw InputError(path.string() + ": " + std::to_string(st.st_size) + " bytes, more than the " + limit_text(max_bytes) +
                     " limit for this kind of file");
  }
  return fd;
}

}  // namespace

bool input_exists(const std::filesystem::path& path) {
  std::error_code ec;
  const bool e = std::filesystem::exists(path, ec);
  if (ec) throw InputError(path.string() + ": " + ec.message());
  return e;
}

bool input_is_directory(const std::filesystem::path& path) {
  std::error_code ec;
  const bool d = std::filesystem::is_directory(path, ec);
  if (ec && ec != std::errc::no_such_file_or_directory && ec != std::errc::not_a_directory)
    throw InputError(path.string() + ": " + ec.message());
  return d;
}

namespace {

std::filesystem::path absolute_normal(const std::filesystem::path& p) {
  std::error_code ec;
  std::filesystem::path a = std::filesystem::absolute(p, ec);
  if (ec) a = p;
  return a.lexically_normal();
}

bool inside(const std::filesystem::path& p, const std::filesystem::path& folder) {
  auto f = folder.begin(), q = p.begin();
  for (; f != folder.end(); ++f, ++q) {
    if (f->empty()) continue;  // the trailing "" of "dir/"
    if (q == p.end() || *q != *f) return false;
  }
  return true;
}

}  // namespace

std::string portable_path(const std::filesystem::path& target, const std::filesystem::path& base) {
  const auto t = absolute_normal(target), b = absolute_normal(base);
  std::error_code ec;
  const auto project = absolute_normal(std::filesystem::current_path(ec));
  if (!ec && (inside(t, b) || (inside(t, project) && inside(b, project)))) {
    const auto rel = t.lexically_relative(b);
    if (!rel.empty()) return rel.string();
  }
  return t.string();
}

std::string resolve_portable(const std::string& stored, const std::filesystem::path& base, const std::string& fallback) {
  const std::filesystem::path p(stored);
  // An absolute path that is gone gets the fallback too (a folder written with absolute names, then moved).
  const std::string here = p.is_absolute() ? p.lexically_normal().string() : absolute_normal(base / p).string();
  std::error_code ec;
  if (!std::filesystem::exists(here, ec) && !fallback.empty() && std::filesystem::exists(fallback, ec)) return fallback;
  return here;
}

void require_regular_file(const std::filesystem::path& path, std::uint64_t max_bytes) {
  struct stat st {};
  ::close(open_regular(path, max_bytes, st));
}

std::string read_text_file(const std::filesystem::path& path, std::uint64_t max_bytes) {
  struct stat st {};
  const int fd = open_regular(path, max_bytes, st);
  std::string out(static_cast<std::size_t>(st.st_size), '\0');
  std::size_t got = 0;
  // Up to the size fstat gave (a file that grows meanwhile is read as it was).
  while (got < out.size()) {
    const ssize_t n = ::read(fd, out.data() + got, out.size() - got);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int e = errno;
      ::close(fd);
      throw InputError(path.string() + ": read error (" + std::strerror(e) + ")");
    }
    if (n == 0) break;
    got += static_cast<std::size_t>(n);
  }
  ::close(fd);
  out.resize(got);
  return out;
}

std::string data_file(const std::string& rel) {
  if (const char* d = std::getenv("RLNAV_DATA_DIR"); d && *d) return (std::filesystem::path(d) / rel).string();
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) return rel;
  return (exe.parent_path().parent_path() / "share" / "rlnav" / rel).lexically_normal().string();
}

void write_file_atomic(const std::filesystem::path& path, const std::string& content) {
  const std::filesystem::path tmp = path.string() + ".tmp" + std::to_string(::getpid());
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error(tmp.string() + ": cannot create (" + std::strerror(errno) + ")");
  const char* p = content.data();
  std::size_t left = content.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int e = errno;
      ::close(fd);
      ::unlink(tmp.c_str());
      throw std::runtime_error(tmp.string() + ": write failed (" + std::strerror(e) + ")");
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    ::unlink(tmp.c_str());
    throw std::runtime_error(tmp.string() + ": fsync/close failed");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int e = errno;
    ::unlink(tmp.c_str());
    throw std::runtime_error(path.string() + ": rename failed (" + std::strerror(e) + ")");
  }
  // Make the rename itself durable.
  const std::filesystem::path dir = path.has_parent_path() ? path.parent_path() : ".";
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
}

DirLock::DirLock(const std::string& dir, const std::string& name, const std::string& what) {
  const std::string file = dir + "/" + name;
  file_ = file;
  // Never through a symlink (it would write the pid into its target, outside the folder), and
  // only a regular file.
  fd_ = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW | O_NONBLOCK, 0644);
  if (fd_ < 0 && errno == ELOOP)
    throw InputError(file + ": the " + what + "'s lock file is a symbolic link; remove it (rlnav writes its own)");
  if (fd_ < 0) throw InputError(dir + ": cannot create the " + what + "'s lock file (" + std::strerror(errno) + ")");
  struct stat st {};
  if (::fstat(fd_, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd_);
    fd_ = -1;
    throw InputError(file + ": the " + what + "'s lock file is not a regular file; remove it");
  }
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    char b[32] = {};
    const ssize_t n = ::pread(fd_, b, sizeof b - 1, 0);
    ::close(fd_);
    fd_ = -1;
    throw InputError(dir + ": " + what + " is in use by another rlnav process" +
                     (n > 0 ? " (pid " + std::string(b, static_cast<std::size_t>(n)) + ")" : std::string()) +
                     "; one writer at a time");
  }
  const std::string pid = std::to_string(::getpid());
  // The pid is informational; the lock is held either way.
  if (::ftruncate(fd_, 0) == 0 && ::pwrite(fd_, pid.data(), pid.size(), 0) < 0) {
  }
}

DirLock::~DirLock() {
  if (fd_ >= 0) ::close(fd_);
}

void DirLock::remove() {
  if (fd_ < 0) return;
  ::unlink(file_.c_str());
  ::close(fd_);
  fd_ = -1;
}

}  // namespace rlnav
