#pragma once
// Small dense networks in float32 with Eigen: batches are matrices (features x batch, one column
// per sample), all parameters live in one flat vector (cheap Adam, soft updates and checkpoints),
// and every buffer is reused once sized, so updates do not allocate.
#include <Eigen/Core>
#include <iosfwd>
#include <vector>

#include "core/rng.hpp"

namespace rlnav::agent {

using Mat = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic>;
using Vec = Eigen::VectorXf;
using MatMap = Eigen::Map<Mat>;
using VecMap = Eigen::Map<Vec>;

enum class Activation { Linear, Relu, Tanh };

class Mlp {
 public:
  // sizes = {in, h1, ..., out}; hidden layers use `hidden`, the last layer `output`.
  Mlp(std::vector<int> sizes, Activation hidden, Activation output);

  // Fan-in uniform init (Lillicrap et al.): U(-1/sqrt(fan_in), 1/sqrt(fan_in)); last layer U(-final, final).
  void init(Rng& rng, float final_scale = 3e-3f);

  // X: in x B. Caches activations for backward. Returns out x B.
  const Mat& forward(const Eigen::Ref<const Mat>& X);
  // Forward of a single sample without touching the training caches.
  void forward_one(const Eigen::Ref<const Vec>& x, Eigen::Ref<Vec> y) const;
  // dY: gradient of the loss w.r.t. the last forward's output. Writes parameter gradients into
  // grads() (overwriting) unless params is false, and returns dL/dX when want_input.
  const Mat& backward(const Eigen::Ref<const Mat>& dY, bool params = true, bool want_input = false);

  int in() const { return sizes_.front(); }
  int out() const { return sizes_.back(); }
  int num_layers() const { return static_cast<int>(sizes_.size()) - 1; }
  Activation activation(int l) const { return act_of(l); }
  Eigen::Index num_params() const { return params_.size(); }
  Vec& params() { return params_; }
  const Vec& params() const { return params_; }
  const Vec& grads() const { return grads_; }
  MatMap W(int l) { return {params_.data() + w_off_[l], sizes_[l + 1], sizes_[l]}; }
  VecMap b(int l) { return {params_.data() + b_off_[l], sizes_[l + 1]}; }
  Eigen::Map<const Mat> W(int l) const { return {params_.data() + w_off_[l], sizes_[l + 1], sizes_[l]}; }
  Eigen::Map<const Vec> b(int l) const { return {params_.data() + b_off_[l], sizes_[l + 1]}; }
  MatMap dW(int l) { return {grads_.data() + w_off_[l], sizes_[l + 1], sizes_[l]}; }
  VecMap db(int l) { return {grads_.data() + b_off_[l], sizes_[l + 1]}; }

  // target <- tau * source + (1 - tau) * target
  void soft_update_from(const Mlp& source, float tau);
  void save(std::ostream& out) const;
  void load(std::istream& in);

 private:
  std::vector<int> sizes_;
  Activation hidden_, output_;
  std::vector<Eigen::Index> w_off_, b_off_;
  Vec params_, grads_;
  Mat input_;               // copy of the last input (backward needs it for dW of layer 0)
  std::vector<Mat> act_;    // post-activation outputs per layer
  std::vector<Mat> delta_;  // gradients w.r.t. pre-activations per layer
  Mat dinput_;
  mutable std::vector<Vec> one_;  // scratch for forward_one
  Activation act_of(int l) const { return l == num_layers() - 1 ? output_ : hidden_; }
};

// Adam (Kingma & Ba 2015) with bias correction, over a flat parameter vector.
class Adam {
 public:
  Adam(Eigen::Index n, float lr, float beta1 = 0.9f, float beta2 = 0.999f, float eps = 1e-8f)
      : lr_(lr), b1_(beta1), b2_(beta2), eps_(eps), m_(Vec::Zero(n)), v_(Vec::Zero(n)) {}
  void step(Vec& params, const Vec& grads);
  long long steps() const { return t_; }
  void save(std::ostream& out) const;
  void load(std::istream& in);

 private:
  float lr_, b1_, b2_, eps_;
  long long t_ = 0;
  Vec m_, v_;
};

}  // namespace rlnav::agent
