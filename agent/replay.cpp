#include "agent/replay.hpp"

#include <algorithm>
#include <cmath>

#include <istream>
#include <ostream>
#include <stdexcept>

#include "core/error.hpp"
#include "core/serial.hpp"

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
    // Learning that diverged, not a broken invariant: the trainer reports it and keeps the last checkpoint.
    if (!std::isfinite(p))
      throw std::runtime_error("a replay priority is not finite (|TD error| " +
                               std::to_string(td_abs[static_cast<Eigen::Index>(k)]) + ", alpha " + std::to_string(c_.alpha) + ")");
    tree_.set(idx[k], p);
    max_priority_ = std::max(max_priority_, p);
  }
}

namespace {
constexpr std::uint32_t kReplayMagic = 0x52504c31;  // "RPL1"
}

void ReplayBuffer::save(std::ostream& out) const {
  put(out, kReplayMagic);
  const std::int32_t h[5] = {cap_, obs_, act_, size_, next_};
  put(out, h);
  const auto n = static_cast<std::size_t>(size_);
  // Columns 0..size-1 are contiguous (column-major), so each array is one write.
  put_bytes(out, s_.data(), n * obs_ * sizeof(float));
  put_bytes(out, a_.data(), n * act_ * sizeof(float));
  put_bytes(out, s2_.data(), n * obs_ * sizeof(float));
  put_bytes(out, r_.data(), n * sizeof(float));
  put_bytes(out, term_.data(), n);
  put_bytes(out, trunc_.data(), n);
}

void ReplayBuffer::load(std::istream& in) {
  if (get<std::uint32_t>(in) != kReplayMagic) throw std::runtime_error("not a replay buffer state");
  std::int32_t h[5];
  get(in, h);
  if (h[0] != cap_ || h[1] != obs_ || h[2] != act_)
    throw std::runtime_error("replay state has capacity " + std::to_string(h[0]) + " for sizes " + std::to_string(h[1]) +
                             "/" + std::to_string(h[2]) + "; this learner has " + std::to_string(cap_) + " for " +
                             std::to_string(obs_) + "/" + std::to_string(act_));
  if (h[3] < 0 || h[3] > cap_ || h[4] < 0 || h[4] >= cap_ || (h[3] < cap_ && h[4] != h[3]))
    throw std::runtime_error("replay state has an inconsistent size and ring position (corrupted)");
  size_ = h[3];
  next_ = h[4];
  const auto n = static_cast<std::size_t>(size_);
  get_bytes(in, s_.data(), n * obs_ * sizeof(float));
  get_bytes(in, a_.data(), n * act_ * sizeof(float));
  get_bytes(in, s2_.data(), n * obs_ * sizeof(float));
  get_bytes(in, r_.data(), n * sizeof(float));
  get_bytes(in, term_.data(), n);
  get_bytes(in, trunc_.data(), n);
}

void SumTree::assign(const double* p, int n) {
  RLNAV_CHECK(n >= 0 && n <= base_);
  std::fill(tree_.begin(), tree_.end(), 0.0);
  std::fill(min_.begin(), min_.end(), INFINITY);
  for (int i = 0; i < n; ++i) {
    RLNAV_CHECK(p[i] >= 0 && std::isfinite(p[i]));
    tree_[static_cast<std::size_t>(base_ + i)] = min_[static_cast<std::size_t>(base_ + i)] = p[i];
  }
  // Each inner node is the sum (min) of its children's current values, exactly what the last
  // set() below it computed.
  for (std::size_t k = static_cast<std::size_t>(base_) - 1; k >= 1; --k) {
    tree_[k] = tree_[2 * k] + tree_[2 * k + 1];
    min_[k] = std::min(min_[2 * k], min_[2 * k + 1]);
  }
}

void PrioritizedReplay::save(std::ostream& out) const {
  ReplayBuffer::save(out);
  std::vector<double> leaves(static_cast<std::size_t>(size_));
  for (int i = 0; i < size_; ++i) leaves[static_cast<std::size_t>(i)] = tree_.get(i);
  put_bytes(out, leaves.data(), leaves.size() * sizeof(double));
  put(out, max_priority_);
  put(out, samples_);
}

void PrioritizedReplay::load(std::istream& in) {
  ReplayBuffer::load(in);
  std::vector<double> leaves(static_cast<std::size_t>(size_));
  get_bytes(in, leaves.data(), leaves.size() * sizeof(double));
  for (double p : leaves)
    if (!(p >= 0 && std::isfinite(p))) throw std::runtime_error("replay state has an invalid priority (corrupted)");
  tree_.assign(leaves.data(), size_);
  get(in, max_priority_);
  get(in, samples_);
  if (!(max_priority_ > 0 && std::isfinite(max_priority_)) || samples_ < 0)
    throw std::runtime_error("replay state has an invalid max priority or sample count (corrupted)");
}

}  // namespace rlnav::agent
