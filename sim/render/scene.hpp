#pragma once
// What the renderer draws, without OpenGL: the frame description, triangle meshes of boxes,
// cylinders and URDF meshes, the colours, the lighting formula and the cameras. Tests use the
// same functions to know where and in which colour a thing must appear.
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <memory>
#include <cmath>
#include <string>
#include <vector>

#include "sim/physics/obstacle_path.hpp"
#include "sim/robot/mesh.hpp"
#include "sim/world/grid_map.hpp"

namespace rlnav {

// One image's worth of state.
struct LidarView {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  // sensor position, world frame
  double yaw = 0.0;                                  // sensor heading
  double angle_min = 0.0, angle_increment = 0.0;
  std::vector<float> ranges;                         // +inf / 0: no return (not drawn)
};
struct Frame {
  PlanarPose robot;
  std::vector<PlanarPose> obstacles;
  std::vector<Eigen::Vector2d> trail;  // robot positions so far (metres), or, when shared_trail is set,
  // the first trail_count points of one trail shared by all frames of an episode (to_frames): a
  // long episode's frames then hold its trail once instead of once per frame (memory n, not n^2).
  std::shared_ptr<const std::vector<Eigen::Vector2d>> shared_trail;
  std::size_t trail_count = 0;
  std::size_t trail_size() const { return shared_trail ? std::min(trail_count, shared_trail->size()) : trail.size(); }
  bool has_lidar = false;
  LidarView lidar;
  std::string text;                    // overlay at the top left; empty: none
};

enum class CameraKind { Top, Chase };

namespace palette {
const Eigen::Vector3f background{0.16f, 0.18f, 0.21f};  // outside the map
const Eigen::Vector3f ground{0.88f, 0.88f, 0.85f};
const Eigen::Vector3f grid_line{0.70f, 0.70f, 0.68f};
const Eigen::Vector3f wall{0.58f, 0.40f, 0.28f};
const Eigen::Vector3f unknown{0.40f, 0.41f, 0.44f};  // unknown cells: blocked like walls, drawn apart
const Eigen::Vector3f obstacle{0.95f, 0.55f, 0.08f};
const Eigen::Vector3f goal{0.16f, 0.72f, 0.28f};
const Eigen::Vector3f trail{0.85f, 0.12f, 0.45f};
const Eigen::Vector3f token{0.16f, 0.38f, 0.88f};        // the grid tier's robot
const Eigen::Vector3f token_nose{0.95f, 0.95f, 0.95f};
const Eigen::Vector3f lidar_beam{0.10f, 0.78f, 0.90f};
const Eigen::Vector3f lidar_hit{0.05f, 0.40f, 0.55f};
}  // namespace palette

// Diffuse light from above and slightly behind-left plus ambient: rgb * (a + (1 - a) max(0, n.l)).
const Eigen::Vector3f kLightDir = Eigen::Vector3f(0.35f, 0.55f, 1.0f).normalized();
constexpr float kAmbient = 0.45f;
Eigen::Vector3f shade(const Eigen::Vector3f& rgb, const Eigen::Vector3f& normal);
// 0..1 colour to the 8-bit value the framebuffer stores.
std::array<int, 3> to_rgb8(const Eigen::Vector3f& c);

// Triangle soup with per-vertex normals, ready for a vertex buffer.
struct MeshData {
  std::vector<float> pos, nrm;  // xyz per vertex, three vertices per triangle
  int vertices() const { return static_cast<int>(pos.size() / 3); }
  void add_triangle(const Eigen::Vector3f& a, const Eigen::Vector3f& b, const Eigen::Vector3f& c, const Eigen::Vector3f& n);
  void add_vertex(const Eigen::Vector3f& p, const Eigen::Vector3f& n);
};
// Centred; without_bottom leaves out the -z face (never seen on the ground, and costly to shade).
void add_box(MeshData& m, const Eigen::Isometry3f& X, const Eigen::Vector3f& size, bool without_bottom = false);
void add_cylinder(MeshData& m, const Eigen::Isometry3f& X, float radius, float length, int segments = 24);  // along z, centred
void add_sphere(MeshData& m, const Eigen::Isometry3f& X, float radius, int segments = 16);
void add_trimesh(MeshData& m, const Eigen::Isometry3f& X, const TriMesh& mesh);
// A flat quad strip on the ground plane along a polyline, `width` wide, at height z.
void add_ribbon(MeshData& m, const std::vector<Eigen::Vector2d>& points, float width, float z);

// The points of a trail's first k that a frame draws: all of them up to `budget`, else the last
// budget/2 and, before them, every s-th with s the least power of two that keeps those within
// budget/2 as well (indices multiple of s, so the old part stays still between doublings). A
// frame's trail costs at most about `budget` points however long the episode: drawn whole, a
// 12,000-frame film took 45 s, quadratic in its length.
inline constexpr std::size_t kTrailBudget = 2048;
std::vector<Eigen::Vector2d> visible_trail(const Eigen::Vector2d* points, std::size_t k, std::size_t budget = kTrailBudget);

// Cameras: column-vector view-projection matrices to OpenGL clip space.
// Top: orthographic, straight down, the map's known part (the bounding box of its free and
// occupied cells; all of it when nothing is known) plus a small margin fitted to the image with
// square pixels; +x to the right, +y up. A map_server map's unknown border is left out.
Eigen::Matrix4f top_camera(const GridMap& map, int width, int height, double max_z);
// Chase: perspective, behind and above the robot looking ahead; `scale` multiplies the
// distances. `max_back` caps how far behind the robot the eye may be (the free space there, so
// walls never come between the camera and the robot): the rig then shrinks about the robot,
// down to 0.15 of its size, keeping the robot where it is in the picture.
Eigen::Matrix4f chase_camera(const PlanarPose& robot, int width, int height, double scale, double max_back = INFINITY);
// Pixel (column, row; row 0 at the top; pixel centres at +0.5) where a world point lands.
Eigen::Vector2d project(const Eigen::Matrix4f& view_projection, const Eigen::Vector3d& p, int width, int height);


}  // namespace rlnav
