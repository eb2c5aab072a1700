# The paper's improved DDPG on the physics tier: the Bullet Burger through its lidar, IMU,
# ultrasonics, encoders and EKF (docs/results/physics.md). DDPG + prioritized replay
# + OU noise + adaptive epsilon + a priori knowledge: the lidar-based illegal-action filter,
# potential-based shaping from the geodesic distance, and pure-pursuit demonstrations along A*.
world: ../../worlds/paper30.yaml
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
# The filter gives unmapped lidar points (the moving obstacle) 1 s of worst-case motion (0.11 m
# at 0.11 m/s) and may back the robot out of their way; without (lead 0, forward only) the
# obstacle pinned waiting policies against the barrier's tip (docs/results/physics.md).
prior: {filter_illegal: true, filter_lead_s: 1.0, filter_reverse: true, demonstrations: 20}
# keep_best: the policy of one episode is often not that of the next (greedy success flips between
# evaluations): the run ends with the policy of its best test (20 episodes every 40, seeds apart
# from rlnav eval's).
train: {episodes: 400, eval_every: 10, test_every: 40, test_episodes: 20, keep_best: true}
record: {every: 0, last: true, eval: true, lidar: true}
