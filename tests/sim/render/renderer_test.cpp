#include "sim/render/renderer.hpp"

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "render_test_util.hpp"

namespace rlnav {
namespace {

using test::colour_distance;
using test::pixel_at;
using test::pixel_str;

constexpr int W = 320, H = 240;
constexpr int kTol = 3;  // 8-bit rounding of the shader's arithmetic

RenderOptions opts(CameraKind cam = CameraKind::Top) {
  RenderOptions o;
  o.width = W;
  o.height = H;
  o.camera = cam;
  return o;
}

// A robot that is one red box, 0.3 x 0.2 x 0.1 m, standing on the ground.
std::shared_ptr<const RobotModel> box_robot() {
  const auto d = test::temp_dir();
  const std::string urdf = test::write(d / "box.urdf", R"(<robot name="box">
  <material name="red"><color rgba="0.9 0.1 0.1 1"/></material>
  <link name="base"><inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><origin xyz="0 0 0.05"/><geometry><box size="0.3 0.2 0.1"/></geometry>
    <material name="red"/></visual></link>
</robot>)");
  return std::make_shared<const RobotModel>(load_robot(urdf));
}

Frame frame_at(double x, double y, double yaw = 0.0) {
  Frame f;
  f.robot = {x, y, yaw};
  f.obstacles = {{1.75, 3.75, 0.0}};
  return f;
}

const Eigen::Vector3f kUp = Eigen::Vector3f::UnitZ();

TEST(Renderer, WallsRobotObstacleGoalAndGroundWhereGeometrySaysTop) {
  const auto world = test::render_room();
  Renderer r(world, box_robot(), opts());
  const Frame f = frame_at(1.25, 1.25);
  const Image& img = r.render(f);
  const Eigen::Matrix4f vp = r.view_projection(f);
  auto expect = [&](const Eigen::Vector3d& p, const Eigen::Vector3f& colour, const char* what) {
    const auto [x, y] = pixel_at(vp, p, W, H);
    ASSERT_TRUE(x >= 0 && x < W && y >= 0 && y < H) << what;
    EXPECT_LE(colour_distance(img, x, y, colour), kTol) << what << ": " << pixel_str(img, x, y);
  };
  // The 2 x 2 block (cells 7..8, 3..4 -> x 3.5..4.5, y 1.5..2.5): its top face.
  expect({4.0, 2.0, 0.5}, shade(palette::wall, kUp), "block top");
  expect({3.6, 2.4, 0.5}, shade(palette::wall, kUp), "block corner");
  // The border wall (cell row 9: y 4.5..5).
  expect({2.6, 4.75, 0.5}, shade(palette::wall, kUp), "border wall");
  // The robot's top at its pose; the obstacle; the goal disc at cell (9, 7).
  expect({1.25, 1.25, 0.1}, shade({0.9f, 0.1f, 0.1f}, kUp), "robot");
  expect({1.75, 3.75, 0.2}, shade(palette::obstacle, kUp), "obstacle");
  expect({4.75 - 0.1, 3.75 + 0.1, 0.006}, shade(palette::goal, kUp), "goal");
  // Free ground inside cells (off the grid lines), and the background outside the map.
  expect({2.6, 3.1, 0.0}, shade(palette::ground, kUp), "ground");
  expect({5.3, 3.4, 0.0}, shade(palette::ground, kUp), "ground");
  EXPECT_LE(colour_distance(img, 1, H / 2, palette::background), kTol) << pixel_str(img, 1, H / 2);
  // A grid line at x = 2.5 m between free cells.
  expect({2.5 + 1e-3, 3.3, 0.0}, palette::grid_line, "grid line");
}

TEST(Renderer, MovingTheRobotMovesItsPixels) {
  const auto world = test::render_room();
  Renderer r(world, box_robot(), opts());
  const Frame a = frame_at(1.25, 1.25), b = frame_at(2.75, 3.25, 0.7);
  const Image ia = r.render(a);
  const Image ib = r.render(b);
  const Eigen::Matrix4f vp = r.view_projection(a);  // the top camera does not follow the robot
  const Eigen::Vector3f red = shade({0.9f, 0.1f, 0.1f}, kUp), ground = shade(palette::ground, kUp);
  const auto [ax, ay] = pixel_at(vp, {1.25, 1.25, 0.1}, W, H);
  const auto [bx, by] = pixel_at(vp, {2.75, 3.25, 0.1}, W, H);
  EXPECT_LE(colour_distance(ia, ax, ay, red), kTol);
  EXPECT_LE(colour_distance(ia, bx, by, ground), kTol);
  EXPECT_LE(colour_distance(ib, bx, by, red), kTol);
  EXPECT_LE(colour_distance(ib, ax, ay, ground), kTol);
  // The red area keeps its size (0.3 x 0.2 m) when it moves and turns, and it sits where the robot is.
  auto red_pixels = [&](const Image& img, double& cx, double& cy) {
    int n = 0;
    cx = cy = 0;
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x)
        if (colour_distance(img, x, y, red) <= kTol) {
          ++n;
          cx += x + 0.5;
          cy += y + 0.5;
        }
    cx /= n;
    cy /= n;
    return n;
  };
  double acx, acy, bcx, bcy;
  const int na = red_pixels(ia, acx, acy), nb = red_pixels(ib, bcx, bcy);
  const Eigen::Vector2d pa = project(vp, {1.25, 1.25, 0.1}, W, H), pb = project(vp, {2.75, 3.25, 0.1}, W, H);
  const double px_per_m = (project(vp, {1, 0, 0}, W, H) - project(vp, {0, 0, 0}, W, H)).norm();
  EXPECT_NEAR(na, 0.3 * 0.2 * px_per_m * px_per_m, 0.25 * na);
  EXPECT_NEAR(nb, na, 0.2 * na);
  EXPECT_NEAR(acx, pa.x(), 1.0);
  EXPECT_NEAR(acy, pa.y(), 1.0);
  EXPECT_NEAR(bcx, pb.x(), 1.0);
  EXPECT_NEAR(bcy, pb.y(), 1.0);
}

TEST(Renderer, GridTokenShowsTheHeading) {
  const auto world = test::render_room();
  Renderer r(world, nullptr, opts());
  for (double yaw : {0.0, M_PI / 2, M_PI}) {
    const Frame f = frame_at(2.25, 2.25, yaw);
    const Image& img = r.render(f);
    const Eigen::Matrix4f vp = r.view_projection(f);
    const double res = world->map.resolution;
    // Behind the centre: the token's top; ahead: its white nose.
    const auto [bx, by] = pixel_at(vp, {2.25 - 0.15 * res * std::cos(yaw), 2.25 - 0.15 * res * std::sin(yaw), 0.2}, W, H);
    const auto [nx, ny] = pixel_at(vp, {2.25 + 0.22 * res * std::cos(yaw), 2.25 + 0.22 * res * std::sin(yaw), 0.2}, W, H);
    EXPECT_LE(colour_distance(img, bx, by, shade(palette::token, kUp)), kTol) << pixel_str(img, bx, by);
    EXPECT_LE(colour_distance(img, nx, ny, shade(palette::token_nose, kUp)), kTol) << pixel_str(img, nx, ny);
  }
}

TEST(Renderer, TrailAndLidarAreDrawnWhereTheyAre) {
  const auto world = test::render_room();
  Renderer r(world, nullptr, opts());
  Frame f = frame_at(1.25, 1.25);
  f.trail = {{1.25, 3.25}, {2.75, 3.25}, {2.75, 1.25}};
  f.has_lidar = true;
  f.lidar.origin = {1.25, 1.25, 0.2};
  f.lidar.angle_min = 0;
  f.lidar.angle_increment = M_PI / 2;
  f.lidar.ranges = {1.0f, INFINITY, 0.0f, 0.5f};  // +x hit at 1 m, nothing at +y and -x, -y at 0.5 m
  const Image& img = r.render(f);
  const Eigen::Matrix4f vp = r.view_projection(f);
  const auto [tx, ty] = pixel_at(vp, {2.0, 3.25, 0.0}, W, H);
  EXPECT_LE(colour_distance(img, tx, ty, palette::trail), kTol) << pixel_str(img, tx, ty);
  const auto [hx, hy] = pixel_at(vp, {2.25, 1.25, 0.2}, W, H);
  EXPECT_LE(colour_distance(img, hx, hy, palette::lidar_hit), kTol) << pixel_str(img, hx, hy);
  const auto [mx, my] = pixel_at(vp, {1.25, 0.75, 0.2}, W, H);
  EXPECT_LE(colour_distance(img, mx, my, palette::lidar_hit), kTol) << pixel_str(img, mx, my);
  // No return: nothing drawn along +y.
  const auto [ux, uy] = pixel_at(vp, {1.25 + 0.2, 2.1, 0.0}, W, H);
  EXPECT_LE(colour_distance(img, ux, uy, shade(palette::ground, kUp)), kTol) << pixel_str(img, ux, uy);
}

TEST(Renderer, ChaseCameraPutsTheRobotLowInTheMiddle) {
  const auto world = test::render_room();
  Renderer r(world, box_robot(), opts(CameraKind::Chase));
  const Frame f = frame_at(2.25, 2.75, 0.0);
  const Image& img = r.render(f);
  const auto [x, y] = pixel_at(r.view_projection(f), {2.25, 2.75, 0.1}, W, H);
  EXPECT_NEAR(x, W / 2, 1);
  EXPECT_GT(y, H / 2);
  // The top face seen at an angle keeps its lit colour.
  EXPECT_LE(colour_distance(img, x, y, shade({0.9f, 0.1f, 0.1f}, kUp)), kTol) << pixel_str(img, x, y);
}

TEST(Renderer, ChaseCameraStaysOnThisSideOfTheWallBehind) {
  // Backed up to the border wall (its face at x = 0.5): the eye is pulled in front of it, so the
  // robot stays in view instead of behind the wall's far side.
  const auto world = test::render_room();
  Renderer r(world, box_robot(), opts(CameraKind::Chase));
  const Frame f = frame_at(0.75, 2.25, 0.0);
  const Image& img = r.render(f);
  const auto [x, y] = pixel_at(r.view_projection(f), {0.75, 2.25, 0.1}, W, H);
  ASSERT_TRUE(x >= 0 && x < W && y >= 0 && y < H);
  EXPECT_LE(colour_distance(img, x, y, shade({0.9f, 0.1f, 0.1f}, kUp)), kTol) << pixel_str(img, x, y);
  // The capped rig is the uncapped one shrunk about the robot: the robot's base stays on the same
  // pixel, and things beside it spread out (it is nearer).
  const Eigen::Matrix4f far = chase_camera(f.robot, W, H, 1.0), near = chase_camera(f.robot, W, H, 1.0, 0.3);
  EXPECT_NEAR((project(near, {0.75, 2.25, 0.0}, W, H) - project(far, {0.75, 2.25, 0.0}, W, H)).norm(), 0.0, 1e-3);
  const double w_far = (project(far, {0.75, 2.35, 0.0}, W, H) - project(far, {0.75, 2.15, 0.0}, W, H)).norm();
  const double w_near = (project(near, {0.75, 2.35, 0.0}, W, H) - project(near, {0.75, 2.15, 0.0}, W, H)).norm();
  EXPECT_NEAR(w_near / w_far, 1.1 / 0.3, 0.05 * 1.1 / 0.3);
}

// A film's frames share one trail (to_frames); each frame draws at most about kTrailBudget of its
// points however long the episode (drawn whole, render time grew with the square of the length),
// and up to the budget exactly the pixels of the trail given whole.
TEST(Renderer, AFramesTrailIsBoundedAndExactUpToItsBudget) {
  const auto world = test::render_room();
  Renderer shared(world, nullptr, opts()), whole(world, nullptr, opts());
  auto trail = std::make_shared<std::vector<Eigen::Vector2d>>();
  for (int i = 0; i < 60; ++i) trail->emplace_back(1.0 + 0.03 * i, 1.0 + 0.04 * i);
  for (std::size_t k : {1u, 2u, 17u, 60u}) {
    Frame a = frame_at(1.25, 1.25), b = a;
    a.shared_trail = trail;
    a.trail_count = k;
    b.trail.assign(trail->begin(), trail->begin() + static_cast<std::ptrdiff_t>(k));
    EXPECT_EQ(shared.render(a), whole.render(b)) << k;
    EXPECT_EQ(shared.trail_points(), k > 1 ? k : 0u);
  }
  auto longer = std::make_shared<std::vector<Eigen::Vector2d>>();
  for (int i = 0; i < 100000; ++i) longer->emplace_back(1.0 + 1e-5 * i, 1.0);
  Frame c = frame_at(1.25, 1.25);
  c.shared_trail = longer;
  c.trail_count = longer->size();
  shared.render(c);
  EXPECT_LE(shared.trail_points(), kTrailBudget + 1);
  EXPECT_GE(shared.trail_points(), kTrailBudget / 2);
}

TEST(Renderer, SameFramesGiveIdenticalImages) {
  const auto world = test::render_room();
  Renderer a(world, test::burger(), opts()), b(world, test::burger(), opts());
  Frame f = frame_at(1.3, 1.2, 0.4);
  f.trail = {{1.0, 1.0}, {1.3, 1.2}};
  f.text = "TRAIN 3  STEP 1/9";
  const Image ia = a.render(f);
  EXPECT_EQ(ia, b.render(f));
  EXPECT_EQ(ia, a.render(f));
  f.robot.yaw += 0.3;
  EXPECT_NE(ia, a.render(f));
}

TEST(Renderer, TheBurgerIsDrawnFromItsMeshes) {
  const auto world = test::render_room();
  Renderer with(world, test::burger(), opts()), without(world, nullptr, opts());
  EXPECT_GT(with.robot_triangles(), 100);
  const Frame f = frame_at(1.25, 1.25);
  const Image& img = with.render(f);
  // The Burger is dark grey from above (its lidar and plates), unlike the ground around it.
  const auto [x, y] = pixel_at(with.view_projection(f), {1.25 - 0.03, 1.25, 0.2}, W, H);
  const std::uint8_t* p = img.at(x, y);
  EXPECT_LT(p[0], 120) << pixel_str(img, x, y);
  EXPECT_LE(colour_distance(img, x, y - 8, shade(palette::ground, kUp)), kTol) << pixel_str(img, x, y - 8);
}

TEST(Renderer, UnknownCellsAreBlockedButDrawnApartAndLeftOutOfTheTopView) {
  // A map_server map, 12 x 8 cells of 0.5 m: an unknown band two cells wide all around, inside it
  // an occupied ring around free space.
  const auto d = test::temp_dir();
  std::string pgm = "P2\n12 8\n255\n";
  for (int r = 0; r < 8; ++r) {
    for (int x = 0; x < 12; ++x) {
      const int y = 7 - r;
      const bool unknown = x < 2 || x > 9 || y < 2 || y > 5, wall = !unknown && (x == 2 || x == 9 || y == 2 || y == 5);
      pgm += std::to_string(unknown ? 205 : wall ? 0 : 254) + " ";
    }
    pgm += "\n";
  }
  test::write(d / "m.pgm", pgm);
  test::write(d / "m.yaml", "image: m.pgm\nresolution: 0.5\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\n"
                            "free_thresh: 0.196\n");
  const auto world = load_world(test::write(d / "w.yaml", "map: m.yaml\nstart: {cell: [4, 3]}\ngoal: {cell: [7, 4]}\n"));
  Renderer r(world, nullptr, opts());
  const Frame f = frame_at(2.25, 1.75);
  const Image& img = r.render(f);
  const Eigen::Matrix4f vp = r.view_projection(f);
  const auto [wx, wy] = pixel_at(vp, {1.25, 2.3, 0.5}, W, H);  // occupied cell (2, 4)
  EXPECT_LE(colour_distance(img, wx, wy, shade(palette::wall, kUp)), kTol) << pixel_str(img, wx, wy);
  const auto [ux, uy] = pixel_at(vp, {2.3, 0.75, 0.5}, W, H);  // unknown cell (4, 1)
  ASSERT_TRUE(ux >= 0 && ux < W && uy >= 0 && uy < H);
  EXPECT_LE(colour_distance(img, ux, uy, shade(palette::unknown, kUp)), kTol) << pixel_str(img, ux, uy);
  // The view fits the known 8 x 4 cells (4 m x 2 m), not the 6 m x 4 m map.
  const double px_per_m = (project(vp, {1, 0, 0}, W, H) - project(vp, {0, 0, 0}, W, H)).norm();
  EXPECT_NEAR(px_per_m, W / (4.0 * 1.02), 1.0);
}

TEST(Renderer, OddOrTinySizesAreInputErrors) {
  const auto world = test::render_room();
  RenderOptions o = opts();
  o.width = 321;
  EXPECT_THROW(Renderer(world, nullptr, o), InputError);
  o.width = 0;
  EXPECT_THROW(Renderer(world, nullptr, o), InputError);
}

}  // namespace
}  // namespace rlnav
