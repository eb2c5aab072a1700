#include "experiments/run/checkpoint.hpp"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <ostream>
#include <streambuf>
#include <vector>

#include "core/error.hpp"
#include "core/fs.hpp"
#include "core/serial.hpp"

namespace rlnav::exp {

namespace {

constexpr char kMagic[8] = {'R', 'L', 'N', 'A', 'V', 'C', 'K', '\n'};
constexpr std::uint32_t kEndian = 0x01020304;
constexpr std::size_t kHeader = 40;  // magic, version, endian, payload length, payload hash, state hash

// The header's fields in order: magic, version, byte order, payload length, checksum, state hash.
void put_header(char* h, std::uint64_t len, std::uint64_t payload_hash, std::uint64_t state_hash) {
  std::memcpy(h, kMagic, 8);
  std::memcpy(h + 8, &kCheckpointVersion, 4);
  std::memcpy(h + 12, &kEndian, 4);
  std::memcpy(h + 16, &len, 8);
  std::memcpy(h + 24, &payload_hash, 8);
  std::memcpy(h + 32, &state_hash, 8);
}

// An output buffer onto a file descriptor that hashes what passes through it.
class HashingFdBuf final : public std::streambuf {
 public:
  HashingFdBuf(int fd, Hash64* hash, std::uint64_t kill_after)
      : fd_(fd), hash_(hash), kill_after_(kill_after), buf_(1 << 20) {
    setp(buf_.data(), buf_.data() + buf_.size());
  }
  int error() const { return errno_; }
  std::uint64_t written() const { return written_; }
  bool flush_all() { return drain(); }

 protected:
  int_type overflow(int_type c) override {
    if (!drain()) return traits_type::eof();
    if (!traits_type::eq_int_type(c, traits_type::eof())) {
      *pptr() = traits_type::to_char_type(c);
      pbump(1);
    }
    return traits_type::not_eof(c);
  }
  int sync() override { return drain() ? 0 : -1; }
  // Large blocks (a replay buffer's arrays) go from the caller's memory to the file directly.
  std::streamsize xsputn(const char* p, std::streamsize n) override {
    if (n < static_cast<std::streamsize>(buf_.size() / 4)) return std::streambuf::xsputn(p, n);
    if (!drain()) return 0;
    // In cache-sized pieces: each is hashed, then written while still in cache.
    for (std::streamsize done = 0; done < n;) {
      const auto k = std::min<std::streamsize>(n - done, static_cast<std::streamsize>(buf_.size()));
      if (!put_direct(p + done, static_cast<std::size_t>(k))) return done;
      done += k;
    }
    return n;
  }

 private:
  bool drain() {
    const bool ok = put_direct(pbase(), static_cast<std::size_t>(pptr() - pbase()));
    setp(buf_.data(), buf_.data() + buf_.size());
    return ok;
  }
  bool put_direct(const char* p, std::size_t n) {
    hash_->update(p, n);
    while (n > 0) {
      if (kill_after_ > 0 && written_ >= kill_after_) ::raise(SIGKILL);
      std::size_t chunk = n;
      if (kill_after_ > written_) chunk = std::min<std::size_t>(n, kill_after_ - written_);
      const ssize_t w = ::write(fd_, p, chunk);
      if (w < 0) {
        if (errno == EINTR) continue;
        errno_ = errno;
        return false;
      }
      p += w;
      n -= static_cast<std::size_t>(w);
      written_ += static_cast<std::uint64_t>(w);
    }
    return true;
  }
  int fd_;
  Hash64* hash_;
  std::uint64_t kill_after_, written_ = 0;
  int errno_ = 0;
  std::vector<char> buf_;
};

void put_section(std::ostream& o, const std::string& s) { put_string(o, s); }

std::uint64_t payload_checksum(std::uint64_t state_hash, std::uint64_t len, const std::string& times) {
  Hash64 h(0x726c6e6176ULL);
  h.update(&state_hash, 8);
  h.update(&len, 8);
  h.update(times.data(), times.size());
  return h.digest();
}

}  // namespace

CheckpointWriteStats write_checkpoint(const std::string& file, const CheckpointSections& s, const agent::Learner& learner,
                                      std::uint64_t kill_after_bytes) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::string tmp = file + ".tmp" + std::to_string(::getpid());
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0)
    throw std::runtime_error(tmp + ": cannot create checkpoint (" + std::strerror(errno) + "); the previous checkpoint is intact");
  auto fail = [&](const std::string& what, int e) {
    ::close(fd);
    ::unlink(tmp.c_str());
    throw std::runtime_error(file + ": " + what + " (" + std::strerror(e) + "); the previous checkpoint is intact");
  };
  std::vector<char> header(kHeader, 0);
  if (::write(fd, header.data(), header.size()) != static_cast<ssize_t>(header.size())) fail("write failed", errno);
  // One pass over the bytes: the state hash covers config, loop and learner (equal for identical
  // runs); the payload checksum covers the state hash, the lengths and `times`.
  Hash64 state;
  {
    HashingFdBuf buf(fd, &state, kill_after_bytes);
    std::ostream out(&buf);
    put_section(out, s.config);
    put_section(out, s.loop);
    out.flush();
    Hash64 skip;  // `times` bypasses the state hash
    HashingFdBuf tbuf(fd, &skip, 0);
    std::ostream tout(&tbuf);
    put_section(tout, s.times);
    tout.flush();
    if (!out || !tout || !buf.flush_all() || !tbuf.flush_all()) fail("write failed", buf.error() ? buf.error() : tbuf.error() ? tbuf.error() : EIO);
    const std::uint64_t done = buf.written() + tbuf.written();
    HashingFdBuf lbuf(fd, &state, kill_after_bytes > done ? kill_after_bytes - done : 0);
    std::ostream lout(&lbuf);
    learner.save_state(lout);
    lout.flush();
    if (!lout || !lbuf.flush_all()) fail("write failed", lbuf.error() ? lbuf.error() : EIO);
    const std::uint64_t len = done + lbuf.written();
    const std::uint64_t sh = state.digest(), ph = payload_checksum(sh, len, s.times);
    put_header(header.data(), len, ph, sh);
  }
  if (::pwrite(fd, header.data(), header.size(), 0) != static_cast<ssize_t>(header.size())) fail("write failed", errno);
  if (::fsync(fd) != 0) fail("fsync failed", errno);
  const off_t size = ::lseek(fd, 0, SEEK_END);
  if (::close(fd) != 0) {
    const int e = errno;
    ::unlink(tmp.c_str());
    throw std::runtime_error(file + ": close failed (" + std::string(std::strerror(e)) + "); the previous checkpoint is intact");
  }
  if (std::rename(tmp.c_str(), file.c_str()) != 0) {
    const int e = errno;
    ::unlink(tmp.c_str());
    throw std::runtime_error(file + ": rename failed (" + std::string(std::strerror(e)) + "); the previous checkpoint is intact");
  }
  const std::filesystem::path p(file);
  const std::string dir = p.has_parent_path() ? p.parent_path().string() : ".";
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
  CheckpointWriteStats st;
  st.bytes = static_cast<std::uint64_t>(size);
  st.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return st;
}

