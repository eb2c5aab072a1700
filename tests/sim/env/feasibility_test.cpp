#include "sim/env/feasibility.hpp"

#include <gtest/gtest.h>

#include "sim/robot/footprint.hpp"
#include "sim/sim_test_util.hpp"

namespace rlnav {
namespace {

// 60 x 20 cells of 0.1 m with a wall across x = 30 and a door of `door` cells in it.
std::string walled(int door, const std::string& extra) {
  std::string t = test::room_text(60, 20);
  std::vector<std::string> rows;
  for (std::size_t a = 0, b; (b = t.find('\n', a)) != std::string::npos; a = b + 1) rows.push_back(t.substr(a, b - a));
  for (int y = 1; y < 19; ++y)
    if (y < 10 - door / 2 || y >= 10 - door / 2 + door) rows[static_cast<std::size_t>(y)][30] = '#';
  std::string m;
  for (const auto& r : rows) m += r + "\n";
  const auto d = test::temp_dir();
  test::write(d / "m.txt", m);
  return test::write(d / "w.yaml", "map: m.txt\ncell_size: 0.1\nstart: {cell: [5, 10]}\ngoal: {cell: [55, 10]}\nrobot: " +
                                       test::burger_urdf() + "\n" + extra);
}

Feasibility of(const std::string& world) {
  const auto w = load_world(world);
  return physics_feasibility(*w, load_robot(w->robot), DiffDriveLimits{});
}

}  // namespace

TEST(Feasibility, ADoorNarrowerThanTheBodyCanNeverBePassed) {
  const auto burger = load_robot(test::burger_urdf());
  double x0, x1, y0, y1;
  footprint_box(burger, x0, x1, y0, y1);
  const double width = y1 - y0;
  ASSERT_GT(width, 0.1);
  ASSERT_LT(width, 0.3);
  // A 0.1 m door: refused, naming the body's width.
  const Feasibility narrow = of(walled(1, "time_limit_s: 100\n"));
  EXPECT_FALSE(narrow.body_passes);
  ASSERT_EQ(narrow.impossible.size(), 1u);
  EXPECT_NE(narrow.impossible[0].find("cannot pass"), std::string::npos) << narrow.impossible[0];
  // A door 0.1 m wider than the body passes; the route is about the straight line.
  const Feasibility wide = of(walled(static_cast<int>(std::ceil(width / 0.1)) + 1, "time_limit_s: 100\n"));
  EXPECT_TRUE(wide.body_passes) << wide.impossible.front();
  EXPECT_TRUE(wide.impossible.empty());
  EXPECT_NEAR(wide.route_m, 5.0, 0.3);
  // The footprint circle is wider than the body: a door between the two passes with a warning.
  EXPECT_GT(narrow.radius_m, narrow.half_width_m);
}

TEST(Feasibility, ARouteLongerThanTheTimeLimitAllowsIsImpossibleAndATightOneWarned) {
  // 5 m at the Burger's top speed (0.211 m/s: its servos cut the 0.22 box) is about 24 s.
  const Feasibility ok = of(walled(6, "time_limit_s: 100\n"));
  EXPECT_NEAR(ok.top_speed, 61.0 * 2 * 3.14159265358979323846 / 60 * 0.033, 1e-3);
  EXPECT_NEAR(ok.time_needed_s, ok.route_m / ok.top_speed, 1e-9);
  EXPECT_TRUE(ok.impossible.empty());
  EXPECT_TRUE(ok.warnings.empty());
  const Feasibility tight = of(walled(6, "time_limit_s: 30\n"));
  EXPECT_TRUE(tight.impossible.empty());
  ASSERT_EQ(tight.warnings.size(), 1u);
  EXPECT_NE(tight.warnings[0].find("of the time limit of 30.0 s"), std::string::npos) << tight.warnings[0];
  const Feasibility short_limit = of(walled(6, "time_limit_s: 10\n"));
  ASSERT_EQ(short_limit.impossible.size(), 1u);
  EXPECT_NE(short_limit.impossible[0].find("more than the time limit of 10.0 s (set time_limit_s)"), std::string::npos)
      << short_limit.impossible[0];
  // Without time_limit_s the limit is max_steps x control_dt (400 x 0.1 s).
  EXPECT_DOUBLE_EQ(of(walled(6, "")).time_limit_s, 40.0);
}

}  // namespace rlnav
