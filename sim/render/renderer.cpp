#include "sim/render/renderer.hpp"

#include "sim/render/gl.hpp"

#include <cmath>
#include <stdexcept>

#include "core/error.hpp"
#include "sim/physics/wall_boxes.hpp"
#include "sim/render/text.hpp"

namespace rlnav {

namespace {

const char* kVertexShader = R"(#version 330 core
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec3 a_nrm;
uniform mat4 u_vp;
uniform mat4 u_model;
uniform mat3 u_nmat;
out vec3 v_nrm;
void main() {
  gl_Position = u_vp * (u_model * vec4(a_pos, 1.0));
  v_nrm = u_nmat * a_nrm;
}
)";

// The same formula as shade() in scene.cpp.
const char* kFragmentShader = R"(#version 330 core
in vec3 v_nrm;
uniform vec3 u_color;
uniform int u_lit;
uniform vec3 u_light;
uniform float u_ambient;
out vec4 o_color;
void main() {
  vec3 c = u_color;
  if (u_lit != 0) c *= u_ambient + (1.0 - u_ambient) * max(dot(normalize(v_nrm), u_light), 0.0);
  o_color = vec4(c, 1.0);
}
)";

GLuint compile(GLenum type, const char* src) {
  const GLuint s = glCreateShader(type);
  glShaderSource(s, 1, &src, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048];
    glGetShaderInfoLog(s, sizeof log, nullptr, log);
    throw std::runtime_error(std::string("shader compilation failed: ") + log);
  }
  return s;
}

struct Part {
  GLint first = 0;
  GLsizei count = 0;
  Eigen::Vector3f color;
  bool lit = true;
  GLenum mode = GL_TRIANGLES;
};

// One vertex buffer (positions then normals, interleaved) and the draws that use it.
struct Batch {
  GLuint vao = 0, vbo = 0;
  std::vector<Part> parts;
  MeshData data;

  void begin_part(const Eigen::Vector3f& color, bool lit, GLenum mode = GL_TRIANGLES) {
    parts.push_back({data.vertices(), 0, color, lit, mode});
  }
  void end_part() { parts.back().count = data.vertices() - parts.back().first; }
  void upload(bool dynamic) {
    if (!vao) {
      glGenVertexArrays(1, &vao);
      glGenBuffers(1, &vbo);
    }
    std::vector<float> inter(data.pos.size() * 2);
    for (std::size_t v = 0; v < data.pos.size() / 3; ++v)
      for (int k = 0; k < 3; ++k) {
        inter[v * 6 + k] = data.pos[v * 3 + k];
        inter[v * 6 + 3 + k] = data.nrm[v * 3 + k];
      }
    glBindVertexArray(vao);
    glBindBuffer(GL_ARRAY_BUFFER, vbo);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(inter.size() * sizeof(float)), inter.data(),
                 dynamic ? GL_STREAM_DRAW : GL_STATIC_DRAW);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), nullptr);
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), reinterpret_cast<void*>(3 * sizeof(float)));
  }
  void clear() {
    parts.clear();
    data = {};
  }
  void release() {
    if (vao) {
      glDeleteBuffers(1, &vbo);
      glDeleteVertexArrays(1, &vao);
    }
  }
};

Eigen::Isometry3f to_f(const Eigen::Isometry3d& X) { return X.cast<float>(); }

// A shape's triangles in the robot's root frame; false when it has nothing to draw.
bool add_shape(MeshData& m, const Eigen::Isometry3d& X_RL, const Shape& s) {
  const Eigen::Isometry3f X = to_f(X_RL * s.X_LG);
  const Geometry& g = s.geometry;
  switch (g.type) {
    case Geometry::Type::Box: add_box(m, X, g.size.cast<float>()); return true;
    case Geometry::Type::Cylinder:
      add_cylinder(m, X, static_cast<float>(g.radius), static_cast<float>(g.length));
      return true;
    case Geometry::Type::Sphere: add_sphere(m, X, static_cast<float>(g.radius)); return true;
    case Geometry::Type::Mesh:
      if (!g.mesh) return false;
      add_trimesh(m, X, *g.mesh);
      return true;
  }
  return false;
}

const World& checked(const std::shared_ptr<const World>& w) {
  RLNAV_CHECK(w);
  return *w;
}

}  // namespace

void check_frame_size(int width, int height) {
  if (width < 2 || height < 2 || width % 2 || height % 2 || width > 8192 || height > 8192)
    throw InputError("image size " + std::to_string(width) + "x" + std::to_string(height) +
                     ": width and height must be even and in 2..8192 (H.264 in yuv420p needs even sizes)");
}

