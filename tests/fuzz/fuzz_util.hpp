#pragma once
// Shared by the libFuzzer targets (tests/fuzz/README.md): a private scratch folder per process,
// file helpers, and the rule every target checks: bad input may only end in InputError or
// NoAnswer (exit 2 or 3 of the CLI); any other exception, crash, leak or hang is a finding.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/error.hpp"

namespace rlnav::fuzz {

inline const std::filesystem::path& scratch() {
  static const std::filesystem::path dir = [] {
    std::string t = (std::filesystem::temp_directory_path() / "rlnav_fuzz.XXXXXX").string();
    if (!::mkdtemp(t.data())) std::abort();
    return std::filesystem::path(t);
  }();
  return dir;
}

inline std::string write(const std::string& name, const std::string& bytes) {
  const auto p = scratch() / name;
  std::ofstream(p, std::ios::binary | std::ios::trunc) << bytes;
  return p.string();
}

inline std::string source_dir() { return RLNAV_SOURCE_DIR; }

// Runs f; InputError and NoAnswer are the expected answers to bad input.
template <class F>
void expect_clean(F&& f) {
  try {
    f();
  } catch (const InputError&) {
  } catch (const NoAnswer&) {
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz finding: an exception other than InputError: %s\n", e.what());
    std::abort();
  }
}

// "a%%b" -> ("a", "b"): targets that need two files take them from one input.
inline std::pair<std::string, std::string> split(const std::string& s, const std::string& sep = "\n%%\n") {
  const auto k = s.find(sep);
  if (k == std::string::npos) return {s, ""};
  return {s.substr(0, k), s.substr(k + sep.size())};
}

}  // namespace rlnav::fuzz
