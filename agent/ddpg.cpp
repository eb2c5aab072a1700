#include "agent/ddpg.hpp"

#include <algorithm>
#include <cmath>
#include <istream>
#include <ostream>
#include <stdexcept>

#include "agent/ddpg_learner.hpp"
#include "core/error.hpp"
#include "core/serial.hpp"

namespace rlnav::agent {

DdpgLearner::DdpgLearner(int obs_dim, int act_dim, const DdpgConfig& c, std::uint64_t seed)
    : c_(c), obs_(obs_dim), act_(act_dim), rng_(seed, "ddpg"), eps_(c.epsilon),
      actor_({obs_dim, c.hidden, c.hidden, act_dim}, Activation::Relu, Activation::Tanh), actor_t_(actor_),
      critic_({obs_dim + act_dim, c.hidden, c.hidden, 1}, Activation::Relu, Activation::Linear), critic_t_(critic_),
      critic2_(critic_), critic2_t_(critic_),
      actor_opt_(actor_.num_params(), static_cast<float>(c.actor_lr)),
      critic_opt_(critic_.num_params(), static_cast<float>(c.critic_lr)),
      critic2_opt_(c.td3 ? critic_.num_params() : 0, static_cast<float>(c.critic_lr)),
      ou_(act_dim, c.ou), gauss_(act_dim, c.noise_sigma) {
  RLNAV_CHECK(obs_dim > 0 && act_dim > 0 && c.batch > 0 && c.buffer > 0);
  Rng init(seed, "ddpg_init");
  actor_.init(init);
  critic_.init(init);
  actor_t_ = actor_;
  critic_t_ = critic_;
  if (c_.td3) {
    critic2_.init(init);
    critic2_t_ = critic2_;
  }
  if (c_.prioritized) {
    PrioritizedConfig pc{c.per_alpha, c.per_beta0, c.per_beta_steps, c.per_eps};
    per_ = new PrioritizedReplay(c.buffer, obs_dim, act_dim, pc);
    replay_.reset(per_);
  } else {
    replay_ = std::make_unique<ReplayBuffer>(c.buffer, obs_dim, act_dim);
  }
}

void DdpgLearner::begin_episode() {
  ou_.reset();
  gauss_.reset();
}

Action DdpgLearner::act(const Observation& o, bool explore) { return act_with(o, explore, ou_); }

namespace {
// The actor's output for o: the greedy action of DdpgLearner::act and of its greedy_copy.
Action greedy_action(const Mlp& actor, const Observation& o) {
  RLNAV_CHECK(o.dim == actor.in());
  Action a;
  a.value.resize(actor.out());
  actor.forward_one(o.vec(), a.value);
  return a;
}
}  // namespace

Action DdpgLearner::act_with(const Observation& o, bool explore, OuNoise& ou) {
  Action a = greedy_action(actor_, o);
  if (!explore) return a;
  const bool random = replay_->size() < c_.warmup || (eps_.value() > 0 && rng_.bernoulli(eps_.value()));
  if (random) {
    for (int i = 0; i < act_; ++i) a.value[i] = static_cast<float>(rng_.uniform(-1.0, 1.0));
    return a;
  }
  const Vec& n = c_.ou_noise ? ou.sample(rng_) : gauss_.sample(rng_);
  a.value = (a.value + n).cwiseMax(-1.0f).cwiseMin(1.0f);
  return a;
}

void DdpgLearner::set_actors(int k) {
  RLNAV_CHECK(k >= 1 && k <= 1024);
  extra_ou_.assign(static_cast<std::size_t>(k - 1), OuNoise(act_, c_.ou));
}

void DdpgLearner::begin_actor_episode(int actor) {
  RLNAV_CHECK(actor >= 0 && actor <= static_cast<int>(extra_ou_.size()));
  if (actor == 0) begin_episode();
  else extra_ou_[static_cast<std::size_t>(actor - 1)].reset();
}

Action DdpgLearner::act_as(int actor, const Observation& o) {
  RLNAV_CHECK(actor >= 0 && actor <= static_cast<int>(extra_ou_.size()));
  return act_with(o, true, actor == 0 ? ou_ : extra_ou_[static_cast<std::size_t>(actor - 1)]);
}

namespace {
// The actor network alone, acting greedily (DdpgLearner::greedy_copy).
class GreedyActor final : public Learner {
 public:
  explicit GreedyActor(const Mlp& actor) : actor_(actor) {}
  Action act(const Observation& o, bool explore) override {
    RLNAV_CHECK(!explore);
    return greedy_action(actor_, o);
  }
  void observe(const Observation&, const Action&, double, const Observation&, bool, bool) override { RLNAV_CHECK(false); }
  void save(std::ostream&) const override { RLNAV_CHECK(false); }
  void load(std::istream&) override { RLNAV_CHECK(false); }
  void save_state(std::ostream&) const override { RLNAV_CHECK(false); }
  void load_state(std::istream&) override { RLNAV_CHECK(false); }
  void check_finite() const override {}

