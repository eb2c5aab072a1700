#pragma once
// Off-screen pictures of a world (docs/simulation.md#rendering): ground with a grid, walls extruded from
// the map's blocked cells (the physics tier's boxes), the robot from its URDF visuals (or a
// token on the grid tier), moving obstacles, the goal, the trail and optionally the lidar.
#include <memory>

#include "sim/render/gl_context.hpp"
#include "sim/render/image.hpp"
#include "sim/render/scene.hpp"
#include "sim/robot/robot_model.hpp"
#include "sim/sensors/raycast.hpp"
#include "sim/world/world.hpp"

namespace rlnav {

struct RenderOptions {
  int width = 640, height = 480;
  CameraKind camera = CameraKind::Top;
};

// InputError unless both are even and in 2..8192 (H.264 in yuv420p needs even sizes).
void check_frame_size(int width, int height);

class Renderer {
 public:
  // robot null: the grid tier's token (a disc with a nose showing the heading). ctx null: an
  // OSMesa context of the options' size.
  Renderer(std::shared_ptr<const World> world, std::shared_ptr<const RobotModel> robot, RenderOptions opt,
           std::unique_ptr<GlContext> ctx = nullptr);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // The frame's image; valid until the next call.
  const Image& render(const Frame& f);
  Eigen::Matrix4f view_projection(const Frame& f) const;
  int width() const { return opt_.width; }
  int height() const { return opt_.height; }
  const RenderOptions& options() const { return opt_; }
  std::string gl_description() const { return ctx_->description(); }
  // Robot triangles and draw calls per frame, for the benchmark's context.
  int robot_triangles() const;
  // The trail points the last frame drew (at most about kTrailBudget).
  std::size_t trail_points() const;

 private:
  struct Gl;
  double chase_room(const PlanarPose& p) const;
  std::shared_ptr<const World> world_;
  std::shared_ptr<const RobotModel> robot_;
  RenderOptions opt_;
  std::unique_ptr<GlContext> ctx_;
  std::unique_ptr<Gl> gl_;
  Image image_;
  Eigen::Matrix4f top_vp_ = Eigen::Matrix4f::Identity();
  double chase_scale_ = 1.0;
  Raycaster2D walls_;  // keeps the chase camera in front of walls
};

}  // namespace rlnav