struct Renderer::Gl {
  GLuint program = 0;
  GLint u_vp = -1, u_model = -1, u_nmat = -1, u_color = -1, u_lit = -1, u_light = -1, u_ambient = -1;
  Batch scene, robot, obstacle, dynamic;
  int robot_triangles = 0;
  std::size_t trail_points = 0;  // drawn by the last frame

  void set_model(const Eigen::Matrix4f& M) {
    glUniformMatrix4fv(u_model, 1, GL_FALSE, M.data());
    const Eigen::Matrix3f N = M.topLeftCorner<3, 3>().inverse().transpose();
    glUniformMatrix3fv(u_nmat, 1, GL_FALSE, N.data());
  }
  void draw(const Batch& b) {
    glBindVertexArray(b.vao);
    for (const Part& p : b.parts) {
      if (p.count == 0) continue;
      glUniform3fv(u_color, 1, p.color.data());
      glUniform1i(u_lit, p.lit ? 1 : 0);
      glDrawArrays(p.mode, p.first, p.count);
    }
  }
};

Renderer::Renderer(std::shared_ptr<const World> world, std::shared_ptr<const RobotModel> robot, RenderOptions opt,
                   std::unique_ptr<GlContext> ctx)
    : world_(std::move(world)),
      robot_(std::move(robot)),
      opt_(opt),
      ctx_(std::move(ctx)),
      gl_(std::make_unique<Gl>()),
      walls_(checked(world_).map) {
  check_frame_size(opt_.width, opt_.height);
  if (!ctx_) ctx_ = make_osmesa_context(opt_.width, opt_.height);
  RLNAV_CHECK(ctx_->width() == opt_.width && ctx_->height() == opt_.height);
  ctx_->make_current();
  const GridMap& map = world_->map;
  const float res = static_cast<float>(map.resolution);

  Gl& g = *gl_;
  g.program = glCreateProgram();
  const GLuint vs = compile(GL_VERTEX_SHADER, kVertexShader), fs = compile(GL_FRAGMENT_SHADER, kFragmentShader);
  glAttachShader(g.program, vs);
  glAttachShader(g.program, fs);
  glLinkProgram(g.program);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = 0;
  glGetProgramiv(g.program, GL_LINK_STATUS, &ok);
  if (!ok) throw std::runtime_error("shader program failed to link");
  g.u_vp = glGetUniformLocation(g.program, "u_vp");
  g.u_model = glGetUniformLocation(g.program, "u_model");
  g.u_nmat = glGetUniformLocation(g.program, "u_nmat");
  g.u_color = glGetUniformLocation(g.program, "u_color");
  g.u_lit = glGetUniformLocation(g.program, "u_lit");
  g.u_light = glGetUniformLocation(g.program, "u_light");
  g.u_ambient = glGetUniformLocation(g.program, "u_ambient");

  // The static scene, in world coordinates.
  const float x0 = static_cast<float>(map.origin_x), y0 = static_cast<float>(map.origin_y);
  const float mw = static_cast<float>(map.width) * res, mh = static_cast<float>(map.height) * res;
  Batch& s = g.scene;
  // Top faces and nearer things first: early depth rejection then skips most hidden fragments.
  const Eigen::Vector3f up = Eigen::Vector3f::UnitZ();
  // Grid lines every cell on small maps, else about every metre (a whole number of cells).
  const int every = map.width <= 100 && map.height <= 100 ? 1 : std::max(1, static_cast<int>(std::lround(1.0 / map.resolution)));
  s.begin_part(palette::grid_line, false, GL_LINES);
  for (int i = 0; i <= map.width; i += every) {
    const float x = x0 + static_cast<float>(i) * res;
    s.data.add_vertex({x, y0, 0.002f}, up);
    s.data.add_vertex({x, y0 + mh, 0.002f}, up);
  }
  for (int j = 0; j <= map.height; j += every) {
    const float y = y0 + static_cast<float>(j) * res;
    s.data.add_vertex({x0, y, 0.002f}, up);
    s.data.add_vertex({x0 + mw, y, 0.002f}, up);
  }
  s.end_part();
  const float wh = static_cast<float>(world_->wall_height);
  // Occupied and unknown cells are both blocked (the physics tier's boxes cover both); they are
  // drawn in two colours so a map_server map's unexplored part does not pass for walls.
  GridMap unknown_only = map;
  for (Cell& c : unknown_only.cells) c = c == Cell::Unknown ? Cell::Occupied : Cell::Free;
  for (const auto& [cells, colour] : {std::pair{merge_blocked_cells(map, false), palette::wall},
                                      std::pair{merge_blocked_cells(unknown_only, false), palette::unknown}}) {
    s.begin_part(colour, true);
    for (const CellRect& r : cells) {
      const float w = static_cast<float>(r.width) * res, h = static_cast<float>(r.height) * res;
      add_box(s.data,
              Eigen::Isometry3f(Eigen::Translation3f(x0 + static_cast<float>(r.x) * res + w / 2,
                                                     y0 + static_cast<float>(r.y) * res + h / 2, wh / 2)),
              {w, h, wh}, true);
    }
    s.end_part();
  }
  const float gx = static_cast<float>(map.center_x(world_->goal.x)), gy = static_cast<float>(map.center_y(world_->goal.y));
  const float gr = static_cast<float>(world_->goal_radius);
  s.begin_part(palette::goal, true);
  add_cylinder(s.data, Eigen::Isometry3f(Eigen::Translation3f(gx, gy, 0.003f)), gr, 0.006f, 32);
  const float pole = std::max(0.3f, 1.2f * res);
  add_cylinder(s.data, Eigen::Isometry3f(Eigen::Translation3f(gx, gy, pole / 2)), 0.06f * gr + 0.005f, pole, 12);
  s.end_part();
  s.begin_part(palette::ground, true);
  s.data.add_triangle({x0, y0, 0}, {x0 + mw, y0, 0}, {x0 + mw, y0 + mh, 0}, up);
  s.data.add_triangle({x0, y0, 0}, {x0 + mw, y0 + mh, 0}, {x0, y0 + mh, 0}, up);
  s.end_part();
  s.upload(false);
  double max_z = std::max({static_cast<double>(wh), static_cast<double>(pole), 0.5});

  // The robot, in its root frame.
  Batch& rb = g.robot;
  if (robot_) {
    for (const RobotLink& link : robot_->links) {
      const auto it = robot_->X_RL.find(link.name);
      RLNAV_CHECK(it != robot_->X_RL.end());
      bool missing = false;
      for (const Shape& sh : link.visual) missing |= sh.geometry.type == Geometry::Type::Mesh && !sh.geometry.mesh;
      const Eigen::Vector3f fallback = link.visual.empty() ? Eigen::Vector3f(0.6f, 0.6f, 0.6f) : link.visual.front().rgba.head<3>();
      for (const Shape& sh : missing ? link.collision : link.visual) {
        rb.begin_part(missing ? fallback : Eigen::Vector3f(sh.rgba.head<3>()), true);
        add_shape(rb.data, it->second, sh);
        rb.end_part();
      }
    }
  } else {
    const float r = 0.35f * res, h = 0.4f * res;
    rb.begin_part(palette::token, true);
    add_cylinder(rb.data, Eigen::Isometry3f(Eigen::Translation3f(0, 0, h / 2)), r, h, 32);
    rb.end_part();
    rb.begin_part(palette::token_nose, true);
    add_box(rb.data, Eigen::Isometry3f(Eigen::Translation3f(0.62f * r, 0, h + 0.01f * res)), {0.6f * r, 0.25f * r, 0.02f * res});
    rb.end_part();
  }
  double footprint = 0;
  for (std::size_t i = 0; i + 2 < rb.data.pos.size(); i += 3) {
    max_z = std::max(max_z, static_cast<double>(rb.data.pos[i + 2]));
    footprint = std::max(footprint, std::hypot(static_cast<double>(rb.data.pos[i]), static_cast<double>(rb.data.pos[i + 1])));
  }
  g.robot_triangles = rb.data.vertices() / 3;
  rb.upload(false);

  g.obstacle.begin_part(palette::obstacle, true);
  add_cylinder(g.obstacle.data, Eigen::Isometry3f(Eigen::Translation3f(0, 0, 0.5f)), 1.0f, 1.0f, 32);
  g.obstacle.end_part();
  g.obstacle.upload(false);
  for (const auto& d : world_->dynamic_obstacles) max_z = std::max(max_z, d.height);
  // The top view never moves (and fitting it scans the whole map): made once.
  top_vp_ = top_camera(map, opt_.width, opt_.height, max_z);
  // Grid worlds are seen a few cells around the token; a physics robot from about five radii.
  chase_scale_ = robot_ ? std::max(0.5, 5.0 * footprint) : std::max(1.0, 4.0 * map.resolution);

  glUseProgram(g.program);
  glUniform3fv(g.u_light, 1, kLightDir.data());
  glUniform1f(g.u_ambient, kAmbient);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  glDisable(GL_CULL_FACE);  // URDF meshes do not promise a winding
  glViewport(0, 0, opt_.width, opt_.height);
  image_ = Image(opt_.width, opt_.height);
}

