#include "sim/plan/geodesic.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "sim/sim_test_util.hpp"

namespace rlnav {
using test::corridor;

TEST(GeodesicField, IsTheRouteLengthInMetres) {
  const GridMap m = corridor();
  const GeodesicField f(m, {9, 0});
  // At the goal cell centre: 0; one cell west of it: 0.5 m.
  EXPECT_NEAR(f.at(m.center_x(9), m.center_y(0)), 0.0, 1e-12);
  EXPECT_NEAR(f.at(m.center_x(8), m.center_y(0)), 0.5, 1e-12);
  // West of the wall the route goes over its top (y = 4): longer than the straight line.
  const double d = f.at(m.center_x(4), m.center_y(0));
  EXPECT_GT(d, 0.5 * 5 + 1.0);
  EXPECT_FALSE(f.route({4, 0}).empty());
  EXPECT_EQ(f.route({4, 0}).back(), (CellXY{9, 0}));
}

TEST(Inflate, BlocksCellsNearWalls) {
  const GridMap m = corridor();
  const GridMap in = inflate(m, 0.3);  // cell centres 0.25 m from the wall's faces are within 0.3 m
  EXPECT_FALSE(in.free(4, 0));
  EXPECT_FALSE(in.free(6, 2));
  EXPECT_TRUE(in.free(2, 2));
  const auto c = clearance_field(m, 2.0);
  EXPECT_NEAR(c[static_cast<std::size_t>(m.index({4, 0}))], 0.25, 1e-12);
}

TEST(GeodesicField, LookaheadWalksDownTheRoute) {
  const GridMap m = corridor();
  const GeodesicField f(m, {9, 0});
  double px, py;
  // From the start cell west of the wall, 1 m ahead lies further along the route (nearer the goal).
  f.lookahead(m.center_x(0), m.center_y(0), 1.0, px, py);
  EXPECT_LT(f.at(px, py), f.at(m.center_x(0), m.center_y(0)));
}

}  // namespace rlnav
