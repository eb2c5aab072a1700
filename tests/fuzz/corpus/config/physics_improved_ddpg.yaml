agent.gamma=0.9
train.episodes=3

%%
world: w.yaml
# The paper's improved DDPG on the physics tier: the Bullet Burger through its lidar, IMU,
# ultrasonics, encoders and EKF (docs/results/physics.md). DDPG + prioritized replay
# + OU noise + adaptive epsilon + a priori knowledge: the lidar-based illegal-action filter,
# potential-based shaping from the geodesic distance, and pure-pursuit demonstrations along A*.
seed: 0
env: {tier: physics}
agent:
  type: ddpg
  hidden: 64
  actor_lr: 0.0001
  critic_lr: 0.0005
  gamma: 0.99                 # 10 s of look-ahead at 0.1 s steps
  tau: 0.005
  batch: 64
  buffer: 200000
  # No updates until the learner's own episodes are in the buffer: updating on the 20
  # demonstrations alone let the critic extrapolate to actions they never took (Q grew to 600
  # against returns of 30) and the policy never recovered.
  warmup: 20000
  action_l2: 0.01             # 0.1 held the actor near a0 = 0, half speed
  replay: {kind: prioritized, alpha: 0.6, beta0: 0.4, beta_steps: 100000}
  noise: {kind: ou, sigma: 0.15, theta: 0.15}
  epsilon: {schedule: adaptive, min: 0.0, max: 0.1, adapt_rate: 0.1}
# progress 0: the geodesic progress signal comes from the shaping prior, Phi = 2 (D - d).
reward: {goal: 10, collision: -10, progress: 0.0, time: -0.1, shaping: true, shaping_scale: 2.0}
prior: {filter_illegal: true, demonstrations: 20}
train: {episodes: 400, eval_every: 10, test_every: 0}
record: {every: 0, last: true, eval: true, lidar: true}
