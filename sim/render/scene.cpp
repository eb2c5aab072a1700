#include "sim/render/scene.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"

namespace rlnav {

Eigen::Vector3f shade(const Eigen::Vector3f& rgb, const Eigen::Vector3f& normal) {
  const float d = std::max(0.0f, normal.normalized().dot(kLightDir));
  return rgb * (kAmbient + (1.0f - kAmbient) * d);
}

std::array<int, 3> to_rgb8(const Eigen::Vector3f& c) {
  std::array<int, 3> v{};
  for (int i = 0; i < 3; ++i) v[i] = static_cast<int>(std::lround(std::clamp(c[i], 0.0f, 1.0f) * 255.0f));
  return v;
}

void MeshData::add_vertex(const Eigen::Vector3f& p, const Eigen::Vector3f& n) {
  pos.insert(pos.end(), {p.x(), p.y(), p.z()});
  nrm.insert(nrm.end(), {n.x(), n.y(), n.z()});
}

void MeshData::add_triangle(const Eigen::Vector3f& a, const Eigen::Vector3f& b, const Eigen::Vector3f& c,
                            const Eigen::Vector3f& n) {
  add_vertex(a, n);
  add_vertex(b, n);
  add_vertex(c, n);
}

void add_box(MeshData& m, const Eigen::Isometry3f& X, const Eigen::Vector3f& size, bool without_bottom) {
  const Eigen::Vector3f h = size / 2;
  const Eigen::Matrix3f R = X.linear();
  for (int axis = 0; axis < 3; ++axis)
    for (float s : {-1.0f, 1.0f}) {
      if (without_bottom && axis == 2 && s < 0) continue;
      Eigen::Vector3f n = Eigen::Vector3f::Zero();
      n[axis] = s;
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      Eigen::Vector3f c[4];
      const float us[4] = {-1, 1, 1, -1}, vs[4] = {-1, -1, 1, 1};
      for (int k = 0; k < 4; ++k) {
        Eigen::Vector3f p;
        p[axis] = s * h[axis];
        p[u] = us[k] * h[u];
        p[v] = vs[k] * h[v];
        c[k] = X * p;
      }
      const Eigen::Vector3f nw = R * n;
      m.add_triangle(c[0], c[1], c[2], nw);
      m.add_triangle(c[0], c[2], c[3], nw);
    }
}

void add_cylinder(MeshData& m, const Eigen::Isometry3f& X, float radius, float length, int segments) {
  RLNAV_CHECK(segments >= 3);
  const Eigen::Matrix3f R = X.linear();
  const float hz = length / 2;
  for (int i = 0; i < segments; ++i) {
    const float a0 = 2.0f * static_cast<float>(M_PI) * static_cast<float>(i) / static_cast<float>(segments);
    const float a1 = 2.0f * static_cast<float>(M_PI) * static_cast<float>(i + 1) / static_cast<float>(segments);
    const Eigen::Vector3f d0(std::cos(a0), std::sin(a0), 0), d1(std::cos(a1), std::sin(a1), 0);
    const Eigen::Vector3f b0 = X * Eigen::Vector3f(radius * d0.x(), radius * d0.y(), -hz),
                          b1 = X * Eigen::Vector3f(radius * d1.x(), radius * d1.y(), -hz),
                          t0 = X * Eigen::Vector3f(radius * d0.x(), radius * d0.y(), hz),
                          t1 = X * Eigen::Vector3f(radius * d1.x(), radius * d1.y(), hz);
    const Eigen::Vector3f n0 = R * d0, n1 = R * d1;
    m.add_vertex(b0, n0);
    m.add_vertex(b1, n1);
    m.add_vertex(t1, n1);
    m.add_vertex(b0, n0);
    m.add_vertex(t1, n1);
    m.add_vertex(t0, n0);
    const Eigen::Vector3f up = R * Eigen::Vector3f::UnitZ();
    m.add_triangle(X * Eigen::Vector3f(0, 0, hz), t0, t1, up);
    m.add_triangle(X * Eigen::Vector3f(0, 0, -hz), b1, b0, -up);
  }
}

void add_sphere(MeshData& m, const Eigen::Isometry3f& X, float radius, int segments) {
  const Eigen::Matrix3f R = X.linear();
  auto dir = [&](int i, int j) {
    const float th = static_cast<float>(M_PI) * static_cast<float>(j) / static_cast<float>(segments);
    const float ph = 2.0f * static_cast<float>(M_PI) * static_cast<float>(i) / static_cast<float>(segments);
    return Eigen::Vector3f(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th));
  };
  for (int j = 0; j < segments; ++j)
    for (int i = 0; i < segments; ++i) {
      const Eigen::Vector3f a = dir(i, j), b = dir(i + 1, j), c = dir(i + 1, j + 1), d = dir(i, j + 1);
      for (const Eigen::Vector3f& p : {a, b, c, a, c, d}) m.add_vertex(X * (radius * p), R * p);
    }
}

