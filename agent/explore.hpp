#pragma once
// Exploration: epsilon schedules (fixed, linear, adaptive) and action noise (OU, Gaussian).
#include <Eigen/Core>
#include <iosfwd>

#include "core/rng.hpp"

namespace rlnav::agent {

struct EpsilonConfig {
  enum class Kind { Fixed, Linear, Adaptive };
  Kind kind = Kind::Fixed;
  double start = 0.2;          // fixed value, or the linear schedule's first value
  double end = 0.02;           // linear: the value after decay_episodes
  int decay_episodes = 200;    // linear
  // Adaptive (docs/learners.md#adaptive-epsilon): eps = max - (max - min) * S, where S is an exponential
  // moving average of training-episode success with rate adapt_rate. Exploration falls as the
  // agent learns and rises again when success drops.
  double min = 0.02;
  double max = 0.5;
  double adapt_rate = 0.1;
};

class EpsilonSchedule {
 public:
  explicit EpsilonSchedule(EpsilonConfig c = {});
  double value() const { return value_; }
  void end_episode(bool success);
  double success_average() const { return success_avg_; }
  void save(std::ostream& out) const;
  void load(std::istream& in);

 private:
  EpsilonConfig c_;
  int episodes_ = 0;
  double success_avg_ = 0.0;
  double value_ = 0.0;
  void update();
};

// Ornstein-Uhlenbeck noise, Euler-Maruyama: x += theta (mu - x) dt + sigma sqrt(dt) N(0, 1).
struct OuConfig {
  double theta = 0.15;
  double sigma = 0.2;
  double mu = 0.0;
  double dt = 1.0;
};

class OuNoise {
 public:
  OuNoise(int dim, OuConfig c) : c_(c), x_(Eigen::VectorXf::Constant(dim, static_cast<float>(c.mu))) {}
  void reset() { x_.setConstant(static_cast<float>(c_.mu)); }
  const Eigen::VectorXf& sample(Rng& rng);
  const Eigen::VectorXf& state() const { return x_; }
  void save(std::ostream& out) const;
  void load(std::istream& in);

 private:
  OuConfig c_;
  Eigen::VectorXf x_;
};

class GaussianNoise {
 public:
  GaussianNoise(int dim, double sigma) : sigma_(sigma), x_(dim) {}
  void reset() {}
  const Eigen::VectorXf& sample(Rng& rng);

 private:
  double sigma_;
  Eigen::VectorXf x_;
};

}  // namespace rlnav::agent
