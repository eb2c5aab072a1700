#include "core/fs.hpp"

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "test_util.hpp"

namespace rlnav {

TEST(Fs, AtomicWriteReplacesWholeFileAndLeavesNoTemp) {
  const auto d = test::temp_dir();
  const auto p = d / "summary.json";
  write_file_atomic(p, "first");
  write_file_atomic(p, "second, longer");
  EXPECT_EQ(read_text_file(p), "second, longer");
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(d)) {
    (void)e;
    ++files;
  }
  EXPECT_EQ(files, 1);
}

TEST(Fs, MissingFileIsInputErrorNamingIt) {
  try {
    read_text_file("/nonexistent/rlnav/file.txt");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/rlnav/file.txt"), std::string::npos);
  }
}

TEST(Fs, DirectoryIsNotAFile) { EXPECT_THROW(read_text_file(test::temp_dir()), InputError); }

}  // namespace rlnav
