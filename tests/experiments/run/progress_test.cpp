#include "experiments/run/progress.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <string>

namespace rlnav::exp {

static std::string run(int total, bool quiet, int every, int first) {
  ::testing::internal::CaptureStderr();
  {
    Progress p("cfg", total, quiet, every, first);
    for (int done = first + 1; done <= total; ++done) p.update(done, {0.5, 20, 0, 0});
    p.finish(total, {1.0, 20, 40, 0.95});
  }
  return ::testing::internal::GetCapturedStderr();
}

static long lines(const std::string& s) { return std::count(s.begin(), s.end(), '\n'); }

// Not a terminal (as under CTest): a plain line every 10% (or every N episodes) and a final one.
TEST(Progress, PlainLinesEveryTenthAndAtTheEnd) {
  if (::isatty(2)) GTEST_SKIP() << "stderr is a terminal here: the refreshing line is not line-counted";
  const std::string s = run(100, false, 0, 0);
  EXPECT_EQ(lines(s), 10);  // episodes 10, 20, ..., 90 and the final line
  EXPECT_NE(s.find("cfg: episode 50/100"), std::string::npos) << s;
  EXPECT_NE(s.find("episode 100/100"), std::string::npos);
  // What the number averages, and the policy keep_best keeps (the progress line said "(last 20)").
  EXPECT_NE(s.find("greedy success 1.00 (last 20 evaluations, one episode each)  kept: episode 40, test 0.95\n"), std::string::npos) << s;
  EXPECT_NE(s.find("greedy success 0.50 (last 20 evaluations, one episode each)\n"), std::string::npos) << s;
  EXPECT_EQ(lines(run(100, false, 25, 0)), 4);  // 25, 50, 75, the end
  // A resumed run counts from where it was: lines after episode 40 only.
  const std::string r = run(100, false, 0, 40);
  EXPECT_EQ(lines(r), 6);  // 50, 60, 70, 80, 90, the end
  EXPECT_EQ(r.find("episode 40/100"), std::string::npos);
  EXPECT_EQ(run(100, true, 0, 0), "");  // --quiet
  EXPECT_EQ(lines(run(5, false, 0, 0)), 5);  // small budgets: every episode (4 lines) and the end
}

}  // namespace rlnav::exp
