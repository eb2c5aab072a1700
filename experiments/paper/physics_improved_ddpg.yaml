# The paper's improved DDPG on the physics tier: the Bullet Burger through its lidar, IMU,
# ultrasonics, encoders and EKF (README, "The physics comparison").
world: ../../worlds/paper30.yaml
seed: 0
env: {tier: physics}
agent:
  type: ddpg
  hidden: 64
  actor_lr: 0.0001
  critic_lr: 0.0005
  gamma: 0.98
  tau: 0.005
  batch: 64
  buffer: 200000
  warmup: 1000
  action_l2: 0.1
  replay: {kind: prioritized, alpha: 0.6, beta0: 0.4, beta_steps: 100000}
  noise: {kind: ou, sigma: 0.3, theta: 0.15}
  epsilon: {schedule: adaptive, min: 0.0, max: 0.3, adapt_rate: 0.1}
reward: {goal: 10, collision: -10, progress: 0.0, time: -0.1, shaping: true, shaping_scale: 2.0}
prior: {filter_illegal: true, demonstrations: 5}
train: {episodes: 100, eval_every: 1}
record: {every: 0, last: true, eval: true}
