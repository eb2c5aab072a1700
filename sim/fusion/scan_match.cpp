#include "sim/fusion/scan_match.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "core/error.hpp"
#include "sim/sensors/sensors.hpp"

namespace rlnav {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Squared distance to the nearest site along one line (f: 0 at sites, +inf elsewhere), in place:
// the lower envelope of parabolas rooted at the sites (Felzenszwalb and Huttenlocher 2012).
void edt_1d(std::vector<double>& f, std::vector<int>& v, std::vector<double>& z, std::vector<double>& out) {
  const int n = static_cast<int>(f.size());
  int k = -1;
  for (int q = 0; q < n; ++q) {
    if (f[static_cast<std::size_t>(q)] == kInf) continue;
    double s = -kInf;
    while (k >= 0) {
      const int p = v[static_cast<std::size_t>(k)];
      s = ((f[static_cast<std::size_t>(q)] + double(q) * q) - (f[static_cast<std::size_t>(p)] + double(p) * p)) / (2.0 * (q - p));
      if (s > z[static_cast<std::size_t>(k)]) break;
      --k;
    }
    ++k;
    v[static_cast<std::size_t>(k)] = q;
    z[static_cast<std::size_t>(k)] = k == 0 ? -kInf : s;
  }
  out.assign(static_cast<std::size_t>(n), kInf);
  if (k < 0) return;
  int j = 0;
  for (int q = 0; q < n; ++q) {
    while (j < k && z[static_cast<std::size_t>(j) + 1] < q) ++j;
    const double d = q - v[static_cast<std::size_t>(j)];
    out[static_cast<std::size_t>(q)] = d * d + f[static_cast<std::size_t>(v[static_cast<std::size_t>(j)])];
  }
  f.swap(out);
}

// Squared distance (in vertex steps) from every vertex to the nearest site.
std::vector<double> edt_2d(const std::vector<unsigned char>& site, int nx, int ny) {
  std::vector<double> g(site.size());
  for (std::size_t i = 0; i < site.size(); ++i) g[i] = site[i] ? 0.0 : kInf;
  const int n = std::max(nx, ny);
  std::vector<double> f, out, z(static_cast<std::size_t>(n) + 1);
  std::vector<int> v(static_cast<std::size_t>(n));
  for (int x = 0; x < nx; ++x) {
    f.resize(static_cast<std::size_t>(ny));
    for (int y = 0; y < ny; ++y) f[static_cast<std::size_t>(y)] = g[static_cast<std::size_t>(y) * nx + x];
    edt_1d(f, v, z, out);
    for (int y = 0; y < ny; ++y) g[static_cast<std::size_t>(y) * nx + x] = f[static_cast<std::size_t>(y)];
  }
  for (int y = 0; y < ny; ++y) {
    f.assign(g.begin() + static_cast<std::ptrdiff_t>(y) * nx, g.begin() + static_cast<std::ptrdiff_t>(y + 1) * nx);
    edt_1d(f, v, z, out);
    std::copy(f.begin(), f.end(), g.begin() + static_cast<std::ptrdiff_t>(y) * nx);
  }
  return g;
}

}  // namespace

MapDistance::MapDistance(const GridMap& map, int subdiv) {
  RLNAV_CHECK(map.width > 0 && map.height > 0 && map.resolution > 0 && subdiv >= 0);
  auto vertices = [&](int s) { return (static_cast<long long>(map.width) * s + 1) * (static_cast<long long>(map.height) * s + 1); };
  // About 5 cm between vertices, fewer where the map is large.
  int s = subdiv > 0 ? subdiv : std::clamp(static_cast<int>(std::ceil(map.resolution / 0.05 - 1e-9)), 1, 8);
  while (subdiv == 0 && s > 1 && vertices(s) > 4'000'000) --s;
  if (vertices(s) > kMaxVertices)
    throw InputError(map.source + ": env.localization: map: the map is too large to localize on (" + std::to_string(map.width) + " x " +
                     std::to_string(map.height) + " cells; at most " + std::to_string(kMaxVertices) + " field vertices)");
  s_ = s;
  h_ = map.resolution / s;
  ox_ = map.origin_x;
  oy_ = map.origin_y;
  nx_ = map.width * s + 1;
  ny_ = map.height * s + 1;
  // A vertex touches a cell when it lies on the cell's closed square.
  std::vector<unsigned char> blocked(static_cast<std::size_t>(nx_) * ny_, 0), open(blocked.size(), 0);
  for (int cy = 0; cy < map.height; ++cy)
    for (int cx = 0; cx < map.width; ++cx) {
      auto& to = map.free(cx, cy) ? open : blocked;
      for (int j = cy * s; j <= (cy + 1) * s; ++j)
        for (int i = cx * s; i <= (cx + 1) * s; ++i) to[static_cast<std::size_t>(j) * nx_ + i] = 1;
    }
  // Free vertices: + distance to the blocked set; vertices inside walls: - distance to the free set;
  // on a wall's surface (both): 0. Without any blocked cell, nothing is near.
  const std::vector<double> to_blocked = edt_2d(blocked, nx_, ny_), to_open = edt_2d(open, nx_, ny_);
  constexpr double kFar = 1e3;
  d_.resize(blocked.size());
  for (std::size_t i = 0; i < d_.size(); ++i) {
    const double pos = std::min(std::sqrt(to_blocked[i]) * h_, kFar), neg = std::min(std::sqrt(to_open[i]) * h_, kFar);
    d_[i] = static_cast<float>(blocked[i] && open[i] ? 0.0 : open[i] ? pos : -neg);
  }
}

