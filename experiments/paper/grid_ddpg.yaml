# Plain DDPG (Lillicrap et al. 2016) on the paper's grid: uniform replay, Gaussian action noise,
# no epsilon, no a priori knowledge. The actor's 2-D output picks the move nearest in angle.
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
  replay: {kind: uniform}
  noise: {kind: gaussian, sigma: 0.3}
  epsilon: {schedule: fixed, value: 0.0}
reward: {goal: 10.0, collision: -10.0, step: -0.1, shaping: false}
prior: {filter_illegal: false, demonstrations: 0}
train:
  episodes: 200
