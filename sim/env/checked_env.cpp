#include "sim/env/checked_env.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "core/error.hpp"

namespace rlnav {

namespace {
std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}
}  // namespace

CheckedEnv::CheckedEnv(std::unique_ptr<Env> inner) : inner_(std::move(inner)) { RLNAV_CHECK(inner_ != nullptr); }

TimeStep CheckedEnv::reset(std::uint64_t episode_seed) {
  TimeStep ts = inner_->reset(episode_seed);
  started_ = true;
  check_output(ts);
  return ts;
}

void CheckedEnv::check_action(const EnvAction& a) const {
  if (!started_) throw std::runtime_error("step before reset(): call reset() first");
  if (inner_->done()) throw std::runtime_error("step on a finished episode: call reset() first");
  const EnvSpec& s = inner_->spec();
  if (a.index >= 0) {
    if (s.num_actions <= 0) throw InputError(std::string("this ") + to_string(s.tier) + " env takes an action vector, not an index");
    if (a.index >= s.num_actions)
      throw InputError("action " + std::to_string(a.index) + " out of range 0.." + std::to_string(s.num_actions - 1));
    return;
  }
  if (static_cast<int>(a.value.size()) != s.action.size())
    throw InputError("action of size " + std::to_string(a.value.size()) + "; the env takes " + std::to_string(s.action.size()) +
                     " (" + join(s.action.names) + ")");
  for (std::size_t i = 0; i < a.value.size(); ++i)
    if (!std::isfinite(a.value[i])) throw InputError("action '" + s.action.names[i] + "' is not finite");
}

void CheckedEnv::check_output(const TimeStep& ts) const {
  const std::vector<float>& o = *ts.obs;
  for (std::size_t i = 0; i < o.size(); ++i)
    if (!std::isfinite(o[i])) {
      const auto& names = inner_->spec().observation.names;
      throw std::runtime_error("step " + std::to_string(ts.info.steps) + ": observation '" +
                               (i < names.size() ? names[i] : std::to_string(i)) + "' is not finite (" +
                               std::to_string(o[i]) + ")");
    }
  if (!std::isfinite(ts.reward)) throw std::runtime_error("step " + std::to_string(ts.info.steps) + ": reward is not finite");
}

TimeStep CheckedEnv::step(const EnvAction& a) {
  check_action(a);
  TimeStep ts = inner_->step(a);
  check_output(ts);
  return ts;
}

}  // namespace rlnav
