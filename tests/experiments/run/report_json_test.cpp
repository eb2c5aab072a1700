#include "experiments/run/report_json.hpp"

#include <gtest/gtest.h>

#include "experiments/run/make.hpp"
#include "sim/env/robot_env.hpp"
#include "sim/sim_test_util.hpp"

namespace rlnav::exp {

TEST(ReportJson, TheEvalReportIsTheSummaryWithWhatWasEvaluated) {
  RunConfig cfg;
  cfg.tier = Tier::Physics;
  cfg.worlds = {"a.yaml", "b.yaml"};
  EvalSummary s;
  s.episodes = 10;
  const nlohmann::json j = eval_report("run/checkpoint.bin", cfg, true, 7, s, 1.5);
  EXPECT_EQ(j.at("tier"), "physics");
  EXPECT_EQ(j.at("worlds").size(), 2u);
  EXPECT_EQ(j.at("random_pairs"), true);
  EXPECT_EQ(j.at("seed"), 7);
  EXPECT_EQ(j.at("episodes"), 10);
  EXPECT_EQ(j.at("wall_time_s"), 1.5);
  EXPECT_TRUE(j.at("perturb").empty());  // the nominal robot
  EXPECT_EQ(j.size(), to_json(s).size() + 7);
  // Under a perturbation: each key as given, integers as integers, ranges as [lo, hi].
  apply_perturbation("action_delay_steps=2", "--perturb", cfg.robot.randomize);
  apply_perturbation("mass_scale=[1.2, 1.5]", "--perturb", cfg.robot.randomize);
  apply_perturbation("lidar_models=720x270", "--perturb", cfg.robot.randomize);
  const nlohmann::json p = eval_report("run/checkpoint.bin", cfg, true, 7, s, 1.5).at("perturb");
  EXPECT_EQ(p.dump(), R"({"action_delay_steps":2,"lidar_models":["720x270"],"mass_scale":[1.2,1.5]})");
}

TEST(ReportJson, TheSensorReadingNamesEverySensor) {
  const auto d = test::temp_dir();
  test::write(d / "room.txt", test::room_text(14, 10));
  const std::string w = test::write(d / "room.yaml", "map: room.txt\ncell_size: 0.25\nstart: {cell: [2, 4], yaw: 0}\n"
                                                     "goal: {cell: [11, 5]}\nrobot: " + test::burger_urdf() + "\n");
  RobotEnv env({load_scenario(w)}, RobotEnvConfig{});
  env.reset(0);
  const nlohmann::json j = sensor_reading(env.sensors(), env.sim().pose(), env.perception());
  for (const char* k : {"lidar", "ultrasonic", "imu", "encoders", "pose", "state"}) EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(j.at("lidar").at("ranges").size(), env.sensors().lidar().ranges.size());
  EXPECT_EQ(j.at("state").at("names").size(), j.at("state").at("values").size());
  EXPECT_NEAR(j.at("imu").at("linear_acceleration")[2].get<double>(), 9.81, 0.5);  // at rest: gravity
}

}  // namespace rlnav::exp
