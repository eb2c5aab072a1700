#pragma once
// Helpers for tests: a fresh temp folder per test and file writing.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

namespace rlnav::test {

inline std::filesystem::path temp_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  auto d = std::filesystem::temp_directory_path() / "rlnav_tests" /
           (std::string(info->test_suite_name()) + "." + info->name() + "." + std::to_string(::getpid()));
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

// The working directory (the "project" of portable paths) at a folder while in scope.
struct InFolder {
  std::filesystem::path was = std::filesystem::current_path();
  explicit InFolder(const std::filesystem::path& dir) { std::filesystem::current_path(dir); }
  ~InFolder() { std::filesystem::current_path(was); }
  InFolder(const InFolder&) = delete;
  InFolder& operator=(const InFolder&) = delete;
};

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

// CSV text without its timing columns (wall_time_s, cpu_time_s, found by the header's names).
inline std::string untimed_text(const std::string& csv) {
  std::istringstream in(csv);
  std::string line, out;
  std::vector<bool> keep;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    for (std::size_t a = 0;;) {
      const std::size_t b = line.find(',', a);
      f.push_back(line.substr(a, b == std::string::npos ? std::string::npos : b - a));
      if (b == std::string::npos) break;
      a = b + 1;
    }
    if (keep.empty())
      for (const auto& h : f) keep.push_back(h != "wall_time_s" && h != "cpu_time_s");
    bool first = true;
    for (std::size_t i = 0; i < f.size(); ++i)
      if (i >= keep.size() || keep[i]) {
        out += (first ? "" : ",") + f[i];
        first = false;
      }
    out += "\n";
  }
  return out;
}

// The same for a CSV file.
inline std::string untimed(const std::filesystem::path& file) { return untimed_text(read(file)); }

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
// Whether a python3 with matplotlib is there: the reports' plots need it.
inline bool have_matplotlib() {
  return std::system("/usr/bin/python3 -c 'import matplotlib' > /dev/null 2>&1") == 0 ||
         std::system("python3 -c 'import matplotlib' > /dev/null 2>&1") == 0;
}

// The npm readers of tools/node (docs/testing.md#readers): "" when installed; else why not, and
// whether that is a reason to skip (tools/install-deps.sh found the registry unreachable) or a failure.
struct NodeReaders {
  std::filesystem::path dir;
  std::string missing;
  bool skip = false;
};
inline NodeReaders node_readers(const std::string& package) {
  NodeReaders r;
  r.dir = std::filesystem::path(RLNAV_SOURCE_DIR) / "tools" / "node";
  if (std::filesystem::exists(r.dir / "node_modules" / package)) return r;
  const auto marker = r.dir / ".registry-unreachable";
  r.skip = std::filesystem::exists(marker);
  r.missing = package + " is not installed in " + (r.dir / "node_modules").string() + ": " +
              (r.skip ? read(marker) : std::string("run tools/install-deps.sh"));
  return r;
}

}  // namespace rlnav::test