Renderer::~Renderer() {
  if (ctx_ && gl_) {
    ctx_->make_current();
    for (Batch* b : {&gl_->scene, &gl_->robot, &gl_->obstacle, &gl_->dynamic}) b->release();
    if (gl_->program) glDeleteProgram(gl_->program);
  }
}

int Renderer::robot_triangles() const { return gl_->robot_triangles; }
std::size_t Renderer::trail_points() const { return gl_->trail_points; }

double Renderer::chase_room(const PlanarPose& p) const {
  const double d = walls_.cast_walls(p.x, p.y, -std::cos(p.yaw), -std::sin(p.yaw), 10.0 * chase_scale_);
  return std::isfinite(d) ? std::max(0.0, d - 0.05 * chase_scale_) : INFINITY;
}

Eigen::Matrix4f Renderer::view_projection(const Frame& f) const {
  return opt_.camera == CameraKind::Top ? top_vp_
                                        : chase_camera(f.robot, opt_.width, opt_.height, chase_scale_, chase_room(f.robot));
}

const Image& Renderer::render(const Frame& f) {
  ctx_->make_current();
  Gl& g = *gl_;
  glClearColor(palette::background.x(), palette::background.y(), palette::background.z(), 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  const Eigen::Matrix4f vp = view_projection(f);
  glUniformMatrix4fv(g.u_vp, 1, GL_FALSE, vp.data());

  g.set_model(planar_to_3d(f.robot).cast<float>().matrix());
  g.draw(g.robot);
  for (std::size_t i = 0; i < f.obstacles.size() && i < world_->dynamic_obstacles.size(); ++i) {
    const auto& spec = world_->dynamic_obstacles[i];
    Eigen::Affine3f M = Eigen::Affine3f::Identity();
    M.translate(Eigen::Vector3f(static_cast<float>(f.obstacles[i].x), static_cast<float>(f.obstacles[i].y), 0));
    M.scale(Eigen::Vector3f(static_cast<float>(spec.radius), static_cast<float>(spec.radius), static_cast<float>(spec.height)));
    g.set_model(M.matrix());
    g.draw(g.obstacle);
  }
  g.set_model(Eigen::Matrix4f::Identity());
  g.draw(g.scene);

  Batch& d = g.dynamic;
  d.clear();
  const float res = static_cast<float>(world_->map.resolution), trail_w = std::max(0.02f, 0.12f * res);
  g.trail_points = 0;
  if (f.trail_size() > 1) {
    // At most about kTrailBudget points a frame, however long the episode (visible_trail).
    const std::vector<Eigen::Vector2d> t =
        visible_trail(f.shared_trail ? f.shared_trail->data() : f.trail.data(), f.trail_size());
    g.trail_points = t.size();
    d.begin_part(palette::trail, false);
    add_ribbon(d.data, t, trail_w, 0.008f);
    d.end_part();
  }
  if (f.has_lidar && !f.lidar.ranges.empty()) {
    const LidarView& l = f.lidar;
    const std::size_t n = l.ranges.size(), stride = std::max<std::size_t>(1, n / 60);
    std::vector<Eigen::Vector3f> hits;
    for (std::size_t i = 0; i < n; ++i) {
      const double r = l.ranges[i];
      if (!std::isfinite(r) || r <= 0) continue;
      const double a = l.yaw + l.angle_min + static_cast<double>(i) * l.angle_increment;
      hits.push_back((l.origin + r * Eigen::Vector3d(std::cos(a), std::sin(a), 0)).cast<float>());
    }
    const Eigen::Vector3f up = Eigen::Vector3f::UnitZ(), o = l.origin.cast<float>();
    d.begin_part(palette::lidar_beam, false, GL_LINES);
    for (std::size_t i = 0; i < hits.size(); i += stride) {
      d.data.add_vertex(o, up);
      d.data.add_vertex(hits[i], up);
    }
    d.end_part();
    d.begin_part(palette::lidar_hit, false);
    const float h = std::max(0.012f, 0.06f * res);
    for (const auto& p : hits) add_box(d.data, Eigen::Isometry3f(Eigen::Translation3f(p)), {h, h, h});
    d.end_part();
  }
  if (!d.parts.empty()) {
    d.upload(true);
    g.set_model(Eigen::Matrix4f::Identity());
    g.draw(d);
  }
  ctx_->read_rgb(image_);
  if (!f.text.empty()) draw_text(image_, 6, 6, f.text, opt_.width >= 480 ? 2 : 1);
  return image_;
}

}  // namespace rlnav