void add_trimesh(MeshData& m, const Eigen::Isometry3f& X, const TriMesh& mesh) {
  const Eigen::Matrix3f R = X.linear();
  const bool normals = mesh.normals.size() == mesh.vertices.size();
  for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
    const auto& v = mesh.vertices;
    const Eigen::Vector3f a = v[mesh.indices[t]], b = v[mesh.indices[t + 1]], c = v[mesh.indices[t + 2]];
    const Eigen::Vector3f face = (b - a).cross(c - a).normalized();
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t i = mesh.indices[t + static_cast<std::size_t>(k)];
      m.add_vertex(X * v[i], R * (normals ? mesh.normals[i] : face));
    }
  }
}

void add_ribbon(MeshData& m, const std::vector<Eigen::Vector2d>& points, float width, float z) {
  const Eigen::Vector3f up = Eigen::Vector3f::UnitZ();
  const float h = width / 2;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3f p(static_cast<float>(points[i].x()), static_cast<float>(points[i].y()), z);
    // A square at every point hides the gaps between segments at the corners.
    m.add_triangle(p + Eigen::Vector3f(-h, -h, 0), p + Eigen::Vector3f(h, -h, 0), p + Eigen::Vector3f(h, h, 0), up);
    m.add_triangle(p + Eigen::Vector3f(-h, -h, 0), p + Eigen::Vector3f(h, h, 0), p + Eigen::Vector3f(-h, h, 0), up);
    if (i > 0) {
      const Eigen::Vector3f q(static_cast<float>(points[i - 1].x()), static_cast<float>(points[i - 1].y()), z);
      Eigen::Vector3f d = p - q;
      if (d.norm() >= 1e-6f) {
        d.normalize();
        const Eigen::Vector3f s(-d.y() * h, d.x() * h, 0);
        m.add_triangle(q - s, p - s, p + s, up);
        m.add_triangle(q - s, p + s, q + s, up);
      }
    }
  }
}

std::vector<Eigen::Vector2d> visible_trail(const Eigen::Vector2d* points, std::size_t k, std::size_t budget) {
  RLNAV_CHECK(budget >= 2);
  if (k <= budget) return std::vector<Eigen::Vector2d>(points, points + k);
  const std::size_t recent = budget / 2, old = k - recent;
  std::size_t stride = 1;
  while ((old + stride - 1) / stride > budget - recent) stride *= 2;
  std::vector<Eigen::Vector2d> out;
  out.reserve(budget + 1);
  for (std::size_t i = 0; i < old; i += stride) out.push_back(points[i]);
  out.insert(out.end(), points + old, points + k);
  return out;
}

