# TD3 (Fujimoto et al. 2018) on the physics tier: twin critics, target policy smoothing and a
# delayed actor; otherwise physics_ddpg.yaml (network, rates, budget, the task's geodesic
# progress reward, no a priori knowledge).
world: ../../worlds/paper30.yaml
seed: 0
env: {tier: physics}
agent:
  type: td3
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
