#pragma once
#include <cstdint>
#include <filesystem>
#include <string>

namespace rlnav {

// The largest input file read whole (maps, worlds, configs, URDFs, recordings, meshes;
// docs/formats.md#limits). Checkpoints, which rlnav writes itself, may be larger (kMaxCheckpointBytes).
inline constexpr std::uint64_t kMaxInputBytes = 256ull << 20;
inline constexpr std::uint64_t kMaxCheckpointBytes = 64ull << 30;

// Whole file as a string; InputError naming the file when it cannot be read, is not a regular
// file (a directory, a device such as /dev/zero, a FIFO: refused without reading or blocking), or
// is larger than max_bytes.
std::string read_text_file(const std::filesystem::path& path, std::uint64_t max_bytes = kMaxInputBytes);
// The same checks without reading, for files a library opens itself (meshes through assimp).
void require_regular_file(const std::filesystem::path& path, std::uint64_t max_bytes = kMaxInputBytes);

// Whether a path a user gave exists (as anything); InputError naming it when the system cannot
// tell (a name over NAME_MAX, a folder without search permission), never filesystem_error.
bool input_exists(const std::filesystem::path& path);
// The same for a folder.
bool input_is_directory(const std::filesystem::path& path);

// Paths stored in files rlnav writes (run configs, recordings) so a folder copied elsewhere with
// the project still finds its inputs. portable_path: target (absolute) relative to folder `base`
// when the target lies inside base, or when both lie inside the project (the working directory);
// otherwise target unchanged. resolve_portable: a stored path read back, relative ones against
// base; when that is not there and `fallback` (the absolute path stored beside it) is, fallback.
std::string portable_path(const std::filesystem::path& target, const std::filesystem::path& base);
std::string resolve_portable(const std::string& stored, const std::filesystem::path& base, const std::string& fallback);

// A file shipped with rlnav (plot scripts, sweeps, configs, worlds): $RLNAV_DATA_DIR/REL when
// that variable is set, else <the running executable's folder>/../share/rlnav/REL, where
// `cmake --install` puts them and the build tree links the source tree's (docs/cli.md#data).
// The path returned may not exist; callers say what is missing.
std::string data_file(const std::string& rel);

// Writes through a temp file in the same folder, fsync, rename: readers see the old or the new
// content, never a torn file (checkpoints, summaries).
void write_file_atomic(const std::filesystem::path& path, const std::string& content);

// One writer per folder: an exclusive advisory lock (flock) on DIR/NAME, which holds the pid.
// The kernel releases it when the holder dies, so a killed process's lock file never blocks the
// next one. InputError naming the holder's pid when another process has it.
class DirLock {
 public:
  DirLock(const std::string& dir, const std::string& name, const std::string& what);
  ~DirLock();
  DirLock(const DirLock&) = delete;
  DirLock& operator=(const DirLock&) = delete;
  // Deletes the lock file and releases the lock (a finished folder keeps no lock file).
  void remove();

 private:
  int fd_ = -1;
  std::string file_;
};

}  // namespace rlnav
