#include "core/fs.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <sys/stat.h>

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

// Only regular files are read: a directory, a device (or a symlink to one) and a FIFO are refused
// at once, without reading /dev/zero until memory runs out or blocking on the FIFO; so is a file
// over the size limit.
TEST(Fs, RefusesWhatIsNotARegularFileAndFilesOverTheLimit) {
  const auto d = test::temp_dir();
  auto message = [](const std::filesystem::path& p, std::uint64_t max = kMaxInputBytes) {
    try {
      read_text_file(p, max);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message(d).find("is a directory"), std::string::npos);
  EXPECT_NE(message("/dev/zero").find("character device"), std::string::npos);
  std::filesystem::create_symlink("/dev/zero", d / "world.yaml");
  EXPECT_NE(message(d / "world.yaml").find("character device"), std::string::npos);
  ASSERT_EQ(::mkfifo((d / "fifo").c_str(), 0644), 0);
  EXPECT_NE(message(d / "fifo").find("a FIFO"), std::string::npos);
  EXPECT_NE(message(d / "missing").find("file not found"), std::string::npos);
  const auto big = test::write(d / "big.txt", std::string(3u << 20, 'x'));
  EXPECT_NE(message(big, 1u << 20).find("more than the 1 MiB limit"), std::string::npos);
  EXPECT_EQ(read_text_file(big).size(), 3u << 20);
  EXPECT_THROW(require_regular_file("/dev/null"), InputError);
  EXPECT_NO_THROW(require_regular_file(big));
}

// Found by fuzz_config (tests/fuzz/regressions/config_long_world_path): a name over NAME_MAX made
// std::filesystem::exists throw filesystem_error (exit 1). Queries on user paths name the path.
TEST(Fs, QueriesOnUserPathsNameThePathTheSystemCannotLookUp) {
  const auto d = test::temp_dir();
  EXPECT_TRUE(input_exists(d));
  EXPECT_TRUE(input_is_directory(d));
  EXPECT_FALSE(input_exists(d / "missing"));
  EXPECT_FALSE(input_is_directory(d / "missing" / "deeper"));
  const std::string long_name = (d / std::string(300, 'w')).string() + ".yaml";
  try {
    (void)input_exists(long_name);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("w.yaml: File name too long"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)input_is_directory(long_name), InputError);
}

TEST(Fs, PortablePathsAreRelativeInsideTheProjectAndAbsoluteOutside) {
  namespace fs = std::filesystem;
  const auto d = test::temp_dir();
  fs::create_directories(d / "proj" / "worlds");
  fs::create_directories(d / "proj" / "runs" / "r1" / "recordings");
  fs::create_directories(d / "elsewhere");
  test::write(d / "proj" / "worlds" / "w.yaml", "x");
  {
    const test::InFolder in_project(d / "proj");
    EXPECT_EQ(portable_path(d / "proj" / "worlds" / "w.yaml", d / "proj" / "runs" / "r1"), "../../worlds/w.yaml");
    EXPECT_EQ(portable_path("worlds/w.yaml", "runs/r1/recordings"), "../../../worlds/w.yaml");
    // Inside the folder itself, wherever the project is.
    EXPECT_EQ(portable_path(d / "elsewhere" / "m.yaml", d / "elsewhere"), "m.yaml");
    // Outside the project: a relative path through it would break when either moves.
    EXPECT_EQ(portable_path(d / "elsewhere" / "m.yaml", d / "proj" / "runs" / "r1"), (d / "elsewhere" / "m.yaml").string());
    EXPECT_EQ(portable_path(d / "proj" / "worlds" / "w.yaml", d / "elsewhere"), (d / "proj" / "worlds" / "w.yaml").string());
    // A sibling whose name starts like the folder's is not inside it.
    EXPECT_EQ(portable_path(d / "proj2" / "w.yaml", d / "proj").substr(0, 1), "/");
  }
}

TEST(Fs, PortablePathsResolveAgainstTheirFolderAndFallBackToTheAbsolutePath) {
  namespace fs = std::filesystem;
  const auto d = test::temp_dir();
  fs::create_directories(d / "a" / "runs" / "r");
  fs::create_directories(d / "b" / "runs" / "r");
  test::write(d / "a" / "w.yaml", "x");
  const std::string old_abs = (d / "a" / "w.yaml").string();
  // Found beside the folder: the project moved with it.
  test::write(d / "b" / "w.yaml", "y");
  EXPECT_EQ(resolve_portable("../../w.yaml", d / "b" / "runs" / "r", old_abs), (d / "b" / "w.yaml").string());
  // Not there: the absolute path it was written with.
  fs::remove(d / "b" / "w.yaml");
  EXPECT_EQ(resolve_portable("../../w.yaml", d / "b" / "runs" / "r", old_abs), old_abs);
  // Neither: the relative one, for the caller's "not found".
  fs::remove(d / "a" / "w.yaml");
  EXPECT_EQ(resolve_portable("../../w.yaml", d / "b" / "runs" / "r", old_abs), (d / "b" / "w.yaml").string());
  EXPECT_EQ(resolve_portable("/x/./y.yaml", d, ""), "/x/y.yaml");
  // A stored absolute path that is gone gets the fallback too (it was returned as it was).
  test::write(d / "a" / "w.yaml", "y");
  EXPECT_EQ(resolve_portable((d / "gone" / "w.yaml").string(), d, old_abs), old_abs);
  EXPECT_EQ(resolve_portable(old_abs, d, (d / "other.yaml").string()), old_abs);
}

// Shipped files are found beside the running executable (an installed rlnav and the build tree
// alike), or under $RLNAV_DATA_DIR when set.
TEST(Fs, DataFilesAreFoundBesideTheExecutable) {
  const char* was = std::getenv("RLNAV_DATA_DIR");
  const std::string saved = was ? was : "";
  ::unsetenv("RLNAV_DATA_DIR");
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe");
  EXPECT_EQ(data_file("tools/plot_sweep.py"), (exe.parent_path().parent_path() / "share/rlnav/tools/plot_sweep.py").string());
  // In the build tree share/rlnav links the source tree's files.
  EXPECT_TRUE(std::filesystem::exists(data_file("experiments/sweeps/paper_grid.yaml")));
  ::setenv("RLNAV_DATA_DIR", "/opt/x", 1);
  EXPECT_EQ(data_file("tools/a.py"), "/opt/x/tools/a.py");
  if (was) ::setenv("RLNAV_DATA_DIR", saved.c_str(), 1);
  else ::unsetenv("RLNAV_DATA_DIR");
}

// A lock file that is a symlink is never written through (its target outside the folder kept
// as it was), nor one that is not a regular file; a removed lock leaves no file.
TEST(Fs, LocksRefuseSymlinksAndOtherFilesAndAreRemoved) {
  const auto d = test::temp_dir();
  const std::string target = test::write(d / "outside.txt", "precious");
  std::filesystem::create_directories(d / "run");
  std::filesystem::create_symlink(target, d / "run" / ".rlnav.lock");
  try {
    DirLock l((d / "run").string(), ".rlnav.lock", "run folder");
    ADD_FAILURE() << "a symlink lock was taken";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("symbolic link"), std::string::npos) << e.what();
  }
  EXPECT_EQ(test::read(target), "precious");
  std::filesystem::remove(d / "run" / ".rlnav.lock");
  std::filesystem::create_directories(d / "run" / ".rlnav.lock");  // a folder in its place
  EXPECT_THROW(DirLock((d / "run").string(), ".rlnav.lock", "run folder"), InputError);
  std::filesystem::remove(d / "run" / ".rlnav.lock");
  DirLock l((d / "run").string(), ".rlnav.lock", "run folder");
  EXPECT_TRUE(std::filesystem::exists(d / "run" / ".rlnav.lock"));
  l.remove();
  EXPECT_FALSE(std::filesystem::exists(d / "run" / ".rlnav.lock"));
  l.remove();  // twice is fine
}

}  // namespace rlnav