 private:
  Mlp actor_;
};
}  // namespace

std::unique_ptr<Learner> DdpgLearner::greedy_copy() const { return std::make_unique<GreedyActor>(actor_); }

void DdpgLearner::observe(const Observation& s, const Action& a, double r, const Observation& s2, bool terminated,
                          bool truncated) {
  store(s, a, r, s2, terminated, truncated);
  learn();
}

void DdpgLearner::store(const Observation& s, const Action& a, double r, const Observation& s2, bool terminated,
                        bool truncated) {
  RLNAV_CHECK(a.value.size() == act_);
  replay_->add(s.vec(), a.value, static_cast<float>(r), s2.vec(), terminated, truncated);
  if (replay_->size() >= std::max(c_.warmup, 1)) owed_ += c_.updates_per_step;
}

void DdpgLearner::learn() {
  for (; owed_ > 0; --owed_) update();
}

void DdpgLearner::end_episode(const EpisodeOutcome& e) { eps_.end_episode(e.success); }

void DdpgLearner::update() {
  replay_->sample(c_.batch, rng_, batch_);
  update_on(batch_);
}

void DdpgLearner::critic_step(Mlp& critic, Adam& opt, const Batch& b) {
  const int B = static_cast<int>(b.r.size());
  const Mat& q = critic.forward(sa_);
  td_ = q.row(0).transpose() - y_;
  // A NaN would otherwise spread silently through the priorities and every weight.
  if (!td_.allFinite())
    throw std::runtime_error("update " + std::to_string(updates_ + 1) + ": critic loss is not finite (TD error " +
                             std::to_string(td_.cwiseAbs().maxCoeff()) + ")");
  if (stats_every_ > 0 && &critic == &critic_) {
    sum_closs_ += static_cast<double>(b.weight.cwiseProduct(td_.cwiseProduct(td_)).mean());
    sum_q_ += static_cast<double>(q.row(0).mean());
    ++n_closs_;
  }
  dq_.resize(1, B);
  dq_.row(0) = (2.0f / static_cast<float>(B)) * b.weight.cwiseProduct(td_).transpose();
  critic.backward(dq_);
  opt.step(critic.params(), critic.grads());
}

const Vec& DdpgLearner::targets(const Batch& b) {
  const int B = static_cast<int>(b.r.size());
  sa_.resize(obs_ + act_, B);
  sa_.topRows(obs_) = b.s2;
  sa_.bottomRows(act_) = actor_t_.forward(b.s2);
  if (c_.td3) {  // target policy smoothing
    for (Eigen::Index j = 0; j < sa_.cols(); ++j)
      for (int i = 0; i < act_; ++i) {
        const double n = std::clamp(c_.policy_noise * rng_.normal(), -c_.noise_clip, c_.noise_clip);
        float& v = sa_(obs_ + i, j);
        v = std::clamp(v + static_cast<float>(n), -1.0f, 1.0f);
      }
  }
  y_ = critic_t_.forward(sa_).row(0).transpose();
  if (c_.td3) y_ = y_.cwiseMin(critic2_t_.forward(sa_).row(0).transpose());
  y_ = b.r + static_cast<float>(c_.gamma) * b.not_terminated.cwiseProduct(y_);
  return y_;
}

void DdpgLearner::update_on(const Batch& b) {
  const int B = static_cast<int>(b.r.size());
  targets(b);
  sa_.topRows(obs_) = b.s;
  sa_.bottomRows(act_) = b.a;
  critic_step(critic_, critic_opt_, b);
  if (per_) {
    td_abs_ = td_.cwiseAbs();
    per_->update_priorities(b.idx, td_abs_);
  }
  if (c_.td3) critic_step(critic2_, critic2_opt_, b);
  ++updates_;
  struct Flush {  // closes a statistics window on every path out of the update
    DdpgLearner& l;
    ~Flush() {
      if (l.stats_every_ <= 0 || l.updates_ % l.stats_every_ != 0) return;
      LearnerStats s;
      s.updates = l.updates_;
      s.critic_loss = l.n_closs_ ? l.sum_closs_ / static_cast<double>(l.n_closs_) : std::nan("");
      s.mean_q = l.n_closs_ ? l.sum_q_ / static_cast<double>(l.n_closs_) : std::nan("");
      s.actor_loss = l.n_aloss_ ? l.sum_aloss_ / static_cast<double>(l.n_aloss_) : std::nan("");
      s.epsilon = l.eps_.value();
      s.noise_scale = l.c_.noise_sigma;
      l.stats_.push_back(s);
      l.sum_closs_ = l.sum_aloss_ = l.sum_q_ = 0;
      l.n_closs_ = l.n_aloss_ = 0;
    }
  } flush{*this};

  if (c_.td3 && updates_ % c_.policy_delay != 0) return;
  // Actor: ascend Q(s, mu(s)); the critic's input gradient w.r.t. the action rows.
  const Mat& mu = actor_.forward(b.s);
  sa_.bottomRows(act_) = mu;
  const Mat& qmu = critic_.forward(sa_);
  if (stats_every_ > 0) {
    sum_aloss_ += -static_cast<double>(qmu.row(0).mean()) +
                  c_.action_l2 * static_cast<double>(mu.squaredNorm()) / static_cast<double>(B);
    ++n_aloss_;
  }
  dq_.setConstant(1, B, -1.0f / static_cast<float>(B));
  const Mat& dx = critic_.backward(dq_, false, true);
  dmu_ = dx.bottomRows(act_);
  if (c_.action_l2 > 0) dmu_ += (2.0f * static_cast<float>(c_.action_l2) / static_cast<float>(B)) * mu;
  actor_.backward(dmu_);
  actor_opt_.step(actor_.params(), actor_.grads());

  const float tau = static_cast<float>(c_.tau);
  actor_t_.soft_update_from(actor_, tau);
  critic_t_.soft_update_from(critic_, tau);
  if (c_.td3) critic2_t_.soft_update_from(critic2_, tau);
}

void DdpgLearner::drain_stats(std::vector<LearnerStats>& out) {
  out.insert(out.end(), stats_.begin(), stats_.end());
  stats_.clear();
}

namespace {
constexpr std::uint32_t kMagicV1 = 0x44445031;  // "DDP1": no sizes
constexpr std::uint32_t kMagic = 0x44445032;    // "DDP2": with the observation and action sizes
}

void DdpgLearner::save(std::ostream& out) const {
  out.write(reinterpret_cast<const char*>(&kMagic), 4);
  const std::int32_t td3 = c_.td3, dims[2] = {obs_, act_};
  out.write(reinterpret_cast<const char*>(&td3), 4);
  out.write(reinterpret_cast<const char*>(dims), 8);
  actor_.save(out);
  actor_t_.save(out);
  critic_.save(out);
  critic_t_.save(out);
  actor_opt_.save(out);
  critic_opt_.save(out);
  if (c_.td3) {
    critic2_.save(out);
    critic2_t_.save(out);
    critic2_opt_.save(out);
  }
}

void DdpgLearner::load(std::istream& in) {
  std::uint32_t magic = 0;
  std::int32_t td3 = 0;
  in.read(reinterpret_cast<char*>(&magic), 4);
  in.read(reinterpret_cast<char*>(&td3), 4);
  if (!in || (magic != kMagic && magic != kMagicV1)) throw std::runtime_error("not a DDPG/TD3 checkpoint");
  if ((td3 != 0) != c_.td3) throw std::runtime_error("checkpoint is for a different algorithm (DDPG vs TD3)");
  if (magic == kMagic) {
    std::int32_t dims[2] = {0, 0};
    in.read(reinterpret_cast<char*>(dims), 8);
    if (!in) throw std::runtime_error("truncated DDPG/TD3 checkpoint");
    if (dims[0] != obs_ || dims[1] != act_)
      throw std::runtime_error("checkpoint has observation size " + std::to_string(dims[0]) + " and action size " +
                               std::to_string(dims[1]) + "; the env gives " + std::to_string(obs_) + " and " +
                               std::to_string(act_));
  }
  actor_.load(in);
  actor_t_.load(in);
  critic_.load(in);
  critic_t_.load(in);
  actor_opt_.load(in);
  critic_opt_.load(in);
  if (c_.td3) {
    critic2_.load(in);
    critic2_t_.load(in);
    critic2_opt_.load(in);
  }
}

namespace {
constexpr std::uint32_t kStateMagic = 0x44445331;  // "DDS1"
}

void DdpgLearner::save_state(std::ostream& out) const {
  save(out);
  put(out, kStateMagic);
  rng_.save(out);
  eps_.save(out);
  ou_.save(out);
  put(out, updates_);
  put(out, sum_closs_);
  put(out, sum_aloss_);
  put(out, sum_q_);
  put(out, n_closs_);
  put(out, n_aloss_);
  put_vector(out, stats_);
  put<std::uint8_t>(out, per_ != nullptr);
  replay_->save(out);
  // Parallel actors only (a run of one actor keeps its format): the other actors' noise and the
  // updates owed to transitions stored but not yet learnt from.
  if (!extra_ou_.empty()) {
    put(out, owed_);
    for (const OuNoise& n : extra_ou_) n.save(out);
  }
}

void DdpgLearner::load_state(std::istream& in) {
  load(in);
  if (get<std::uint32_t>(in) != kStateMagic) throw std::runtime_error("not a DDPG/TD3 training state");
  rng_.load(in);
  eps_.load(in);
  ou_.load(in);
  get(in, updates_);
  get(in, sum_closs_);
  get(in, sum_aloss_);
  get(in, sum_q_);
  get(in, n_closs_);
  get(in, n_aloss_);
  get_vector(in, stats_, 1u << 30);
  if ((get<std::uint8_t>(in) != 0) != (per_ != nullptr))
    throw std::runtime_error("training state has a different replay kind (uniform vs prioritized)");
  replay_->load(in);
  owed_ = 0;
  if (!extra_ou_.empty()) {
    get(in, owed_);
    if (owed_ < 0 || owed_ > 1000000) throw std::runtime_error("training state owes " + std::to_string(owed_) + " updates");
    for (OuNoise& n : extra_ou_) n.load(in);
  }
}

void DdpgLearner::check_finite() const {
  const std::pair<const char*, const Mlp*> nets[] = {{"actor", &actor_}, {"critic", &critic_}, {"target actor", &actor_t_},
                                                     {"target critic", &critic_t_}};
  for (const auto& [name, net] : nets)
    if (!net->params().allFinite())
      throw std::runtime_error(std::string(name) + " weights are not finite after update " + std::to_string(updates_));
  if (c_.td3 && !critic2_.params().allFinite())
    throw std::runtime_error("second critic weights are not finite after update " + std::to_string(updates_));
}

std::unique_ptr<Learner> make_ddpg(int obs_dim, int act_dim, const DdpgConfig& cfg, std::uint64_t seed) {
  return std::make_unique<DdpgLearner>(obs_dim, act_dim, cfg, seed);
}

}  // namespace rlnav::agent
