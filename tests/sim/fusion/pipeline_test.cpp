#include "sim/fusion/pipeline.hpp"

#include <gtest/gtest.h>

#include "test_util.hpp"

namespace rlnav {

TEST(Perception, StateOfThePaperWorldAtTheStart) {
  auto w = load_world(test::source_dir() + "/worlds/paper30.yaml");
  PhysicsSim sim(w, std::make_shared<const RobotModel>(load_robot(w->robot)));
  SensorConfig sc;
  sc.noise = false;
  SensorSuite sensors(sim, sc, 1);
  Perception p(sensors, sim);
  ASSERT_EQ(p.state().size(), p.names().size());
  ASSERT_EQ(p.names().size(), 24u + 3 + 3 + 2 + 2);
  // Goal 24 cells (6 m) east, straight ahead.
  const auto idx = [&](const std::string& n) { return std::find(p.names().begin(), p.names().end(), n) - p.names().begin(); };
  EXPECT_NEAR(p.state()[static_cast<std::size_t>(idx("goal_dist"))], 0.6, 1e-9);
  EXPECT_NEAR(p.state()[static_cast<std::size_t>(idx("goal_bearing_cos"))], 1.0, 1e-9);
  for (int k = 0; k < 10; ++k) {
    sim.step(0.2, 0.0, &sensors);
    sensors.sense();
    p.update(0.2, 0.0);
  }
  EXPECT_NEAR(p.state()[static_cast<std::size_t>(idx("v"))], 0.2 / 0.22, 0.02);
  EXPECT_NEAR(p.state()[static_cast<std::size_t>(idx("prev_v"))], 0.2 / 0.22, 1e-12);
  for (double v : p.state()) EXPECT_TRUE(std::isfinite(v) && v >= -1.0 && v <= 1.0);
}

}  // namespace rlnav
