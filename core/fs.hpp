#pragma once
#include <filesystem>
#include <string>

namespace rlnav {

// Whole file as a string; InputError naming the file when it cannot be read.
std::string read_text_file(const std::filesystem::path& path);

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

 private:
  int fd_ = -1;
};

}  // namespace rlnav