bool is_full_checkpoint(const std::string& file) {
  const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;
  char m[8] = {};
  const bool full = ::read(fd, m, 8) == 8 && std::memcmp(m, kMagic, 8) == 0;
  ::close(fd);
  return full;
}

Checkpoint read_checkpoint(const std::string& file, bool policy_only) {
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) throw InputError(file + ": checkpoint not found");
  Checkpoint c;
  c.data = read_text_file(file, kMaxCheckpointBytes);
  const std::string& d = c.data;
  if (d.size() < 8 || std::memcmp(d.data(), kMagic, 8) != 0)
    throw InputError(file + ": not an rlnav full checkpoint (no RLNAVCK header; a policy-only checkpoint of an older run "
                            "can be evaluated but not resumed)");
  if (d.size() < kHeader) throw InputError(file + ": checkpoint truncated (" + std::to_string(d.size()) + " bytes)");
  std::uint32_t version, endian;
  std::uint64_t len, ph, sh;
  std::memcpy(&version, d.data() + 8, 4);
  std::memcpy(&endian, d.data() + 12, 4);
  std::memcpy(&len, d.data() + 16, 8);
  std::memcpy(&ph, d.data() + 24, 8);
  std::memcpy(&sh, d.data() + 32, 8);
  if (endian != kEndian) throw InputError(file + ": checkpoint written on a machine of other byte order");
  // The learner's state has kept its layout since version 2; only the loop state changed.
  const bool readable = version == kCheckpointVersion || (policy_only && version >= 2 && version < kCheckpointVersion);
  if (!readable)
    throw InputError(file + ": checkpoint format version " + std::to_string(version) + "; this rlnav reads version " +
                     std::to_string(kCheckpointVersion) + " (resume it with the rlnav that wrote it)");
  if (len != d.size() - kHeader)
    throw InputError(file + ": checkpoint truncated or extended: the header says " + std::to_string(len) +
                     " payload bytes, the file has " + std::to_string(d.size() - kHeader));
  std::size_t off = kHeader;
  auto section = [&](std::string& out) {
    std::uint64_t n = 0;
    if (d.size() - off < 8) throw InputError(file + ": checkpoint corrupted (a section header is cut off)");
    std::memcpy(&n, d.data() + off, 8);
    off += 8;
    if (n > d.size() - off) throw InputError(file + ": checkpoint corrupted (a section overruns the file)");
    out.assign(d, off, n);
    off += n;
  };
  section(c.sections.config);
  section(c.sections.loop);
  const std::size_t times_at = off;
  section(c.sections.times);
  c.learner_offset = off;
  Hash64 state;
  state.update(d.data() + kHeader, times_at - kHeader);
  state.update(d.data() + off, d.size() - off);
  if (state.digest() != sh || payload_checksum(sh, len, c.sections.times) != ph)
    throw InputError(file + ": checkpoint corrupted (checksum mismatch)");
  c.state_hash = sh;
  return c;
}

std::string seal_checkpoint(std::string_view payload) {
  // Where `times` lies, as read_checkpoint finds it; a payload whose sections do not parse gets
  // a state hash over all of it (read_checkpoint refuses it before the checksum anyway).
  std::size_t off = 0, times_at = payload.size(), times_end = payload.size();
  std::string times;
  for (int k = 0; k < 3; ++k) {
    std::uint64_t n = 0;
    if (payload.size() - off < 8) break;
    std::memcpy(&n, payload.data() + off, 8);
    if (n > payload.size() - off - 8) break;
    if (k == 2) {
      times_at = off;
      times_end = off + 8 + n;
      times.assign(payload.data() + off + 8, n);
    }
    off += 8 + n;
  }
  Hash64 state;
  state.update(payload.data(), times_at);
  state.update(payload.data() + times_end, payload.size() - times_end);
  const std::uint64_t len = payload.size(), sh = state.digest(), ph = payload_checksum(sh, len, times);
  std::string out(kHeader, '\0');
  put_header(out.data(), len, ph, sh);
  return out + std::string(payload);
}

}  // namespace rlnav::exp
