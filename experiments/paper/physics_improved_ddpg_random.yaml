# The physics improved DDPG trained on random start/goal pairs of paper30 (README, "Held-out
# worlds"): the same agent as physics_improved_ddpg.yaml, for generalisation to worlds no
# training run sees (worlds/heldout_*.yaml, evaluated with rlnav eval --world W --random-pairs).
world: ../../worlds/paper30.yaml
seed: 0
env:
  tier: physics
  starts: {random: true, min_geodesic_m: 2.0, clearance_m: 0.3}
agent:
  type: ddpg
  hidden: 64
  actor_lr: 0.0001
  critic_lr: 0.0005
  gamma: 0.99
  tau: 0.005
  batch: 64
  buffer: 200000
  warmup: 20000
  action_l2: 0.01
  replay: {kind: prioritized, alpha: 0.6, beta0: 0.4, beta_steps: 100000}
  noise: {kind: ou, sigma: 0.15, theta: 0.15}
  epsilon: {schedule: adaptive, min: 0.0, max: 0.1, adapt_rate: 0.1}
reward: {goal: 10, collision: -10, progress: 0.0, time: -0.1, shaping: true, shaping_scale: 2.0}
prior: {filter_illegal: true, demonstrations: 20}
train: {episodes: 600, eval_every: 10, test_every: 0}
record: {every: 0, last: true, eval: true, lidar: true}
