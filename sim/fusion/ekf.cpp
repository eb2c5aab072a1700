#include "sim/fusion/ekf.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <numbers>

#include "core/error.hpp"

namespace rlnav {

WheelOdometry::WheelOdometry(double wheel_radius, double wheel_separation, int ticks_per_rev)
    : r_(wheel_radius), sep_(wheel_separation), rad_per_tick_(2 * std::numbers::pi / ticks_per_rev) {
  RLNAV_CHECK(r_ > 0 && sep_ > 0 && ticks_per_rev > 0);
}

void WheelOdometry::reset(PlanarPose start, std::int64_t left_ticks, std::int64_t right_ticks) {
  pose_ = start;
  l_ = left_ticks;
  rt_ = right_ticks;
  v_ = omega_ = 0;
}

void WheelOdometry::update(std::int64_t left_ticks, std::int64_t right_ticks, double dt) {
  RLNAV_CHECK(dt > 0);
  const double dl = static_cast<double>(left_ticks - l_) * rad_per_tick_ * r_;
  const double dr = static_cast<double>(right_ticks - rt_) * rad_per_tick_ * r_;
  l_ = left_ticks;
  rt_ = right_ticks;
  const double ds = (dl + dr) / 2, dth = (dr - dl) / sep_;
  pose_.x += ds * std::cos(pose_.yaw + dth / 2);
  pose_.y += ds * std::sin(pose_.yaw + dth / 2);
  pose_.yaw = std::remainder(pose_.yaw + dth, 2 * std::numbers::pi);
  v_ = ds / dt;
  omega_ = dth / dt;
}

PoseEkf::PoseEkf(EkfNoise n) : n_(n) { reset({}); }

void PoseEkf::reset(PlanarPose start) {
  x_ << start.x, start.y, start.yaw, 0, 0;
  P_.setZero();  // the start is known (odom frame origin)
}

void PoseEkf::step(double dt, double enc_v, double enc_omega, double gyro_omega) {
  RLNAV_CHECK(dt > 0 && std::isfinite(enc_v) && std::isfinite(enc_omega) && std::isfinite(gyro_omega));
  // 1. The twist may have changed since the last step (random-walk process noise).
  P_(3, 3) += std::pow(n_.accel_process * dt, 2);
  P_(4, 4) += std::pow(n_.alpha_process * dt, 2);
  // 2. Update the twist with this interval's measurements: z = H x + noise, H picks v, w, w.
  Eigen::Matrix<double, 3, 5> H = Eigen::Matrix<double, 3, 5>::Zero();
  H(0, 3) = 1;
  H(1, 4) = 1;
  H(2, 4) = 1;
  const double sv = n_.enc_v_sigma + n_.enc_v_rel * std::abs(enc_v);
  const double sw = n_.enc_omega_sigma + n_.enc_omega_rel * (std::abs(enc_v) / 0.16 + std::abs(enc_omega));
  const Eigen::Vector3d R(sv * sv, sw * sw, n_.gyro_sigma * n_.gyro_sigma);
  const Eigen::Vector3d z(enc_v, enc_omega, gyro_omega);
  const Eigen::Matrix3d S = H * P_ * H.transpose() + Eigen::Matrix3d(R.asDiagonal());
  const Eigen::Matrix<double, 5, 3> K = P_ * H.transpose() * S.inverse();
  x_ += K * (z - H * x_);
  const Eigen::Matrix<double, 5, 5> IKH = Eigen::Matrix<double, 5, 5>::Identity() - K * H;
  P_ = IKH * P_ * IKH.transpose() + K * Eigen::Matrix3d(R.asDiagonal()) * K.transpose();  // Joseph form
  // 3. Propagate the pose with that twist over the interval (midpoint rule); Jacobian F.
  const double v = x_[3], w = x_[4], th = x_[2] + w * dt / 2;
  const double c = std::cos(th), s = std::sin(th);
  Eigen::Matrix<double, 5, 5> F = Eigen::Matrix<double, 5, 5>::Identity();
  F(0, 2) = -v * dt * s;
  F(0, 3) = dt * c;
  F(0, 4) = -v * dt * s * dt / 2;
  F(1, 2) = v * dt * c;
  F(1, 3) = dt * s;
  F(1, 4) = v * dt * c * dt / 2;
  F(2, 4) = dt;
  x_[0] += v * dt * c;
  x_[1] += v * dt * s;
  x_[2] = std::remainder(x_[2] + w * dt, 2 * std::numbers::pi);
  P_ = F * P_ * F.transpose();
}

void PoseEkf::add_pose_noise(const Eigen::Matrix3d& Q) {
  RLNAV_CHECK(Q.allFinite());
  P_.topLeftCorner<3, 3>() += Q;
}

bool PoseEkf::correct_pose(const PlanarPose& z, const Eigen::Matrix3d& R, double gate_chi2) {
  RLNAV_CHECK(R.allFinite() && std::isfinite(z.x) && std::isfinite(z.y) && std::isfinite(z.yaw));
  const Eigen::Vector3d y(z.x - x_[0], z.y - x_[1], std::remainder(z.yaw - x_[2], 2 * std::numbers::pi));
  const Eigen::Matrix3d S = P_.topLeftCorner<3, 3>() + R;
  const Eigen::LDLT<Eigen::Matrix3d> Sd(S);
  if (!(y.dot(Sd.solve(y)) <= gate_chi2)) return false;
  // H picks x, y, yaw: P H^T = P's first three columns.
  const Eigen::Matrix<double, 5, 3> K = Sd.solve(P_.leftCols<3>().transpose()).transpose();
  x_ += K * y;
  x_[2] = std::remainder(x_[2], 2 * std::numbers::pi);
  Eigen::Matrix<double, 3, 5> H = Eigen::Matrix<double, 3, 5>::Zero();
  H.leftCols<3>().setIdentity();
  const Eigen::Matrix<double, 5, 5> IKH = Eigen::Matrix<double, 5, 5>::Identity() - K * H;
  P_ = IKH * P_ * IKH.transpose() + K * R * K.transpose();  // Joseph form
  return true;
}

}  // namespace rlnav
