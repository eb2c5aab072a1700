#pragma once
#include <filesystem>
#include <string>

namespace rlnav {

// Whole file as a string; InputError naming the file when it cannot be read.
std::string read_text_file(const std::filesystem::path& path);

// Writes through a temp file in the same folder, fsync, rename: readers see the old or the new
// content, never a torn file (checkpoints, summaries).
void write_file_atomic(const std::filesystem::path& path, const std::string& content);

}  // namespace rlnav
