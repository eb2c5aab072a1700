#pragma once
// Helpers for tests: a fresh temp folder per test and file writing.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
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

inline std::string source_dir() { return RLNAV_SOURCE_DIR; }
inline std::string testdata_dir() { return std::string(RLNAV_SOURCE_DIR) + "/../shared/testdata"; }

}  // namespace rlnav::test
