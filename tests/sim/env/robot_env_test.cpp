#include "sim/env/robot_env.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>

#include "sim/env/randomize.hpp"
#include "sim/gen/mix.hpp"
#include "sim/sim_test_util.hpp"

namespace rlnav {
namespace {

// A 40 x 12 room of 0.25 m cells with the Burger, noise off unless asked.
Scenario room(const std::string& extra = "", bool noise = false, const std::string& goal = "[36, 6]") {
  const auto d = test::temp_dir();
  test::write(d / "room.txt", test::room_text(40, 12));
  return load_scenario(test::write(d / "room.yaml", "map: room.txt\ncell_size: 0.25\nstart: {cell: [2, 6], yaw: 0}\n"
                                                    "goal: {cell: " + goal + "}\ntime_limit_s: 60\nrobot: " +
                                                        test::burger_urdf() + "\nsensors: {noise: " +
                                                        (noise ? "true" : "false") + "}\n" + extra));
}

RobotEnv make(const Scenario& s, bool filter = false) {
  RobotEnvConfig c;
  c.filter = filter;
  return RobotEnv({s}, c);
}

std::vector<float> act(float a0, float a1) { return {a0, a1}; }

}  // namespace

TEST(RobotEnv, ActionMappingIsForwardOnlyByDefault) {
  const auto s = room();
  RobotEnv env = make(s);
  double v, w;
  env.command_of(act(-1, 0), v, w);
  EXPECT_DOUBLE_EQ(v, 0.0);
  env.command_of(act(1, -1), v, w);
  EXPECT_DOUBLE_EQ(v, 0.22);
  EXPECT_DOUBLE_EQ(w, -2.84);
  const auto a = env.action_of(0.11, 1.42);
  EXPECT_NEAR(a[0], 0.0f, 1e-6);
  EXPECT_NEAR(a[1], 0.5f, 1e-6);
}

TEST(RobotEnv, TheFilterNeverLetsTheRobotReachAWall) {
  // Full speed at the east wall: unfiltered it hits; filtered it stops short, every time.
  for (bool filter : {false, true}) {
    const auto s = room("", true, "[20, 10]");
    RobotEnv env = make(s, filter);
    env.reset(3);
    Outcome out = Outcome::None;
    int filtered = 0;
    for (int i = 0; i < 600 && !env.done(); ++i) {
      const TimeStep ts = env.step({-1, act(1, 0)});
      filtered += ts.info.filtered;
      out = ts.info.outcome;
    }
    if (filter) {
      EXPECT_EQ(out, Outcome::TimeLimit);
      EXPECT_GT(filtered, 0);
      EXPECT_GT(env.safety().wall_distance(env.sim().pose().x, env.sim().pose().y, 1.0), 0.11);
    } else {
      EXPECT_EQ(out, Outcome::Wall);
    }
  }
}

// Commands that reach the wheels 0.4 s late carry a filtered robot on after its stop: into the
// margin it keeps from the walls. A filter that predicts through the commands already sent
// (prior.filter_delay_s) stops it in time.
TEST(RobotEnv, TheFiltersDelayCompensationKeepsALateRobotOffTheWall) {
  const auto s = room("", false, "[20, 10]");
  const double need = SafetyConfig{}.radius_m + SafetyConfig{}.margin_m;
  double closest[2] = {1e9, 1e9};
  for (int compensate = 0; compensate < 2; ++compensate) {
    RobotEnvConfig c;
    c.filter = true;
    c.randomize[Knob::ActionDelaySteps] = Span{4, 4};
    c.safety.delay_s = compensate ? 0.4 : 0.0;
    RobotEnv env({s}, c);
    env.reset(3);
    for (int i = 0; i < 500 && !env.done(); ++i) {
      env.step({-1, act(1, 0)});  // full speed at the east wall (x = 9.75 m, 9.1 m ahead)
      const PlanarPose p = env.sim().pose();
      closest[compensate] = std::min(closest[compensate], env.safety().wall_distance(p.x, p.y, 1.0));
    }
    EXPECT_FALSE(env.done());
  }
  EXPECT_LT(closest[0], need - 0.04) << "late commands overshoot the margin: " << closest[0] << " vs " << closest[1];
  EXPECT_GT(closest[1], need - 0.02) << "predicted, they do not: " << closest[1];
}

TEST(RobotEnv, TheFilterLeavesSafeCommandsAlone) {
  const auto s = room();
  RobotEnv env = make(s, true);
  env.reset(1);
  for (int i = 0; i < 30; ++i) {
    const TimeStep ts = env.step({-1, act(0.5f, 0.1f)});
    EXPECT_FALSE(ts.info.filtered);
    EXPECT_FALSE(ts.info.illegal);
    double v, w;
    env.command_of(act(0.5f, 0.1f), v, w);
    EXPECT_FLOAT_EQ(ts.info.executed[0], static_cast<float>(v));
    EXPECT_FLOAT_EQ(ts.info.executed[1], static_cast<float>(w));
  }
}

// The squeeze the paper30 policies met at the barrier's tip: a robot that stands in the moving
// obstacle's way, facing it. The obstacle never stops, so only getting out of its way helps: with
// a lead (room for its motion) and reverse replacements the filter backs the robot away every
// time; forward-only, it can only turn round first, too slow (the obstacle hits it).
TEST(RobotEnv, TheFilterBacksAWaitingRobotOutOfTheMovingObstaclesWay) {
  const auto s = room("dynamic_obstacles:\n  - {radius: 0.1, speed_ratio: 0.5, waypoints: [[10, 2], [10, 6]], loop: true}\n", true);
  for (bool escape : {false, true}) {
    RobotEnvConfig c;
    c.filter = true;
    c.filter_reverse = escape;
    c.safety.lead_s = escape ? 1.0 : 0.0;
    RobotEnv env({s}, c);
    env.place({2.625, 1.2, -std::numbers::pi / 2});  // 0.39 m above the obstacle, which comes up at 0.11 m/s
    Outcome out = Outcome::None;
    int reversed = 0;
    for (int i = 0; i < 300 && !env.done(); ++i) {
      const TimeStep ts = env.step({-1, act(-1, 0)});  // "stand still", as a waiting policy would
      reversed += ts.info.executed[0] < 0;
      out = ts.info.outcome;
    }
    if (escape) {
      EXPECT_EQ(out, Outcome::None) << "with reverse escapes";
      EXPECT_GT(reversed, 0);
    } else {
      EXPECT_EQ(out, Outcome::Obstacle);
      EXPECT_EQ(reversed, 0);
    }
  }
}

TEST(RobotEnv, ExpertReachesTheGoalOfPaper30WithoutTheObstacle) {
  const auto d = test::temp_dir();
  const std::string src = test::source_dir();
  const std::string w = test::write(d / "p.yaml", "map: " + src + "/worlds/paper30.txt\ncell_size: 0.25\n"
                                    "start: {cell: [2, 2], yaw: 0.0}\ngoal: {cell: [26, 2]}\ntime_limit_s: 150\n"
                                    "robot: " + test::burger_urdf() + "\n");
  RobotEnv env({load_scenario(w)}, RobotEnvConfig{});
  env.reset(0);
  // The A* optimum is 47.7 cells (11.93 m); the route keeps the footprint off the walls: a little longer.
  EXPECT_GT(env.route_length_m(), 11.9);
  EXPECT_LT(env.route_length_m(), 12.6);
  // SPL's reference is shorter than any route: a point's shortest path to the goal disk, which
  // still has to pass the barrier (the straight line is 6 m).
  EXPECT_LT(env.reference_length_m(), env.route_length_m() - 0.5);
  EXPECT_GT(env.reference_length_m(), 6.0 + 2.0);
  EnvAction a;
  TimeStep ts;
  while (!env.done()) {
    ASSERT_TRUE(env.expert_action(a));
    ts = env.step(a);
  }
  EXPECT_EQ(ts.info.outcome, Outcome::Goal);
  EXPECT_LT(ts.info.path_m, 1.15 * env.route_length_m());
  // A lower bound: not even the expert, which cuts the route's corners, drives shorter.
  EXPECT_GT(ts.info.path_m, env.reference_length_m());
  // ... or faster than the bound at the Burger's 0.22 m/s.
  EXPECT_NEAR(env.reference_time_s(), env.reference_length_m() / 0.22, 1e-9);
  EXPECT_GT(ts.info.time_s, env.reference_time_s());
}

// Worlds naming one robot share its model through the cache: a pool of worlds loads it once.
TEST(RobotEnv, ScenariosShareARobotThroughTheCache) {
  const auto d = test::temp_dir();
  const std::string src = test::source_dir();
  const std::string w = test::write(d / "p.yaml", "map: " + src + "/worlds/paper30.txt\ncell_size: 0.25\n"
                                    "start: {cell: [2, 2]}\ngoal: {cell: [26, 2]}\ntime_limit_s: 150\nrobot: " + test::burger_urdf() + "\n");
  RobotCache robots;
  const Scenario a = load_scenario(w, {}, {}, &robots), b = load_scenario(w, {}, {}, &robots);
  EXPECT_EQ(a.robot.get(), b.robot.get());
  EXPECT_EQ(robots.size(), 1u);
  EXPECT_NE(load_scenario(w).robot.get(), a.robot.get());
  RobotEnv env({a, b}, RobotEnvConfig{});
  env.reset(0);
  EXPECT_EQ(env.scene_info().robot.get(), a.robot.get());
}

// A world per episode (env.worlds: {generate: ...}): each reset builds its seed's world, the same
// seed the same world and episode, and an episode on the world in memory is the episode on its files.
TEST(RobotEnv, DrawnWorldsAreTheirEpisodeSeedsAndEqualTheirFiles) {
  const Scenario base = room();
  WorldMix mix;
  mix.kinds = generator_kinds();
  mix.seed = 2;
  mix.params["pillars"]["moving"] = {1, 1};
  const double inflate = 0.16, top = 0.22;
  ScenarioDraw draw = [&](std::uint64_t s, int) { return Scenario{mix_world(mix, s, inflate, top, *base.world), base.robot, base.sensors}; };
  RobotEnvConfig c;
  RobotEnv env(draw, 99, c), again(draw, 99, c);
  EXPECT_EQ(env.spec().observation.names, make(base).spec().observation.names);
  std::set<std::string> seen;
  for (std::uint64_t seed = 0; seed < 6; ++seed) {
    std::vector<float> a = *env.reset(seed).obs, b = *again.reset(seed).obs;
    EXPECT_EQ(a, b);
    EXPECT_EQ(env.world().file, again.world().file);
    seen.insert(env.world().file);
    EXPECT_FALSE(env.world().generated.empty());
    EXPECT_EQ(env.scene_info().world.get(), &env.world());
    // The same world from its files: the same episode, step for step.
    const auto d = test::temp_dir();
    test::write(d / "w.txt", ascii_map(env.world().map));
    const Scenario f = load_scenario(test::write(d / "w.yaml", world_yaml_text(env.world(), "w.txt", base.world->robot) +
                                                                   "sensors: {noise: false}\n"));
    RobotEnv files({f}, c);
    EXPECT_EQ(*files.reset(seed).obs, a);
    for (int k = 0; k < 30 && !env.done(); ++k) {
      const TimeStep ts = env.step({-1, act(0.6f, 0.2f * static_cast<float>(k % 3) - 0.2f)});
      const TimeStep tf = files.step({-1, act(0.6f, 0.2f * static_cast<float>(k % 3) - 0.2f)});
      ASSERT_EQ(*ts.obs, *tf.obs) << "seed " << seed << " step " << k;
      ASSERT_EQ(ts.reward, tf.reward);
    }
  }
  EXPECT_EQ(seen.size(), 6u);
}

TEST(RobotEnv, RandomPairsAreFarApartInFreeSpaceAndSeeded) {
  const auto s = room();
  RobotEnvConfig c;
  c.starts.random = true;
  c.starts.min_geodesic_m = 3.0;
  c.starts.clearance_m = 0.3;
  RobotEnv env({s}, c), again({s}, c);
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    env.reset(seed);
    again.reset(seed);
    EXPECT_GE(env.route_length_m(), 3.0);
    EXPECT_LE(env.reference_length_m(), env.route_length_m());
    const PlanarPose p = env.sim().pose();
    EXPECT_GE(env.safety().wall_distance(p.x, p.y, 1.0), 0.3 - 0.125);
    EXPECT_EQ(p.x, again.sim().pose().x);
    EXPECT_EQ(env.goal().x, again.goal().x);
  }
}

