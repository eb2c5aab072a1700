# Plain DDPG on the physics tier, the paper's baseline: the improved DDPG's network, rates and
# budget, with uniform replay, Gaussian noise, no epsilon-greedy and no a priori knowledge. Its
# reward has the same geodesic progress term (the task's own, progress: 2 per metre), so only
# the paper's improvements differ.
world: ../../worlds/paper30.yaml
seed: 0
env: {tier: physics}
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
  replay: {kind: uniform}
  noise: {kind: gaussian, sigma: 0.2}
reward: {goal: 10, collision: -10, progress: 2.0, time: -0.1, shaping: false}
prior: {filter_illegal: false, demonstrations: 0}
train: {episodes: 400, eval_every: 10, test_every: 0}
record: {every: 0, last: true, eval: true, lidar: true}
