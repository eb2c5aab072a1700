# The physics improved DDPG trained on random start/goal pairs of paper30
# (docs/results/physics.md#held-out-worlds): the same agent as physics_improved_ddpg.yaml, for generalisation to worlds no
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
# The filter gives unmapped lidar points (the moving obstacle) 1 s of worst-case motion (0.11 m
# at 0.11 m/s) and may back the robot out of their way; without (lead 0, forward only) the
# obstacle pinned waiting policies against the barrier's tip (docs/results/physics.md).
prior: {filter_illegal: true, filter_lead_s: 1.0, filter_reverse: true, demonstrations: 20}
# keep_best: the policy of one episode is often not that of the next (greedy success flips between
# evaluations): the run ends with the policy of its best test (20 episodes every 40, seeds apart
# from rlnav eval's).
train: {episodes: 600, eval_every: 10, test_every: 40, test_episodes: 20, keep_best: true}
record: {every: 0, last: true, eval: true, lidar: true}
