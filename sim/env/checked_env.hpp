#pragma once
// The checks at the Env interface (docs/environments.md#checks), in one decorator that the run
// loop and Python both use: reset before step, no step on a finished episode, an action of the
// spec's shape (an index in range, finite values), finite observations and rewards.
#include <memory>

#include "sim/env/env.hpp"

namespace rlnav {

class CheckedEnv final : public Env {
 public:
  explicit CheckedEnv(std::unique_ptr<Env> inner);

  const EnvSpec& spec() const override { return inner_->spec(); }
  TimeStep reset(std::uint64_t episode_seed) override;
  // InputError for a bad action (the caller's); std::runtime_error out of order; std::runtime_error
  // when the env returns a non-finite observation or reward.
  TimeStep step(const EnvAction& a) override;
  bool expert_action(EnvAction& out) override { return inner_->expert_action(out); }
  void scene(SceneState& out) const override { inner_->scene(out); }
  double reference_length_m() const override { return inner_->reference_length_m(); }
  double reference_time_s() const override { return inner_->reference_time_s(); }
  bool done() const override { return inner_->done(); }
  const SceneInfo& scene_info() const override { return inner_->scene_info(); }

  // What step() checks before it steps (callers that step many envs check them all first).
  void check_action(const EnvAction& a) const;
  bool started() const { return started_; }
  // After reset or step: the observation and reward must be finite.
  void check_output(const TimeStep& ts) const;
  // The concrete env, for tier-specific calls (place, sensors).
  Env& inner() { return *inner_; }
  const Env& inner() const { return *inner_; }

 private:
  std::unique_ptr<Env> inner_;
  bool started_ = false;
};

}  // namespace rlnav
