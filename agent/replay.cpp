#include "agent/replay.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"

namespace rlnav::agent {

ReplayBuffer::ReplayBuffer(int capacity, int obs_dim, int act_dim)
    : cap_(capacity), obs_(obs_dim), act_(act_dim), s_(obs_dim, capacity), a_(act_dim, capacity),
      s2_(obs_dim, capacity), r_(capacity), term_(capacity), trunc_(capacity) {
  RLNAV_CHECK(capacity > 0);
}

int ReplayBuffer::add(const Eigen::Ref<const Vec>& s, const Eigen::Ref<const Vec>& a, float r,
                      const Eigen::Ref<const Vec>& s2, bool terminated, bool truncated) {
  RLNAV_CHECK(s.size() == obs_ && a.size() == act_ && s2.size() == obs_);
  const int i = next_;
  s_.col(i) = s;
  a_.col(i) = a;
  s2_.col(i) = s2;
  r_[i] = r;
  term_[i] = terminated;
  trunc_[i] = truncated;
  next_ = (next_ + 1) % cap_;
  size_ = std::min(size_ + 1, cap_);
  return i;
}

void ReplayBuffer::gather(Batch& out) const {
  const int n = static_cast<int>(out.idx.size());
  out.s.resize(obs_, n);
  out.a.resize(act_, n);
  out.s2.resize(obs_, n);
  out.r.resize(n);
  out.not_terminated.resize(n);
  for (int k = 0; k < n; ++k) {
    const int i = out.idx[k];
    out.s.col(k) = s_.col(i);
    out.a.col(k) = a_.col(i);
    out.s2.col(k) = s2_.col(i);
    out.r[k] = r_[i];
    out.not_terminated[k] = term_[i] ? 0.0f : 1.0f;
  }
}

void ReplayBuffer::sample(int n, Rng& rng, Batch& out) {
  RLNAV_CHECK(size_ > 0);
  out.idx.resize(n);
  for (int k = 0; k < n; ++k) out.idx[k] = static_cast<int>(rng.below(static_cast<std::uint64_t>(size_)));
  gather(out);
  out.weight.setOnes(n);
}

SumTree::SumTree(int capacity) {
  base_ = 1;
  while (base_ < capacity) base_ *= 2;
  tree_.assign(2 * static_cast<std::size_t>(base_), 0.0);
  min_.assign(2 * static_cast<std::size_t>(base_), INFINITY);
}

void SumTree::set(int i, double p) {
  RLNAV_CHECK(i >= 0 && i < base_ && p >= 0 && std::isfinite(p));
  std::size_t k = static_cast<std::size_t>(base_ + i);
  tree_[k] = p;
  min_[k] = p;
  for (k /= 2; k >= 1; k /= 2) {
    tree_[k] = tree_[2 * k] + tree_[2 * k + 1];
    min_[k] = std::min(min_[2 * k], min_[2 * k + 1]);
  }
}

int SumTree::find(double u) const {
  RLNAV_CHECK(total() > 0);
  std::size_t k = 1;
  while (k < static_cast<std::size_t>(base_)) {
    const double left = tree_[2 * k];
    // Skip an empty left subtree so rounding never lands on a zero-priority leaf.
    if (u < left || tree_[2 * k + 1] <= 0.0) {
      k = 2 * k;
    } else {
      u -= left;
      k = 2 * k + 1;
    }
  }
  return static_cast<int>(k) - base_;
}

PrioritizedReplay::PrioritizedReplay(int capacity, int obs_dim, int act_dim, PrioritizedConfig c)
    : ReplayBuffer(capacity, obs_dim, act_dim), c_(c), tree_(capacity) {}

int PrioritizedReplay::add(const Eigen::Ref<const Vec>& s, const Eigen::Ref<const Vec>& a, float r,
                           const Eigen::Ref<const Vec>& s2, bool terminated, bool truncated) {
  const int i = ReplayBuffer::add(s, a, r, s2, terminated, truncated);
  tree_.set(i, max_priority_);  // new transitions are replayed at least once soon
  return i;
}

double PrioritizedReplay::beta() const {
  const double f = std::min(1.0, static_cast<double>(samples_) / c_.beta_steps);
  return c_.beta0 + (1.0 - c_.beta0) * f;
}

void PrioritizedReplay::sample(int n, Rng& rng, Batch& out) {
  RLNAV_CHECK(size_ > 0);
  const double total = tree_.total();
  const double seg = total / n;
  const double b = beta();
  ++samples_;
  out.idx.resize(n);
  out.weight.resize(n);
  const double N = size_;
  const double w_max = std::pow(N * tree_.min() / total, -b);
  for (int k = 0; k < n; ++k) {
    const double u = std::min(seg * (k + rng.uniform()), std::nextafter(total, 0.0));
    const int i = tree_.find(u);
    RLNAV_CHECK(i < size_);
    out.idx[k] = i;
    out.weight[k] = static_cast<float>(std::pow(N * tree_.get(i) / total, -b) / w_max);
  }
  gather(out);
}

void PrioritizedReplay::update_priorities(const std::vector<int>& idx, const Eigen::Ref<const Vec>& td_abs) {
  RLNAV_CHECK(static_cast<Eigen::Index>(idx.size()) == td_abs.size());
  for (std::size_t k = 0; k < idx.size(); ++k) {
    const double p = std::pow(std::abs(static_cast<double>(td_abs[static_cast<Eigen::Index>(k)])) + c_.eps, c_.alpha);
    tree_.set(idx[k], p);
    max_priority_ = std::max(max_priority_, p);
  }
}

}  // namespace rlnav::agent
