# The paper's improved DDPG: DDPG + weight-based (prioritized) replay + Ornstein-Uhlenbeck noise
# + adaptive epsilon-greedy + a priori knowledge (illegal-action filtering, potential-based
# shaping from the geodesic distance, a few planner demonstrations). Every part is a switch:
# the ablations in `rlnav reproduce paper` turn one off at a time.
world: ../../worlds/paper30.yaml
seed: 0
agent:
  type: ddpg
  hidden: 64
  actor_lr: 0.00003           # low rates: higher ones learn faster, then forget (seed sweeps: docs/learners.md#hyperparameters)
  critic_lr: 0.0003
  gamma: 0.97
  tau: 0.01
  batch: 64
  buffer: 100000
  warmup: 256
  updates_per_step: 1
  action_l2: 0.1              # keeps the tanh actor out of saturation (docs/learners.md#ddpg-on-the-grid)
  replay: {kind: prioritized, alpha: 0.6, beta0: 0.4, beta_steps: 20000, eps: 0.001}
  noise: {kind: ou, sigma: 0.3, theta: 0.15, mu: 0.0, dt: 1.0}
  epsilon: {schedule: adaptive, min: 0.0, max: 0.3, adapt_rate: 0.1}
reward: {goal: 10.0, collision: -10.0, step: -0.1, shaping: true, shaping_scale: 0.1}
prior: {filter_illegal: true, demonstrations: 5}
train:
  episodes: 200
record: {every: 50, last: true, eval: true}   # recordings/ for rlnav render: episodes 50, 100, 150, 200
