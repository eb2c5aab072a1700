// Every docs page and anchor the code names exists (docs/testing.md#docs): code points at
// docs/PAGE.md#anchor, and a heading renamed or a page removed fails here.
#include <gtest/gtest.h>

#include <cctype>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>

namespace fs = std::filesystem;

namespace {

const fs::path kSrc = RLNAV_SOURCE_DIR;

// A heading's anchor as GitHub makes it: lower case, spaces to '-', punctuation but '-' and '_' dropped.
std::string slug(const std::string& heading) {
  std::string s;
  for (unsigned char c : heading) {
    if (std::isalnum(c) || c == '-' || c == '_') s += static_cast<char>(std::tolower(c));
    else if (c == ' ') s += '-';
  }
  return s;
}

std::set<std::string> anchors_of(const fs::path& page) {
  std::set<std::string> a;
  std::ifstream in(page);
  std::string l;
  bool fence = false;
  while (std::getline(in, l)) {
    if (l.rfind("```", 0) == 0) fence = !fence;
    if (fence || l.empty() || l[0] != '#') continue;
    const auto p = l.find_first_not_of('#');
    if (p == std::string::npos || l[p] != ' ') continue;
    a.insert(slug(l.substr(p + 1)));
  }
  return a;
}

}  // namespace

TEST(Docs, SlugsAreGitHubs) {
  EXPECT_EQ(slug("Checkpoints and resume"), "checkpoints-and-resume");
  EXPECT_EQ(slug("The physics tier: sensors (lidar, IMU)"), "the-physics-tier-sensors-lidar-imu");
  EXPECT_EQ(slug("run_dir and `RunDir`"), "run_dir-and-rundir");
}

TEST(Docs, EveryPageAndAnchorNamedInTheCodeExists) {
  static const std::regex ref(R"(docs/([a-z0-9_/-]+\.md)(#([a-z0-9_-]+))?)");
  std::map<std::string, std::set<std::string>> pages;
  int refs = 0;
  for (const char* top : {"core", "agent", "sim", "experiments", "tools", "tests"})
    for (const auto& e : fs::recursive_directory_iterator(kSrc / top)) {
      const auto ext = e.path().extension();
      if (ext != ".hpp" && ext != ".cpp" && ext != ".py" && ext != ".sh" && ext != ".yaml" && ext != ".txt") continue;
      std::ifstream in(e.path());
      std::string l;
      for (int n = 1; std::getline(in, l); ++n)
        for (std::sregex_iterator it(l.begin(), l.end(), ref), end; it != end; ++it) {
          const std::string page = (*it)[1], anchor = (*it)[3];
          const fs::path file = kSrc / "docs" / page;
          const std::string where = fs::relative(e.path(), kSrc).string() + ":" + std::to_string(n);
          ++refs;
          if (!fs::exists(file)) {
            ADD_FAILURE() << where << ": docs/" << page << " does not exist";
            continue;
          }
          if (!pages.count(page)) pages[page] = anchors_of(file);
          if (!anchor.empty()) {
            EXPECT_TRUE(pages[page].count(anchor)) << where << ": docs/" << page << " has no heading #" << anchor;
          }
        }
    }
  EXPECT_GT(refs, 30);  // the code does point at the docs
}

TEST(Docs, NoCodePointsAtReadmeSections) {
  // The README is an overview; the reference is in docs/ (a quoted README section goes stale).
  static const std::regex old(R"(README, ")");
  for (const char* top : {"core", "agent", "sim", "experiments", "tools"})
    for (const auto& e : fs::recursive_directory_iterator(kSrc / top)) {
      const auto ext = e.path().extension();
      if (ext != ".hpp" && ext != ".cpp" && ext != ".py" && ext != ".sh") continue;
      std::ifstream in(e.path());
      std::string l;
      for (int n = 1; std::getline(in, l); ++n)
        EXPECT_FALSE(std::regex_search(l, old)) << fs::relative(e.path(), kSrc).string() << ":" << n << ": " << l;
    }
}