TEST(RobotEnv, RewardTermsAddUpAndProgressIsGeodesic) {
  const auto s = room();
  RobotEnvConfig c;
  c.task.time = -0.5;
  c.task.progress = 2.0;
  RobotEnv env({s}, c);
  env.reset(0);
  const PlanarPose p0 = env.sim().pose();
  for (int i = 0; i < 10; ++i) env.step({-1, act(1, 0)});
  const TimeStep ts = env.step({-1, act(1, 0)});
  const RewardTerms t = env.last_reward();
  EXPECT_DOUBLE_EQ(ts.reward, t.total());
  EXPECT_DOUBLE_EQ(t.time, -0.5 * 0.1);
  // Straight east towards a goal straight east: geodesic progress = distance driven.
  EXPECT_NEAR(t.progress, 2.0 * 0.2108 * 0.1, 0.004);
  EXPECT_GT(env.sim().pose().x, p0.x + 0.2);
}

TEST(RobotEnv, LidarMotionIsTheSectorsChangeOverHalfASecond) {
  const auto s = room();
  RobotEnvConfig c;
  c.lidar_motion = true;
  RobotEnv env({s}, c);
  const auto& names = env.spec().observation.names;
  ASSERT_EQ(names.back(), "lidar_d23");
  const std::size_t d0 = names.size() - 24;
  env.reset(0);
  TimeStep ts = env.place({8.0, 1.625, 0.0});  // 1.75 m from the east wall's face
  for (std::size_t k = 0; k < 24; ++k) EXPECT_EQ((*ts.obs)[d0 + k], 0.0f);  // at rest: no change
  std::vector<std::vector<float>> sectors;
  for (int i = 0; i < 8; ++i) {
    ts = env.step({-1, act(1, 0)});
    sectors.emplace_back(ts.obs->begin(), ts.obs->begin() + 24);
  }
  // Driving east at the east wall: sector 0 (straight ahead) shrinks; its change over 5 steps, x 20.
  const float expect = std::clamp(20.0f * (sectors[7][0] - sectors[2][0]), -1.0f, 1.0f);
  EXPECT_NEAR((*ts.obs)[d0], expect, 1e-6);
  EXPECT_LT((*ts.obs)[d0], 0.0f);
}

TEST(RobotEnv, DivergedPhysicsEndsTheEpisodeAsAnOutcome) {
  // NaN gravity makes the solver's state non-finite at the first step.
  const auto s = room();
  RobotEnvConfig c;
  c.physics.gravity = std::nan("");
  RobotEnv env({s}, c);
  env.reset(0);
  TimeStep ts;
  for (int i = 0; i < 50 && !env.done(); ++i) ts = env.step({-1, act(1, 1)});
  ASSERT_EQ(ts.info.outcome, Outcome::Diverged);
  EXPECT_TRUE(ts.truncated);
  EXPECT_FALSE(ts.terminated);
  EXPECT_TRUE(env.done());
  for (float v : *ts.obs) EXPECT_TRUE(std::isfinite(v));
}

}  // namespace rlnav
