#pragma once
// Replay buffers: preallocated column-major storage, one column per transition, with separate
// terminated and truncated flags. Uniform, and proportional prioritized (Schaul et al. 2016).
#include <iosfwd>
#include <vector>

#include "agent/nn.hpp"
#include "core/rng.hpp"

namespace rlnav::agent {

struct Batch {
  Mat s, a, s2;          // obs x B, act x B, obs x B
  Vec r;                 // B
  Vec not_terminated;    // B: 0 where the episode terminated (no bootstrap), 1 otherwise (incl. truncated)
  Vec weight;            // B: importance-sampling weights (1 for uniform)
  std::vector<int> idx;  // buffer slots, for priority updates
};

class ReplayBuffer {
 public:
  ReplayBuffer(int capacity, int obs_dim, int act_dim);
  virtual ~ReplayBuffer() = default;

  // Returns the slot written.
  virtual int add(const Eigen::Ref<const Vec>& s, const Eigen::Ref<const Vec>& a, float r,
                  const Eigen::Ref<const Vec>& s2, bool terminated, bool truncated);
  virtual void sample(int n, Rng& rng, Batch& out);
  int size() const { return size_; }
  int capacity() const { return cap_; }
  bool terminated(int i) const { return term_[i] != 0; }
  bool truncated(int i) const { return trunc_[i] != 0; }
  float reward(int i) const { return r_[i]; }
  int next() const { return next_; }
  // Filled slots, ring position and (prioritized) priorities, max priority and sample count.
  virtual void save(std::ostream& out) const;
  virtual void load(std::istream& in);

 protected:
  void gather(Batch& out) const;
  int cap_, obs_, act_;
  int size_ = 0, next_ = 0;
  Mat s_, a_, s2_;
  Vec r_;
  std::vector<char> term_, trunc_;
};

// Sum tree over leaf priorities: O(log N) update and prefix-sum search.
class SumTree {
 public:
  explicit SumTree(int capacity);
  void set(int i, double p);
  double get(int i) const { return tree_[base_ + i]; }
  double total() const { return tree_[1]; }
  // The leaf i where the prefix sum of priorities first exceeds u (0 <= u < total).
  int find(double u) const;
  double min() const { return min_[1]; }  // smallest priority among set leaves
  // Leaves 0..n-1 set to p[0..n-1], the rest empty; the inner nodes as set() leaves them.
  void assign(const double* p, int n);

 private:
  int base_;
  std::vector<double> tree_, min_;
};

struct PrioritizedConfig {
  double alpha = 0.6;       // priority = (|td| + eps)^alpha
  double beta0 = 0.4;       // IS exponent, annealed linearly to 1
  int beta_steps = 20000;   // samples (calls) over which beta reaches 1
  double eps = 1e-3;
};

class PrioritizedReplay final : public ReplayBuffer {
 public:
  PrioritizedReplay(int capacity, int obs_dim, int act_dim, PrioritizedConfig c);
  int add(const Eigen::Ref<const Vec>& s, const Eigen::Ref<const Vec>& a, float r, const Eigen::Ref<const Vec>& s2,
          bool terminated, bool truncated) override;
  // Stratified proportional sampling; weights (N P(i))^-beta / max_j (N P(j))^-beta over the buffer.
  void sample(int n, Rng& rng, Batch& out) override;
  void update_priorities(const std::vector<int>& idx, const Eigen::Ref<const Vec>& td_abs);
  double beta() const;
  const SumTree& tree() const { return tree_; }
  double max_priority() const { return max_priority_; }
  void save(std::ostream& out) const override;
  void load(std::istream& in) override;

 private:
  PrioritizedConfig c_;
  SumTree tree_;
  double max_priority_ = 1.0;
  long long samples_ = 0;
};

}  // namespace rlnav::agent
