#pragma once
// DDPG (Lillicrap et al. 2016) and TD3 (Fujimoto et al. 2018) on plain vectors, with the paper's
// improvements as switches: prioritized ("weight-based") replay, OU noise and adaptive epsilon.
#include <memory>

#include "agent/explore.hpp"
#include "agent/learner.hpp"

namespace rlnav::agent {

struct DdpgConfig {
  bool td3 = false;             // twin critics, target policy smoothing, delayed actor
  int hidden = 64;              // two hidden layers of this width, actor and critic
  double actor_lr = 1e-3;
  double critic_lr = 1e-3;
  double gamma = 0.95;
  double tau = 0.005;           // soft target update
  int batch = 64;
  int buffer = 100000;
  int warmup = 256;             // transitions before the first update
  int updates_per_step = 1;
  // Actor loss += action_l2 * mean ||mu(s)||^2 (as OpenAI's HER DDPG): keeps tanh outputs out of
  // saturation, where their gradient vanishes and the policy freezes.
  double action_l2 = 0.0;
  // Replay: uniform, or proportional prioritized (Schaul et al. 2016).
  bool prioritized = false;
  double per_alpha = 0.6;
  double per_beta0 = 0.4;       // annealed linearly to 1 over per_beta_steps updates
  int per_beta_steps = 20000;
  double per_eps = 1e-3;
  // Action noise: "gaussian" (sigma) or "ou" (OuConfig).
  bool ou_noise = false;
  double noise_sigma = 0.2;
  OuConfig ou;
  // Epsilon-greedy over the actor: with probability epsilon a uniform random action.
  EpsilonConfig epsilon{EpsilonConfig::Kind::Fixed, 0.0};
  // TD3
  double policy_noise = 0.2;
  double noise_clip = 0.5;
  int policy_delay = 2;
};

}  // namespace rlnav::agent

namespace rlnav::agent {
// DDPG or TD3 (cfg.td3) over obs_dim features and act_dim actions in [-1, 1].
std::unique_ptr<Learner> make_ddpg(int obs_dim, int act_dim, const DdpgConfig& cfg, std::uint64_t seed);
}  // namespace rlnav::agent
