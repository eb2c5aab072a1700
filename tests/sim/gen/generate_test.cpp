#include "sim/gen/generate.hpp"

#include <gtest/gtest.h>

#include <set>

#include "core/error.hpp"
#include "sim/plan/astar.hpp"
#include "sim/plan/geodesic.hpp"
#include "sim/sim_test_util.hpp"

namespace rlnav {
namespace {

GenRequest request(const std::string& kind) {
  GenRequest r;
  r.kind = kind;
  return r;
}

std::string error_of(const GenRequest& r) {
  try {
    generate_world(r, 0);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// Every kind on many seeds: bordered, navigable for the footprint it was asked for, start and goal
// far apart along the route, and a function of its seed alone.
TEST(Generate, EveryKindIsNavigableBorderedAndDeterministic) {
  for (const std::string& kind : generator_kinds()) {
    std::set<std::vector<Cell>> distinct;
    for (std::uint64_t seed = 0; seed < 25; ++seed) {
      const GenRequest r = request(kind);
      const GeneratedWorld g = generate_world(r, seed);
      const GridMap& m = g.map;
      ASSERT_EQ(m.width, 30);
      ASSERT_TRUE(m.start && m.goal);
      for (int x = 0; x < m.width; ++x) EXPECT_TRUE(!m.free(x, 0) && !m.free(x, m.height - 1)) << kind << " " << seed;
      for (int y = 0; y < m.height; ++y) EXPECT_TRUE(!m.free(0, y) && !m.free(m.width - 1, y)) << kind << " " << seed;
      const GridMap plan = inflate(m, r.inflate_m);
      const auto route = astar(plan, *m.start, *m.goal);
      ASSERT_TRUE(route) << kind << " seed " << seed;
      EXPECT_NEAR(route->length * r.cell_m, g.route_m, 1e-9);
      // Far apart: at least min_route (half the map's side) along the route.
      EXPECT_GE(g.route_m, 0.5 * 30 * 0.25 - 1e-9) << kind << " seed " << seed;
      EXPECT_GE(g.time_limit_s, 3 * g.route_m / r.top_speed_mps - 1e-9);
      const GeneratedWorld again = generate_world(r, seed);
      EXPECT_EQ(again.map.cells, m.cells);
      EXPECT_EQ(*again.map.start, *m.start);
      EXPECT_EQ(*again.map.goal, *m.goal);
      distinct.insert(m.cells);
    }
    EXPECT_GE(distinct.size(), 23u) << kind;
  }
}

// Seed 0 of each kind, pinned: the worlds docs/results/physics.md trained and tested on must come
// out of the same command again (a change in how the largest component was searched once moved
// every start and goal).
TEST(Generate, SeedZeroOfEachKindIsPinned) {
  struct Pin {
    const char* kind;
    CellXY start, goal;
    std::size_t blocked;
    double route_m;
  };
  for (const Pin& p : {Pin{"cave", {2, 18}, {17, 14}, 375, 5.7855}, Pin{"rooms", {15, 26}, {26, 12}, 207, 14.3211},
                       Pin{"maze", {16, 26}, {25, 3}, 315, 21.3033}, Pin{"pillars", {17, 3}, {2, 9}, 211, 9.9320},
                       Pin{"corridor", {4, 13}, {24, 10}, 185, 15.6997}}) {
    const GeneratedWorld g = generate_world(request(p.kind), 0);
    EXPECT_EQ(*g.map.start, p.start) << p.kind;
    EXPECT_EQ(*g.map.goal, p.goal) << p.kind;
    EXPECT_EQ(g.map.count(Cell::Occupied), p.blocked) << p.kind;
    EXPECT_NEAR(g.route_m, p.route_m, 5e-5) << p.kind;
  }
}

TEST(Generate, ParametersShapeTheWorld) {
  GenRequest sparse = request("cave"), dense = request("cave");
  sparse.set["fill"] = 0.1;
  dense.set["fill"] = 0.4;
  std::size_t free_sparse = 0, free_dense = 0;
  for (std::uint64_t s = 0; s < 5; ++s) {
    free_sparse += generate_world(sparse, s).map.count(Cell::Free);
    free_dense += generate_world(dense, s).map.count(Cell::Free);
  }
  EXPECT_GT(free_sparse, free_dense + 5 * 100);
  // A maze of passages 4 wide between walls 2 thick: the lattice's corners x, y = 0, 1, 6, 7, 12, ...
  // are wall, its cells' insides free.
  GenRequest mz = request("maze");
  mz.set["corridor"] = 4;
  mz.set["wall"] = 2;
  mz.set["braid"] = 0;
  const GridMap m = generate_world(mz, 3).map;
  EXPECT_FALSE(m.free(6, 6) || m.free(7, 13) || m.free(12, 19));
  EXPECT_TRUE(m.free(2, 2) && m.free(5, 5) && m.free(8, 14));
  // Rooms: one room is an empty bordered box.
  GenRequest one = request("rooms");
  one.set["rooms_x"] = 1;
  one.set["rooms_y"] = 1;
  one.set["blocks"] = 0;
  EXPECT_EQ(generate_world(one, 0).map.count(Cell::Free), 28u * 28u);
}

TEST(Generate, MovingObstaclesPatrolAcrossTheRoute) {
  for (const std::string kind : {"rooms", "corridor", "pillars"}) {
    GenRequest r = request(kind);
    r.set["moving"] = 2;
    int placed = 0;
    for (std::uint64_t s = 0; s < 10; ++s) {
      const GeneratedWorld g = generate_world(r, s);
      for (const auto& o : g.moving) {
        ++placed;
        ASSERT_EQ(o.waypoints.size(), 2u);
        EXPECT_DOUBLE_EQ(o.speed_ratio, 0.5);
        bool crosses = false;
        for (CellXY c : line_cells(o.waypoints[0], o.waypoints[1])) {
          EXPECT_TRUE(g.map.free(c)) << kind;
          for (CellXY q : g.route) crosses |= q == c;
        }
        EXPECT_TRUE(crosses) << kind << " seed " << s;
      }
    }
    EXPECT_GE(placed, 12) << kind;  // of 20: a patrol needs room either side of the route
  }
}

TEST(Generate, BadRequestsAreNamed) {
  EXPECT_NE(error_of(request("cavee")).find("no world generator 'cavee' (did you mean 'cave'?)"), std::string::npos);
  GenRequest r = request("cave");
  r.set["fil"] = 0.2;
  EXPECT_NE(error_of(r).find("cave: unknown parameter 'fil' (did you mean 'fill'?)"), std::string::npos);
  r.set = {{"fill", 0.9}};
  EXPECT_NE(error_of(r).find("cave: fill = 0.9 is outside [0, 0.6]"), std::string::npos);
  r.set = {{"smooth", 2.5}};
  EXPECT_NE(error_of(r).find("smooth = 2.5 must be a whole number"), std::string::npos);
  r = request("rooms");
  r.set["rooms_x"] = 12;
  EXPECT_NE(error_of(r).find("rooms on 30x30 cells: rooms of at least 2 cells"), std::string::npos);
  r = request("maze");
  r.width = 4;
  EXPECT_NE(error_of(r).find("size 4x30: each side must be in 8..1000 cells"), std::string::npos);
  // No room for the footprint: dense pillars with no gap for a robot a metre wide.
  r = request("pillars");
  r.set = {{"density", 0.45}, {"gap", 0}};
  r.inflate_m = 0.5;
  EXPECT_NE(error_of(r).find("no navigable layout in 200 tries for a footprint of radius 0.5 m"), std::string::npos);
}

// What world_yaml and ascii_map write is what load_world reads back.
TEST(Generate, WorldFilesRoundTrip) {
  const auto d = test::temp_dir();
  GenRequest r = request("corridor");
  r.set["moving"] = 1;
  const GeneratedWorld g = generate_world(r, 11);
  test::write(d / "c.txt", ascii_map(g.map));
  test::write(d / "c.yaml", world_yaml(g, r, 11, "c.txt", ""));
  const auto w = load_world((d / "c.yaml").string());
  EXPECT_EQ(w->map.cells, g.map.cells);
  EXPECT_EQ(w->start, *g.map.start);
  EXPECT_EQ(w->goal, *g.map.goal);
  EXPECT_NEAR(w->start_yaw, g.start_yaw, 1e-6);
  EXPECT_DOUBLE_EQ(w->map.resolution, 0.25);
  EXPECT_DOUBLE_EQ(w->time_limit_s, g.time_limit_s);
  ASSERT_EQ(w->dynamic_obstacles.size(), g.moving.size());
  if (!g.moving.empty()) {
    EXPECT_EQ(w->dynamic_obstacles[0].waypoints, g.moving[0].waypoints);
  }
}

}  // namespace
}  // namespace rlnav
