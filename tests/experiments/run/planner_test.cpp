#include "experiments/run/planner.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/error.hpp"
#include "core/fs.hpp"
#include "test_util.hpp"

namespace rlnav::exp {
namespace {

namespace fs = std::filesystem;

// paper30 without its moving obstacle.
std::string static_paper30(const fs::path& d) {
  const std::string src = test::source_dir() + "/worlds";
  return test::write(d / "still.yaml", "map: " + src + "/paper30.txt\ncell_size: 0.25\nstart: {cell: [2, 2]}\ngoal: {cell: [26, 2]}\n"
                                       "goal_radius: 0.2\ntime_limit_s: 150\nrobot: " + test::source_dir() +
                                       "/robots/turtlebot3_burger/turtlebot3_burger.urdf\n");
}

// Both planners, on the EKF pose and (DWA) the lidar, reach paper30's goal around the barrier.
TEST(Planner, BothReachPaper30sGoalWithoutTheObstacle) {
  const auto d = test::temp_dir();
  const std::string w = static_paper30(d);
  for (const std::string& name : planner_names()) {
    const CheckpointEval e = evaluate_planner(name, "", {w}, 3, 0, false);
    EXPECT_EQ(e.pooled.successes, 3) << name << ": wall " << e.pooled.wall << ", time limit " << e.pooled.time_limit;
    EXPECT_GT(e.pooled.spl, 0.8) << name;
    EXPECT_NE(e.policy.find(name), std::string::npos);
    EXPECT_FALSE(e.cfg.robot.filter);  // a planner brings its own checks
  }
}

// The lidar's returns land where the geometry says: facing paper30's left border (its inner face
// at x = 0.25 m) from x = 1 m, the return straight ahead is 0.75 m in front of the robot.
TEST(Planner, ScanPointsAreTheWallsInTheRobotFrame) {
  const auto d = test::temp_dir();
  RunConfig cfg = load_run_config(test::source_dir() + "/experiments/paper/physics_improved_ddpg.yaml", {"world=" + static_paper30(d)});
  auto env = make_env(cfg);
  auto& robot = dynamic_cast<RobotEnv&>(env->inner());
  robot.reset(0);
  robot.place({1.0, 1.5, std::numbers::pi});
  std::vector<Eigen::Vector2d> pts;
  scan_points(robot, pts);
  ASSERT_GT(pts.size(), 300u);
  // Behind it, the barrier's face at x = 3.25 m: 2.25 m back.
  int ahead = 0, behind = 0;
  for (const auto& p : pts)
    if (std::abs(p.y()) < 0.01) {
      EXPECT_NEAR(p.x(), p.x() > 0 ? 0.75 : -2.25, 0.04) << p.transpose();  // noise 0.01 m, beams 1 degree apart
      ++(p.x() > 0 ? ahead : behind);
    }
  EXPECT_GE(ahead, 1);
  EXPECT_GE(behind, 1);
}

TEST(Planner, UnknownNamesAndGridConfigsAreRefused) {
  EXPECT_THROW(evaluate_planner("dwb", "", {}, 1, 0, false), InputError);
  try {
    evaluate_planner("pure_pursuitt", "", {}, 1, 0, false);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("did you mean 'pure_pursuit'?"), std::string::npos) << e.what();
  }
  try {
    evaluate_planner("dwa", test::source_dir() + "/experiments/paper/grid_q_learning.yaml", {}, 1, 0, false);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("the planners drive the physics tier"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace rlnav::exp
