#include "agent/explore.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "core/serial.hpp"

namespace rlnav::agent {

EpsilonSchedule::EpsilonSchedule(EpsilonConfig c) : c_(c) { update(); }

void EpsilonSchedule::end_episode(bool success) {
  ++episodes_;
  success_avg_ += c_.adapt_rate * ((success ? 1.0 : 0.0) - success_avg_);
  update();
}

void EpsilonSchedule::update() {
  switch (c_.kind) {
    case EpsilonConfig::Kind::Fixed: value_ = c_.start; break;
    case EpsilonConfig::Kind::Linear: {
      const double f = c_.decay_episodes > 0 ? std::min(1.0, episodes_ / static_cast<double>(c_.decay_episodes)) : 1.0;
      value_ = c_.start + (c_.end - c_.start) * f;
      break;
    }
    case EpsilonConfig::Kind::Adaptive: value_ = c_.max - (c_.max - c_.min) * success_avg_; break;
  }
  RLNAV_CHECK(value_ >= 0.0 && value_ <= 1.0);
}

const Eigen::VectorXf& OuNoise::sample(Rng& rng) {
  const double sq = std::sqrt(c_.dt);
  for (Eigen::Index i = 0; i < x_.size(); ++i)
    x_[i] += static_cast<float>(c_.theta * (c_.mu - x_[i]) * c_.dt + c_.sigma * sq * rng.normal());
  return x_;
}

const Eigen::VectorXf& GaussianNoise::sample(Rng& rng) {
  for (Eigen::Index i = 0; i < x_.size(); ++i) x_[i] = static_cast<float>(sigma_ * rng.normal());
  return x_;
}

void EpsilonSchedule::save(std::ostream& out) const {
  put(out, episodes_);
  put(out, success_avg_);
  put(out, value_);
}

void EpsilonSchedule::load(std::istream& in) {
  get(in, episodes_);
  get(in, success_avg_);
  get(in, value_);
  if (!(value_ >= 0.0 && value_ <= 1.0)) throw std::runtime_error("epsilon state out of [0, 1] (corrupted)");
}

void OuNoise::save(std::ostream& out) const {
  put<std::int32_t>(out, static_cast<std::int32_t>(x_.size()));
  put_bytes(out, x_.data(), static_cast<std::size_t>(x_.size()) * sizeof(float));
}

void OuNoise::load(std::istream& in) {
  if (get<std::int32_t>(in) != x_.size()) throw std::runtime_error("noise state has a different action size");
  get_bytes(in, x_.data(), static_cast<std::size_t>(x_.size()) * sizeof(float));
}

}  // namespace rlnav::agent
