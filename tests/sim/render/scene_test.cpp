#include "sim/render/scene.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace rlnav {
namespace {

GridMap map_of(int w, int h, double res, double ox = 0, double oy = 0) {
  GridMap m;
  m.width = w;
  m.height = h;
  m.resolution = res;
  m.origin_x = ox;
  m.origin_y = oy;
  m.cells.assign(static_cast<std::size_t>(w) * h, Cell::Free);
  return m;
}

TEST(Scene, BoxHasSixOutwardFacesAndOptionallyNoBottom) {
  MeshData m;
  add_box(m, Eigen::Isometry3f(Eigen::Translation3f(1, 2, 3)), {2, 4, 6});
  ASSERT_EQ(m.vertices(), 36);
  for (int v = 0; v < m.vertices(); ++v) {
    const Eigen::Vector3f p(m.pos[3 * v], m.pos[3 * v + 1], m.pos[3 * v + 2]);
    const Eigen::Vector3f n(m.nrm[3 * v], m.nrm[3 * v + 1], m.nrm[3 * v + 2]);
    EXPECT_NEAR(n.norm(), 1.0f, 1e-6f);
    const Eigen::Vector3f rel = (p - Eigen::Vector3f(1, 2, 3)).cwiseQuotient(Eigen::Vector3f(1, 2, 3));
    EXPECT_NEAR(rel.dot(n), 1.0f, 1e-5f);  // on the face the normal points out of
  }
  MeshData open;
  add_box(open, Eigen::Isometry3f::Identity(), {1, 1, 1}, true);
  EXPECT_EQ(open.vertices(), 30);
  for (std::size_t i = 2; i < open.nrm.size(); i += 3) EXPECT_GT(open.nrm[i], -0.5f);
}

TEST(Scene, CylinderVerticesLieOnItsSurface) {
  MeshData m;
  add_cylinder(m, Eigen::Isometry3f::Identity(), 0.5f, 2.0f, 16);
  EXPECT_EQ(m.vertices(), 16 * 12);
  for (int v = 0; v < m.vertices(); ++v) {
    const float x = m.pos[3 * v], y = m.pos[3 * v + 1], z = m.pos[3 * v + 2];
    EXPECT_LE(std::hypot(x, y), 0.5f + 1e-5f);
    EXPECT_NEAR(std::abs(z), 1.0f, 1e-5f);
  }
}

TEST(Scene, ShadeIsAmbientPlusDiffuse) {
  const Eigen::Vector3f c(0.5f, 0.6f, 0.7f);
  EXPECT_TRUE(shade(c, kLightDir).isApprox(c));
  EXPECT_TRUE(shade(c, -kLightDir).isApprox(c * kAmbient));
  const float up = kAmbient + (1 - kAmbient) * kLightDir.z();
  EXPECT_TRUE(shade(c, Eigen::Vector3f::UnitZ()).isApprox(c * up));
  EXPECT_EQ(to_rgb8({1.0f, 0.0f, 0.5f}), (std::array<int, 3>{255, 0, 128}));
}

TEST(Scene, TopCameraShowsTheWholeMapWithSquarePixels) {
  const GridMap m = map_of(30, 20, 0.25, -1.0, 2.0);  // 7.5 m x 5 m
  const int W = 640, H = 480;
  const Eigen::Matrix4f vp = top_camera(m, W, H, 1.0);
  const Eigen::Vector2d c = project(vp, {-1.0 + 3.75, 2.0 + 2.5, 0.0}, W, H);
  EXPECT_NEAR(c.x(), W / 2.0, 1e-3);
  EXPECT_NEAR(c.y(), H / 2.0, 1e-3);
  const Eigen::Vector2d ll = project(vp, {-1.0, 2.0, 0.0}, W, H), ur = project(vp, {6.5, 7.0, 0.0}, W, H);
  EXPECT_GT(ll.x(), 0);
  EXPECT_LT(ur.x(), W);
  EXPECT_GT(ur.y(), 0);
  EXPECT_LT(ll.y(), H);
  EXPECT_LT(ur.y(), ll.y());  // +y is up: smaller row
  EXPECT_NEAR((ur.x() - ll.x()) / 7.5, (ll.y() - ur.y()) / 5.0, 1e-3);  // square pixels
  // The longer side fills the image but for the margin.
  EXPECT_GT(ur.x() - ll.x(), 0.95 * W);
  // Height does not move a point sideways in an orthographic top view.
  const Eigen::Vector2d up = project(vp, {1.0, 3.0, 0.9}, W, H), dn = project(vp, {1.0, 3.0, 0.0}, W, H);
  EXPECT_NEAR((up - dn).norm(), 0.0, 1e-6);
}

TEST(Scene, ChaseCameraLooksAheadOfTheRobot) {
  const int W = 640, H = 480;
  for (double yaw : {0.0, 1.0, -2.5}) {
    const PlanarPose r{2.0, -1.0, yaw};
    const Eigen::Matrix4f vp = chase_camera(r, W, H, 1.0);
    const Eigen::Vector2d robot = project(vp, {r.x, r.y, 0.0}, W, H);
    EXPECT_NEAR(robot.x(), W / 2.0, 1e-3);  // centred left-right
    EXPECT_GT(robot.y(), H / 2.0);          // below the centre
    EXPECT_LT(robot.y(), H);
    const Eigen::Vector2d ahead = project(vp, {r.x + 2 * std::cos(yaw), r.y + 2 * std::sin(yaw), 0.0}, W, H);
    EXPECT_LT(ahead.y(), robot.y());  // farther ahead is higher in the image
    const Eigen::Vector2d left = project(vp, {r.x - 0.5 * std::sin(yaw), r.y + 0.5 * std::cos(yaw), 0.0}, W, H);
    EXPECT_LT(left.x(), robot.x());   // the robot's left is on the image's left
  }
}

TEST(Scene, RibbonCoversItsPolyline) {
  MeshData m;
  add_ribbon(m, {{0, 0}, {1, 0}, {1, 1}}, 0.1f, 0.01f);
  EXPECT_EQ(m.vertices(), 3 * 6 + 2 * 6);
  for (std::size_t i = 2; i < m.pos.size(); i += 3) EXPECT_FLOAT_EQ(m.pos[i], 0.01f);
}

}  // namespace
// What a frame of a long trail draws: everything up to the budget, then the recent half in full
// and the old part at a power-of-two stride on fixed indices (it does not shimmer frame to frame).
TEST(Scene, VisibleTrailKeepsTheRecentPartAndThinsTheOld) {
  std::vector<Eigen::Vector2d> p;
  for (int i = 0; i < 10000; ++i) p.emplace_back(i, 0);
  EXPECT_EQ(visible_trail(p.data(), 100, 128).size(), 100u);
  const auto a = visible_trail(p.data(), 10000, 128);
  EXPECT_LE(a.size(), 129u);
  EXPECT_EQ(a.front().x(), 0);
  EXPECT_EQ(a.back().x(), 9999);
  for (std::size_t i = a.size() - 64; i < a.size(); ++i) EXPECT_EQ(a[i].x(), 10000 - 64 + static_cast<double>(i - (a.size() - 64)));
  const double stride = a[1].x() - a[0].x();
  EXPECT_EQ(std::exp2(std::round(std::log2(stride))), stride);  // a power of two
  const auto b = visible_trail(p.data(), 10001, 128);
  EXPECT_EQ(b[1].x(), a[1].x());  // the old part stays where it was
}

}  // namespace rlnav
