#include "agent/nn.hpp"

#include <cmath>
#if defined(__AVX__)
#include <immintrin.h>
#endif
#include <istream>
#include <ostream>
#include <stdexcept>

#include "core/error.hpp"

namespace rlnav::agent {

Mlp::Mlp(std::vector<int> sizes, Activation hidden, Activation output)
    : sizes_(std::move(sizes)), hidden_(hidden), output_(output) {
  RLNAV_CHECK(sizes_.size() >= 2);
  Eigen::Index off = 0;
  for (int l = 0; l + 1 < static_cast<int>(sizes_.size()); ++l) {
    RLNAV_CHECK(sizes_[l] > 0 && sizes_[l + 1] > 0);
    w_off_.push_back(off);
    off += static_cast<Eigen::Index>(sizes_[l]) * sizes_[l + 1];
    b_off_.push_back(off);
    off += sizes_[l + 1];
  }
  params_ = Vec::Zero(off);
  grads_ = Vec::Zero(off);
  act_.resize(num_layers());
  delta_.resize(num_layers());
  one_.resize(num_layers());
  for (int l = 0; l < num_layers(); ++l) one_[l].resize(sizes_[l + 1]);
}

void Mlp::init(Rng& rng, float final_scale) {
  for (int l = 0; l < num_layers(); ++l) {
    const bool last = l == num_layers() - 1;
    const double r = last ? final_scale : 1.0 / std::sqrt(static_cast<double>(sizes_[l]));
    auto w = W(l);
    auto bb = b(l);
    for (Eigen::Index j = 0; j < w.cols(); ++j)
      for (Eigen::Index i = 0; i < w.rows(); ++i) w(i, j) = static_cast<float>(rng.uniform(-r, r));
    for (Eigen::Index i = 0; i < bb.size(); ++i) bb[i] = static_cast<float>(rng.uniform(-r, r));
  }
}

static void apply_act(Activation a, Mat& z) {
  if (a == Activation::Relu) z = z.cwiseMax(0.0f);
  else if (a == Activation::Tanh) z = z.array().tanh();
}

const Mat& Mlp::forward(const Eigen::Ref<const Mat>& X) {
  RLNAV_CHECK(X.rows() == in());
  input_ = X;
  for (int l = 0; l < num_layers(); ++l) {
    const Mat& prev = l == 0 ? input_ : act_[l - 1];
    Mat& z = act_[l];
    z.resize(sizes_[l + 1], X.cols());
    z.noalias() = W(l) * prev;
    // Column by column: Eigen 3.4 adds a broadcast column one scalar at a time (12 % of an update).
    const auto bl = b(l);
    for (Eigen::Index j = 0; j < z.cols(); ++j) z.col(j) += bl;
    apply_act(act_of(l), z);
  }
  return act_.back();
}

void Mlp::forward_one(const Eigen::Ref<const Vec>& x, Eigen::Ref<Vec> y) const {
  RLNAV_CHECK(x.size() == in() && y.size() == out());
  for (int l = 0; l < num_layers(); ++l) {
    Vec& z = one_[l];
    if (l == 0) z.noalias() = W(l) * x;
    else z.noalias() = W(l) * one_[l - 1];
    z += b(l);
    const Activation a = act_of(l);
    if (a == Activation::Relu) z = z.cwiseMax(0.0f);
    else if (a == Activation::Tanh) z = z.array().tanh();
  }
  y = one_.back();
}

// d <- (a > 0 ? d : +0), bit for bit what Eigen's select gives. Eigen 3.4 runs that select as a
// scalar loop with a branch, which mispredicts on about every other unit and was 30 % of an update.
static void relu_mask(Mat& d, const Mat& a) {
  RLNAV_CHECK(d.size() == a.size());
  float* x = d.data();
  const float* m = a.data();
  const Eigen::Index n = d.size();
  Eigen::Index i = 0;
#if defined(__AVX__)
  const __m256 zero = _mm256_setzero_ps();
  for (; i + 8 <= n; i += 8) {
    const __m256 keep = _mm256_cmp_ps(_mm256_loadu_ps(m + i), zero, _CMP_GT_OQ);
    _mm256_storeu_ps(x + i, _mm256_and_ps(_mm256_loadu_ps(x + i), keep));
  }
#endif
  for (; i < n; ++i) x[i] = m[i] > 0.0f ? x[i] : 0.0f;
}

const Mat& Mlp::backward(const Eigen::Ref<const Mat>& dY, bool params, bool want_input) {
  const int L = num_layers();
  RLNAV_CHECK(dY.rows() == out() && dY.cols() == act_.back().cols());
  for (int l = L - 1; l >= 0; --l) {
    Mat& d = delta_[l];
    const Mat& a = act_[l];
    if (l == L - 1) d = dY;
    else d.noalias() = W(l + 1).transpose() * delta_[l + 1];
    const Activation f = act_of(l);
    if (f == Activation::Relu) relu_mask(d, a);
    else if (f == Activation::Tanh) d.array() *= 1.0f - a.array().square();
    if (params) {
      const Mat& prev = l == 0 ? input_ : act_[l - 1];
      dW(l).noalias() = d * prev.transpose();
      db(l) = d.rowwise().sum();
    }
  }
  if (want_input) dinput_.noalias() = W(0).transpose() * delta_[0];
  return dinput_;
}

void Mlp::soft_update_from(const Mlp& source, float tau) {
  RLNAV_CHECK(source.params_.size() == params_.size());
  params_ = tau * source.params_ + (1.0f - tau) * params_;
}

namespace {
constexpr std::uint32_t kMlpMagic = 0x4d4c5031;  // "MLP1"
}

void Mlp::save(std::ostream& out) const {
  const std::uint32_t n = static_cast<std::uint32_t>(sizes_.size());
  out.write(reinterpret_cast<const char*>(&kMlpMagic), 4);
  out.write(reinterpret_cast<const char*>(&n), 4);
  for (int s : sizes_) {
    const std::int32_t v = s;
    out.write(reinterpret_cast<const char*>(&v), 4);
  }
  out.write(reinterpret_cast<const char*>(params_.data()), static_cast<std::streamsize>(params_.size() * sizeof(float)));
}

void Mlp::load(std::istream& in) {
  std::uint32_t magic = 0, n = 0;
  in.read(reinterpret_cast<char*>(&magic), 4);
  in.read(reinterpret_cast<char*>(&n), 4);
  if (!in || magic != kMlpMagic) throw std::runtime_error("not a network checkpoint");
  if (n != sizes_.size()) throw std::runtime_error("network checkpoint has a different layer count");
  for (int s : sizes_) {
    std::int32_t v = 0;
    in.read(reinterpret_cast<char*>(&v), 4);
    if (v != s) throw std::runtime_error("network checkpoint has different layer sizes");
  }
  in.read(reinterpret_cast<char*>(params_.data()), static_cast<std::streamsize>(params_.size() * sizeof(float)));
  if (!in) throw std::runtime_error("network checkpoint truncated");
}

void Adam::step(Vec& params, const Vec& grads) {
  RLNAV_CHECK(params.size() == m_.size() && grads.size() == m_.size());
  ++t_;
  m_ = b1_ * m_ + (1.0f - b1_) * grads;
  v_ = b2_ * v_ + (1.0f - b2_) * grads.cwiseAbs2();
  const float c1 = 1.0f - std::pow(b1_, static_cast<float>(t_));
  const float c2 = 1.0f - std::pow(b2_, static_cast<float>(t_));
  const float step = lr_ * std::sqrt(c2) / c1;
  // Bias-corrected form of Kingma & Ba, Algorithm 1 (eps scaled to match it exactly).
  params.array() -= step * m_.array() / (v_.array().sqrt() + eps_ * std::sqrt(c2));
}

void Adam::save(std::ostream& out) const {
  out.write(reinterpret_cast<const char*>(&t_), sizeof t_);
  out.write(reinterpret_cast<const char*>(m_.data()), static_cast<std::streamsize>(m_.size() * sizeof(float)));
  out.write(reinterpret_cast<const char*>(v_.data()), static_cast<std::streamsize>(v_.size() * sizeof(float)));
}

void Adam::load(std::istream& in) {
  in.read(reinterpret_cast<char*>(&t_), sizeof t_);
  in.read(reinterpret_cast<char*>(m_.data()), static_cast<std::streamsize>(m_.size() * sizeof(float)));
  in.read(reinterpret_cast<char*>(v_.data()), static_cast<std::streamsize>(v_.size() * sizeof(float)));
  if (!in) throw std::runtime_error("optimizer checkpoint truncated");
}

}  // namespace rlnav::agent
