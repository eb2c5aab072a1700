#include "agent/tabular.hpp"

#include <istream>
#include <ostream>
#include <stdexcept>

#include <cmath>

#include "core/error.hpp"
#include "core/serial.hpp"

namespace rlnav::agent {

TabularLearner::TabularLearner(int num_states, int num_actions, TabularConfig c, std::uint64_t seed)
    : ns_(num_states), na_(num_actions), c_(c), rng_(seed, "tabular"), eps_(c.epsilon) {
  RLNAV_CHECK(ns_ > 0 && na_ > 0);
  q_.assign(static_cast<std::size_t>(ns_) * na_, static_cast<float>(c_.q_init));
  if (c_.kind == TabularConfig::Kind::DynaQ) model_.resize(q_.size());
}

int TabularLearner::greedy(int s) const {
  const float* row = &q_[static_cast<std::size_t>(s) * na_];
  int best = 0;
  for (int a = 1; a < na_; ++a)
    if (row[a] > row[best]) best = a;
  return best;
}

int TabularLearner::explore_action(int s) {
  if (rng_.bernoulli(eps_.value())) return static_cast<int>(rng_.below(na_));
  // Greedy with random tie-breaking, so equal initial values do not bias one direction.
  const float* row = &q_[static_cast<std::size_t>(s) * na_];
  float best = row[0];
  for (int a = 1; a < na_; ++a) best = std::max(best, row[a]);
  int ties[64];
  int n = 0;
  for (int a = 0; a < na_ && n < 64; ++a)
    if (row[a] == best) ties[n++] = a;
  return ties[rng_.below(static_cast<std::uint64_t>(n))];
}

Action TabularLearner::act(const Observation& o, bool explore) {
  RLNAV_CHECK(o.state >= 0 && o.state < ns_);
  Action a;
  if (!explore) {
    a.index = greedy(o.state);
    return a;
  }
  a.index = explore_action(o.state);
  if (pending_) {  // SARSA: a is the a' of the waiting update
    td_update(ps_, pa_, pr_, ps2_, false, a.index);
    pending_ = false;
  }
  return a;
}

void TabularLearner::td_update(int s, int a, double r, int s2, bool terminated, int a2) {
  double target = r;
  if (!terminated) {
    const float next = c_.kind == TabularConfig::Kind::Sarsa ? q(s2, a2) : q(s2, greedy(s2));
    target += c_.gamma * next;
  }
  float& qa = q_[static_cast<std::size_t>(s) * na_ + a];
  qa += static_cast<float>(c_.alpha * (target - qa));
}

void TabularLearner::observe(const Observation& s, const Action& a, double r, const Observation& s2,
                             bool terminated, bool truncated) {
  RLNAV_CHECK(a.index >= 0 && a.index < na_);
  RLNAV_CHECK(s2.state >= 0 && s2.state < ns_);
  if (c_.kind == TabularConfig::Kind::Sarsa) {
    if (terminated) {
      td_update(s.state, a.index, r, s2.state, true, 0);
    } else if (truncated) {
      // No next action will be taken: bootstrap on the one the behaviour policy would pick.
      td_update(s.state, a.index, r, s2.state, false, explore_action(s2.state));
    } else {
      pending_ = true;
      ps_ = s.state, pa_ = a.index, pr_ = r, ps2_ = s2.state;
    }
    return;
  }
  td_update(s.state, a.index, r, s2.state, terminated, 0);
  if (c_.kind == TabularConfig::Kind::DynaQ) {
    const std::size_t k = static_cast<std::size_t>(s.state) * na_ + a.index;
    if (model_[k].s2 < 0) seen_.push_back(static_cast<int>(k));
    model_[k] = {static_cast<float>(r), s2.state, terminated};
    plan();
  }
}

void TabularLearner::plan() {
  for (int i = 0; i < c_.planning_steps; ++i) {
    const int k = seen_[rng_.below(seen_.size())];
    const Model& m = model_[static_cast<std::size_t>(k)];
    td_update(k / na_, k % na_, m.r, m.s2, m.terminated, 0);
  }
}

void TabularLearner::end_episode(const EpisodeOutcome& e) {
  RLNAV_CHECK(!pending_);
  eps_.end_episode(e.success);
}

namespace {
constexpr std::uint32_t kMagic = 0x524c5431;  // "RLT1"
}

void TabularLearner::save(std::ostream& out) const {
  const std::uint32_t hdr[3] = {kMagic, static_cast<std::uint32_t>(ns_), static_cast<std::uint32_t>(na_)};
  out.write(reinterpret_cast<const char*>(hdr), sizeof hdr);
  out.write(reinterpret_cast<const char*>(q_.data()), static_cast<std::streamsize>(q_.size() * sizeof(float)));
}

void TabularLearner::load(std::istream& in) {
  std::uint32_t hdr[3];
  in.read(reinterpret_cast<char*>(hdr), sizeof hdr);
  if (!in || hdr[0] != kMagic) throw std::runtime_error("not a tabular checkpoint");
  if (hdr[1] != static_cast<std::uint32_t>(ns_) || hdr[2] != static_cast<std::uint32_t>(na_))
    throw std::runtime_error("tabular checkpoint has a different state or action count");
  in.read(reinterpret_cast<char*>(q_.data()), static_cast<std::streamsize>(q_.size() * sizeof(float)));
  if (!in) throw std::runtime_error("tabular checkpoint truncated");
}

namespace {
constexpr std::uint32_t kStateMagic = 0x524c5331;  // "RLS1"
}

void TabularLearner::save_state(std::ostream& out) const {
  save(out);
  put(out, kStateMagic);
  rng_.save(out);
  eps_.save(out);
  put<std::uint64_t>(out, model_.size());
  for (const Model& m : model_) {  // field by field: the struct's padding is not state
    put(out, m.r);
    put(out, m.s2);
    put<std::uint8_t>(out, m.terminated);
  }
  put_vector(out, seen_);
  put<std::uint8_t>(out, pending_);
  put(out, ps_);
  put(out, pa_);
  put(out, ps2_);
  put(out, pr_);
}

void TabularLearner::load_state(std::istream& in) {
  load(in);
  if (get<std::uint32_t>(in) != kStateMagic) throw std::runtime_error("not a tabular training state");
  rng_.load(in);
  eps_.load(in);
  if (get<std::uint64_t>(in) != model_.size())
    throw std::runtime_error("tabular training state has a model of a different size");
  for (Model& m : model_) {
    get(in, m.r);
    get(in, m.s2);
    m.terminated = get<std::uint8_t>(in) != 0;
    if (m.s2 < -1 || m.s2 >= ns_) throw std::runtime_error("tabular training state has an invalid model entry (corrupted)");
  }
  get_vector(in, seen_, q_.size() * sizeof(int));
  for (int k : seen_)
    if (k < 0 || static_cast<std::size_t>(k) >= model_.size() || model_[static_cast<std::size_t>(k)].s2 < 0)
      throw std::runtime_error("tabular training state has an invalid model entry (corrupted)");
  pending_ = get<std::uint8_t>(in) != 0;
  get(in, ps_);
  get(in, pa_);
  get(in, ps2_);
  get(in, pr_);
  if (pending_ && (ps_ < 0 || ps_ >= ns_ || pa_ < 0 || pa_ >= na_ || ps2_ < 0 || ps2_ >= ns_))
    throw std::runtime_error("tabular training state has an invalid pending update (corrupted)");
}

void TabularLearner::check_finite() const {
  for (std::size_t k = 0; k < q_.size(); ++k)
    if (!std::isfinite(q_[k]))
      throw std::runtime_error("Q(" + std::to_string(k / na_) + ", " + std::to_string(k % na_) + ") is not finite");
}

}  // namespace rlnav::agent