bool MapDistance::at(double x, double y, double& d, double& gx, double& gy) const {
  if (d_.empty()) return false;
  const double fx = (x - ox_) / h_, fy = (y - oy_) / h_;
  if (!(fx >= 0 && fy >= 0 && fx <= nx_ - 1 && fy <= ny_ - 1)) return false;
  const int i = std::min(static_cast<int>(fx), nx_ - 2), j = std::min(static_cast<int>(fy), ny_ - 2);
  const double t = fx - i, u = fy - j;
  const std::size_t k = static_cast<std::size_t>(j) * nx_ + i;
  const double d00 = d_[k], d10 = d_[k + 1], d01 = d_[k + nx_], d11 = d_[k + nx_ + 1];
  d = (1 - u) * ((1 - t) * d00 + t * d10) + u * ((1 - t) * d01 + t * d11);
  gx = ((1 - u) * (d10 - d00) + u * (d11 - d01)) / h_;
  gy = ((1 - t) * (d01 - d00) + t * (d11 - d10)) / h_;
  return true;
}

ScanMatcher::ScanMatcher(const GridMap& map, LocalizationConfig c, PlanarPose lidar_in_base)
    : c_(c), mount_(lidar_in_base), field_(map) {
  RLNAV_CHECK(c_.max_points > 0 && c_.gate_m > 0 && c_.huber_m > 0 && c_.sigma_m > 0 && c_.min_points > 0);
}

PoseFix ScanMatcher::match(const LaserScan& scan, const PlanarPose& guess, double mount_yaw) const {
  PoseFix fix;
  // The returns in the robot frame, evenly strided.
  const std::size_t n = scan.ranges.size();
  const std::size_t stride = std::max<std::size_t>(1, (n + static_cast<std::size_t>(c_.max_points) - 1) / static_cast<std::size_t>(c_.max_points));
  std::vector<Eigen::Vector2d> pts;
  pts.reserve(n / stride + 1);
  const double reach = std::min(c_.max_range_m, scan.range_max * 0.999);
  for (std::size_t i = 0; i < n; i += stride) {
    const double r = scan.ranges[i];
    if (!std::isfinite(r) || r <= scan.range_min || r > reach) continue;
    const double a = mount_.yaw + mount_yaw + scan.angle_min + static_cast<double>(i) * scan.angle_increment;
    pts.emplace_back(mount_.x + r * std::cos(a), mount_.y + r * std::sin(a));
  }
  if (static_cast<int>(pts.size()) < c_.min_points) return fix;
  // Gauss-Newton on sum w d^2 / sigma^2, held weakly (0.25 m, 0.25 rad) to the guess so that an
  // open direction stays where the guess put it.
  const double inv_sig2 = 1 / (c_.sigma_m * c_.sigma_m), hold = 1 / (0.25 * 0.25);
  Eigen::Vector3d x(guess.x, guess.y, guess.yaw);
  const Eigen::Vector3d g0 = x;
  Eigen::Matrix3d Hs = Eigen::Matrix3d::Zero();
  int inliers = 0;
  for (int it = 0; it < 8; ++it) {
    const double c = std::cos(x[2]), s = std::sin(x[2]);
    Hs.setZero();
    Eigen::Vector3d b = Eigen::Vector3d::Zero();
    inliers = 0;
    for (const Eigen::Vector2d& p : pts) {
      const double qx = x[0] + c * p.x() - s * p.y(), qy = x[1] + s * p.x() + c * p.y();
      double d, gx, gy;
      if (!field_.at(qx, qy, d, gx, gy) || std::abs(d) > c_.gate_m) continue;
      ++inliers;
      const double w = (std::abs(d) <= c_.huber_m ? 1.0 : c_.huber_m / std::abs(d)) * inv_sig2;
      const Eigen::Vector3d J(gx, gy, gx * (-s * p.x() - c * p.y()) + gy * (c * p.x() - s * p.y()));
      Hs.noalias() += w * J * J.transpose();
      b.noalias() += w * d * J;
    }
    if (inliers < c_.min_points) return fix;
    Eigen::Matrix3d H = Hs;
    H.diagonal().array() += hold;
    const Eigen::Vector3d step = -H.ldlt().solve(b + hold * (x - g0));
    if (!step.allFinite()) return fix;
    x += step;
    if (step.head<2>().norm() < 1e-5 && std::abs(step[2]) < 1e-5) break;
  }
  // The scan's own information; a direction it leaves open gets a variance of (100 m)^2.
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(Hs);
  const Eigen::Vector3d ev = es.eigenvalues().cwiseMax(1e-4);
  fix.cov = es.eigenvectors() * ev.cwiseInverse().asDiagonal() * es.eigenvectors().transpose();
  fix.pose = {x[0], x[1], std::remainder(x[2], 2 * std::numbers::pi)};
  fix.inliers = inliers;
  fix.valid = fix.cov.allFinite();
  return fix;
}

}  // namespace rlnav
