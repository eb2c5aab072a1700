#include "sim/gen/mix.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "core/error.hpp"
#include "sim/sim_test_util.hpp"

namespace rlnav {
namespace {

WorldMix all_kinds() {
  WorldMix m;
  m.kinds = generator_kinds();
  m.seed = 5;
  return m;
}

std::string error_of(const WorldMix& m) {
  try {
    validate(m, "cfg.yaml: env.worlds.generate");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

World like() {
  World w;
  w.robot = test::burger_urdf();
  w.control_dt = 0.2;
  w.physics_dt = 0.02;
  w.substeps = 10;
  return w;
}

TEST(WorldMix, ValidationNamesTheKeyAndWhatIsWrong) {
  EXPECT_EQ(error_of(all_kinds()), "");
  WorldMix m = all_kinds();
  m.kinds.clear();
  EXPECT_NE(error_of(m).find("kinds: name at least one generator"), std::string::npos);
  m = all_kinds();
  m.kinds.push_back("cave");
  EXPECT_NE(error_of(m).find("kinds[5]: cave is named twice"), std::string::npos);
  m = all_kinds();
  m.kinds[1] = "room";
  EXPECT_NE(error_of(m).find("kinds[1]"), std::string::npos);
  EXPECT_NE(error_of(m).find("rooms"), std::string::npos);  // the closest known kind
  m = all_kinds();
  m.params["cave"]["fil"] = {0.2, 0.3};
  EXPECT_NE(error_of(m).find("params.cave.fil: cave has no such parameter (did you mean 'fill'?)"), std::string::npos);
  m = all_kinds();
  m.params["cave"]["fill"] = {0.3, 0.2};  // easy end first: either order
  EXPECT_EQ(error_of(m), "");
  m.curriculum.levels = 0;
  EXPECT_NE(error_of(m).find("curriculum.levels: must be in 1..100"), std::string::npos);
  m.curriculum = {};
  m.curriculum.promote_at = 1.5;
  EXPECT_NE(error_of(m).find("curriculum.promote_at"), std::string::npos);
  m = all_kinds();
  m.params["cave"]["fill"] = {0.2, 0.9};  // its end beyond the generator's range
  EXPECT_NE(error_of(m).find("fill = 0.9 is outside [0, 0.6]"), std::string::npos);
  m = all_kinds();
  m.params["maze"]["corridor"] = {2.5, 4};
  EXPECT_NE(error_of(m).find("must be a whole number"), std::string::npos);
  m = all_kinds();
  m.kinds = {"cave"};
  m.params["maze"]["corridor"] = {2, 4};
  EXPECT_NE(error_of(m).find("params.maze: not one of the mix's kinds"), std::string::npos);
  m = all_kinds();
  m.count = -1;
  EXPECT_NE(error_of(m).find("count: must be in 0.."), std::string::npos);
  m = all_kinds();
  m.width = 4;
  EXPECT_NE(error_of(m).find("each side must be in 8..1000"), std::string::npos);
}

// A fresh world per episode seed: a function of (mix, episode seed), every world seed in training's
// half of the seeds, the kinds drawn evenly and the parameters inside their ranges.
TEST(WorldMix, FreshWorldsAreDrawnPerEpisodeSeedWithinTheRanges) {
  WorldMix m = all_kinds();
  m.params["cave"]["fill"] = {0.2, 0.3};
  m.params["maze"]["corridor"] = {2, 4};
  std::set<std::uint64_t> seeds;
  std::map<std::string, int> kinds;
  std::set<double> corridors;
  for (std::uint64_t ep = 0; ep < 500; ++ep) {
    const MixPick p = pick_world(m, ep, 0.16, 0.22), again = pick_world(m, ep, 0.16, 0.22);
    EXPECT_EQ(p.seed, again.seed);
    EXPECT_EQ(p.request.set, again.request.set);
    EXPECT_EQ(p.index, -1);
    EXPECT_NE(p.seed & kMixSeedBit, 0u);
    seeds.insert(p.seed);
    ++kinds[p.request.kind];
    if (p.request.kind == "cave") {
      EXPECT_GE(p.request.set.at("fill"), 0.2);
      EXPECT_LE(p.request.set.at("fill"), 0.3);
    }
    if (p.request.kind == "maze") corridors.insert(p.request.set.at("corridor"));
  }
  EXPECT_EQ(seeds.size(), 500u);
  for (const auto& k : generator_kinds()) {
    EXPECT_GT(kinds[k], 60) << k;
    EXPECT_LT(kinds[k], 140) << k;
  }
  EXPECT_EQ(corridors, (std::set<double>{2, 3, 4}));
  // Another mix seed, other worlds.
  WorldMix other = m;
  other.seed = 6;
  EXPECT_NE(pick_world(other, 0, 0.16, 0.22).seed, pick_world(m, 0, 0.16, 0.22).seed);
}

// The level goes up when the last `window` training episodes at a level reach promote_at, and
// never past the last; each level then counts afresh.
TEST(WorldMix, TheCurriculumPromotesOnRecentSuccess) {
  Curriculum c;
  c.levels = 3;
  c.window = 4;
  c.promote_at = 0.75;
  std::vector<int> at;
  EXPECT_EQ(curriculum_level(c, {}), 0);
  EXPECT_EQ(curriculum_level(c, {true, true, true}), 0);  // fewer than a window
  EXPECT_EQ(curriculum_level(c, {true, false, true, true}, &at), 1);
  EXPECT_EQ(at, (std::vector<int>{4}));
  // 0 1 0 0 1 1 0 1 -> promoted after 8 (the window 5..8 holds 3 of 4); then 1 1 1 1 -> after 12.
  const std::vector<bool> run = {false, true, false, false, true, true, false, true, true, true, true, true, true, true};
  at.clear();
  EXPECT_EQ(curriculum_level(c, run, &at), 2);
  EXPECT_EQ(at, (std::vector<int>{8, 12}));
  c.levels = 1;
  EXPECT_EQ(curriculum_level(c, run), 0);
}

// Level k draws from the first (k + 1) / levels of each range, from the easy end (lo, in either
// order); -1 and the last level from the whole range.
TEST(WorldMix, ALevelDrawsFromTheEasyPartOfEachRange) {
  WorldMix m;
  m.kinds = {"cave", "maze"};
  m.params["cave"]["fill"] = {0.1, 0.4};
  m.params["maze"]["corridor"] = {6, 2};  // wide passages are the easy end
  m.curriculum.levels = 3;
  for (int level : {0, 1, 2, -1}) {
    const double top = level < 0 ? 0.4 : 0.1 + 0.3 * (level + 1) / 3.0;
    double most = 0, least_corridor = 10;
    for (std::uint64_t ep = 0; ep < 300; ++ep) {
      const MixPick p = pick_world(m, ep, 0.16, 0.22, level);
      if (p.request.kind == "cave") {
        const double f = p.request.set.at("fill");
        EXPECT_GE(f, 0.1);
        EXPECT_LE(f, top + 1e-12);
        most = std::max(most, f);
      } else {
        const double w = p.request.set.at("corridor");
        EXPECT_EQ(w, std::round(w));
        least_corridor = std::min(least_corridor, w);
      }
    }
    EXPECT_GT(most, top - 0.03) << level;
    EXPECT_EQ(least_corridor, level == 0 ? 5 : level == 1 ? 4 : 2) << level;
  }
}

// A pool of N: every episode picks one of N worlds, each always the same world.
TEST(WorldMix, APoolRepeatsItsWorlds) {
  WorldMix m = all_kinds();
  m.count = 7;
  std::map<long long, std::uint64_t> seed_of;
  for (std::uint64_t ep = 0; ep < 300; ++ep) {
    const MixPick p = pick_world(m, ep, 0.16, 0.22);
    ASSERT_GE(p.index, 0);
    ASSERT_LT(p.index, 7);
    EXPECT_EQ(p.request.kind, m.kinds[static_cast<std::size_t>(p.index) % m.kinds.size()]);
    const auto [it, fresh] = seed_of.emplace(p.index, p.seed);
    EXPECT_EQ(it->second, p.seed);
  }
  EXPECT_EQ(seed_of.size(), 7u);
}

// The world in memory is the one `rlnav worlds generate` writes to files and load_world reads back,
// with the robot, wall height and physics rates of the world it is like.
TEST(WorldMix, TheWorldInMemoryIsTheWrittenOne) {
  WorldMix m = all_kinds();
  m.params["pillars"]["moving"] = {1, 1};
  m.params["pillars"]["moving_speed"] = {0.3, 0.7};
  const World l = like();
  int moving = 0;
  for (std::uint64_t ep = 0; ep < 12; ++ep) {
    const auto w = mix_world(m, ep, 0.16, 0.22, l);
    const MixPick p = pick_world(m, ep, 0.16, 0.22);
    const GeneratedWorld g = generate_world(p.request, p.seed);
    const auto d = test::temp_dir();
    test::write(d / "w.txt", ascii_map(g.map));
    test::write(d / "w.yaml", world_yaml(g, p.request, p.seed, "w.txt", test::burger_urdf()));
    const auto f = load_world((d / "w.yaml").string());
    EXPECT_EQ(w->map.cells, f->map.cells);
    EXPECT_EQ(w->map.width, f->map.width);
    EXPECT_EQ(w->map.resolution, f->map.resolution);
    EXPECT_EQ(w->start, f->start);
    EXPECT_EQ(w->goal, f->goal);
    EXPECT_EQ(w->start_yaw, f->start_yaw);
    EXPECT_EQ(w->goal_radius, f->goal_radius);
    EXPECT_EQ(w->time_limit_s, f->time_limit_s);
    EXPECT_EQ(w->max_steps, f->max_steps);
    EXPECT_EQ(w->robot, f->robot);
    ASSERT_EQ(w->dynamic_obstacles.size(), f->dynamic_obstacles.size());
    for (std::size_t i = 0; i < w->dynamic_obstacles.size(); ++i) {
      EXPECT_EQ(w->dynamic_obstacles[i].waypoints, f->dynamic_obstacles[i].waypoints);
      EXPECT_EQ(w->dynamic_obstacles[i].radius, f->dynamic_obstacles[i].radius);
      EXPECT_EQ(w->dynamic_obstacles[i].speed_ratio, f->dynamic_obstacles[i].speed_ratio);
    }
    moving += static_cast<int>(w->dynamic_obstacles.size());
    EXPECT_EQ(w->control_dt, 0.2);
    EXPECT_EQ(w->substeps, 10);
    EXPECT_NE(w->generated.find(p.request.kind + " --seed " + std::to_string(p.seed)), std::string::npos);
    // And what world_yaml_text writes of it reads back as it.
    test::write(d / "again.txt", ascii_map(w->map));
    test::write(d / "again.yaml", world_yaml_text(*w, "again.txt", w->robot));
    const auto a = load_world((d / "again.yaml").string());
    EXPECT_EQ(a->map.cells, w->map.cells);
    EXPECT_EQ(a->start_yaw, w->start_yaw);
    EXPECT_EQ(a->control_dt, w->control_dt);
    EXPECT_EQ(a->physics_dt, w->physics_dt);
    EXPECT_EQ(a->time_limit_s, w->time_limit_s);
    ASSERT_EQ(a->dynamic_obstacles.size(), w->dynamic_obstacles.size());
    for (std::size_t i = 0; i < a->dynamic_obstacles.size(); ++i)
      EXPECT_EQ(a->dynamic_obstacles[i].speed_ratio, w->dynamic_obstacles[i].speed_ratio);
  }
  EXPECT_GT(moving, 0);
}

// Parameters that leave no layout are drawn again; none at all is an InputError naming the key.
TEST(WorldMix, ANoLayoutMixIsAnInputError) {
  WorldMix m;
  m.kinds = {"pillars"};
  m.params["pillars"]["density"] = {0.45, 0.45};
  m.params["pillars"]["gap"] = {0, 0};
  m.params["pillars"]["min_route"] = {5, 5};
  try {
    mix_world(m, 0, 0.16, 0.22, like());
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("env.worlds.generate: episode seed 0: 16 draws in a row had no navigable layout"),
              std::string::npos);
  }
}

}  // namespace
}  // namespace rlnav