Eigen::Matrix4f top_camera(const GridMap& map, int width, int height, double max_z) {
  const double margin = 0.02;
  int x0 = map.width, y0 = map.height, x1 = -1, y1 = -1;
  for (int y = 0; y < map.height; ++y)
    for (int x = 0; x < map.width; ++x)
      if (map.at(x, y) != Cell::Unknown) {
        x0 = std::min(x0, x);
        y0 = std::min(y0, y);
        x1 = std::max(x1, x);
        y1 = std::max(y1, y);
      }
  if (x1 < 0) {
    x0 = y0 = 0;
    x1 = map.width - 1;
    y1 = map.height - 1;
  }
  const double mw = (x1 - x0 + 1) * map.resolution, mh = (y1 - y0 + 1) * map.resolution;
  const double cx = map.origin_x + x0 * map.resolution + mw / 2, cy = map.origin_y + y0 * map.resolution + mh / 2;
  // Half extents that keep pixels square and show the whole map.
  const double aspect = static_cast<double>(width) / height;
  double hw = mw / 2 * (1 + margin), hh = mh / 2 * (1 + margin);
  if (hw / hh < aspect) hw = hh * aspect;
  else hh = hw / aspect;
  const double z0 = -1.0, z1 = max_z + 1.0, zc = (z0 + z1) / 2, zr = (z1 - z0) / 2;
  Eigen::Matrix4d P = Eigen::Matrix4d::Zero();
  P(0, 0) = 1 / hw;
  P(0, 3) = -cx / hw;
  P(1, 1) = 1 / hh;
  P(1, 3) = -cy / hh;
  P(2, 2) = -1 / zr;  // higher is nearer
  P(2, 3) = zc / zr;
  P(3, 3) = 1;
  return P.cast<float>();
}

Eigen::Matrix4f chase_camera(const PlanarPose& robot, int width, int height, double scale, double max_back) {
  const Eigen::Vector3d fwd(std::cos(robot.yaw), std::sin(robot.yaw), 0);
  const Eigen::Vector3d base(robot.x, robot.y, 0);
  // With a wall close behind, the whole rig shrinks about the robot: the same picture, nearer.
  const double k = std::clamp(max_back / (1.1 * scale), 0.15, 1.0), sk = scale * k;
  const Eigen::Vector3d eye = base - 1.1 * sk * fwd + Eigen::Vector3d(0, 0, 0.75 * sk);
  const Eigen::Vector3d target = base + 0.9 * sk * fwd + Eigen::Vector3d(0, 0, 0.05 * sk);
  const Eigen::Vector3d f = (target - eye).normalized();
  const Eigen::Vector3d s = f.cross(Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector3d u = s.cross(f);
  Eigen::Matrix4d V = Eigen::Matrix4d::Identity();
  V.block<1, 3>(0, 0) = s.transpose();
  V.block<1, 3>(1, 0) = u.transpose();
  V.block<1, 3>(2, 0) = -f.transpose();
  V(0, 3) = -s.dot(eye);
  V(1, 3) = -u.dot(eye);
  V(2, 3) = f.dot(eye);
  const double fovy = 55.0 * M_PI / 180.0, n = 0.02 * sk, far = 200.0;
  const double t = 1.0 / std::tan(fovy / 2), aspect = static_cast<double>(width) / height;
  Eigen::Matrix4d P = Eigen::Matrix4d::Zero();
  P(0, 0) = t / aspect;
  P(1, 1) = t;
  P(2, 2) = (far + n) / (n - far);
  P(2, 3) = 2 * far * n / (n - far);
  P(3, 2) = -1;
  return (P * V).cast<float>();
}

Eigen::Vector2d project(const Eigen::Matrix4f& vp, const Eigen::Vector3d& p, int width, int height) {
  const Eigen::Vector4d c = vp.cast<double>() * Eigen::Vector4d(p.x(), p.y(), p.z(), 1.0);
  const double nx = c.x() / c.w(), ny = c.y() / c.w();
  return {(nx + 1) / 2 * width, (1 - ny) / 2 * height};
}

}  // namespace rlnav
