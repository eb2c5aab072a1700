#pragma once
// Helpers for tests: a fresh temp folder per test and file writing.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace rlnav::test {

inline std::filesystem::path temp_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  auto d = std::filesystem::temp_directory_path() / "rlnav_tests" /
           (std::string(info->test_suite_name()) + "." + info->name() + "." + std::to_string(::getpid()));
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

inline std::string write(const std::filesystem::path& p, const std::string& text) {
  std::filesystem::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << text;
  return p.string();
}

inline std::string read(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// What a shell command prints on stdout.
inline std::string capture(const std::string& cmd) {
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf;
  while (std::size_t n = fread(buf.data(), 1, buf.size(), p)) out.append(buf.data(), n);
  pclose(p);
  return out;
}

// "codec,width,height,pix_fmt,frames\n" of a video's first stream, frames counted by decoding.
inline std::string probe_video(const std::string& file) {
  return capture("ffprobe -v error -count_frames -select_streams v:0 -show_entries "
                 "stream=codec_name,width,height,pix_fmt,nb_read_frames -of csv=p=0 '" + file + "'");
}

// A file's lines without their last two comma-separated fields (episodes.csv's timing columns).
inline std::string untimed(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::string line, out;
  while (std::getline(in, line)) {
    for (int k = 0; k < 2; ++k) line = line.substr(0, line.rfind(','));
    out += line + "\n";
  }
  return out;
}

inline std::string source_dir() { return RLNAV_SOURCE_DIR; }

// Under AddressSanitizer everything runs about ten times slower: tests that train several
// whole runs in child processes run in the Release pass only.
inline bool under_sanitizer() {
#if defined(__SANITIZE_ADDRESS__)  // gcc
  return true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)  // clang
  return true;
#else
  return false;
#endif
#else
  return false;
#endif
}
inline std::string testdata_dir() { return std::string(RLNAV_SOURCE_DIR) + "/../shared/testdata"; }

}  // namespace rlnav::test
