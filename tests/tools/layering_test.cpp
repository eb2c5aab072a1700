// The tree's layering (docs/architecture.md): every #include points down the order
// core -> agent, sim -> experiments/run -> study, media, export; study, media -> paper -> tools. In particular the run
// library includes no study, suite, media or rendering header, so `rlnav run` builds without GL.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <string>

namespace fs = std::filesystem;

namespace {

const fs::path kSrc = RLNAV_SOURCE_DIR;

// The layer of a path inside the tree ("sim/render/video.hpp" -> "sim/render").
std::string layer_of(const std::string& rel) {
  for (const char* l : {"experiments/run", "experiments/study", "experiments/media", "experiments/paper", "experiments/export", "sim/render"})
    if (rel.rfind(std::string(l) + "/", 0) == 0) return l;
  for (const char* l : {"core", "agent", "sim", "tools"})
    if (rel.rfind(std::string(l) + "/", 0) == 0) return l;
  return "";
}

// What each layer may include, itself included.
const std::map<std::string, std::set<std::string>>& allowed() {
  static const std::map<std::string, std::set<std::string>> a = {
      {"core", {"core"}},
      {"agent", {"core", "agent"}},
      {"sim", {"core", "sim"}},
      {"sim/render", {"core", "sim", "sim/render"}},
      {"experiments/run", {"core", "agent", "sim", "experiments/run"}},
      {"experiments/study", {"core", "agent", "sim", "experiments/run", "experiments/study"}},
      {"experiments/export", {"core", "agent", "sim", "experiments/run", "experiments/export"}},
      {"experiments/media", {"core", "agent", "sim", "sim/render", "experiments/run", "experiments/media"}},
      {"experiments/paper",
       {"core", "agent", "sim", "sim/render", "experiments/run", "experiments/study", "experiments/media", "experiments/paper"}},
  };
  return a;
}

struct Include {
  std::string file, target;
  int line;
};

std::vector<Include> includes_of(const std::string& dir) {
  std::vector<Include> out;
  static const std::regex inc(R"re(^\s*#\s*include\s*"([^"]+)")re");
  for (const auto& e : fs::recursive_directory_iterator(kSrc / dir)) {
    const auto ext = e.path().extension();
    if (ext != ".hpp" && ext != ".cpp") continue;
    std::ifstream in(e.path());
    std::string l;
    for (int n = 1; std::getline(in, l); ++n) {
      std::smatch m;
      if (std::regex_search(l, m, inc)) out.push_back({fs::relative(e.path(), kSrc).string(), m[1], n});
    }
  }
  return out;
}

}  // namespace

TEST(Layering, EveryIncludePointsDownTheOrder) {
  int checked = 0;
  for (const char* top : {"core", "agent", "sim", "experiments"})
    for (const Include& i : includes_of(top)) {
      const std::string from = layer_of(i.file), to = layer_of(i.target);
      ASSERT_FALSE(from.empty()) << i.file;
      if (i.target == "rlnav_git_revision.hpp") {  // generated for the run library
        EXPECT_EQ(from, "experiments/run") << i.file << ":" << i.line;
        continue;
      }
      ASSERT_FALSE(to.empty()) << i.file << ":" << i.line << ": includes \"" << i.target << "\", outside the tree's layers";
      EXPECT_TRUE(allowed().at(from).count(to)) << i.file << ":" << i.line << ": " << from << " includes " << i.target
                                                << " (" << to << "), which is not below it";
      ++checked;
    }
  EXPECT_GT(checked, 200);  // the walk found the tree
}

TEST(Layering, TheRunLibraryHasNoGlStudySuiteOrMedia) {
  int checked = 0;
  for (const Include& i : includes_of("experiments/run")) {
    ++checked;
    for (const char* banned : {"experiments/study/", "experiments/paper/", "experiments/media/", "sim/render/"})
      EXPECT_NE(i.target.rfind(banned, 0), 0u) << i.file << ":" << i.line << ": the run library includes " << i.target;
  }
  EXPECT_GT(checked, 20);
}

// Shipped files are found beside the executable (core/fs.hpp, data_file), never through a path to
// the source tree compiled into the libraries or the CLI (tests and benchmarks may name it).
TEST(Layering, NoLibraryOrTheCliNamesTheSourceTree) {
  int files = 0;
  for (const char* top : {"core", "agent", "sim", "experiments", "tools/rlnav", "tools/python"})
    for (const auto& e : fs::recursive_directory_iterator(kSrc / top)) {
      const auto ext = e.path().extension();
      if (ext != ".hpp" && ext != ".cpp" && ext != ".txt") continue;
      ++files;
      std::ifstream in(e.path());
      std::string l;
      for (int n = 1; std::getline(in, l); ++n)
        EXPECT_EQ(l.find("RLNAV_SOURCE_DIR"), std::string::npos) << fs::relative(e.path(), kSrc).string() << ":" << n;
    }
  EXPECT_GT(files, 100);
}

TEST(Layering, TheCheckSeesAViolation) {
  // The rule itself, on made-up paths: a run file that includes the study is refused.
  EXPECT_FALSE(allowed().at("experiments/run").count(layer_of("experiments/study/sweep.hpp")));
  EXPECT_FALSE(allowed().at("experiments/run").count(layer_of("sim/render/renderer.hpp")));
  EXPECT_FALSE(allowed().at("agent").count(layer_of("sim/env/env.hpp")));
  EXPECT_TRUE(allowed().at("experiments/paper").count(layer_of("experiments/media/film.hpp")));
}
