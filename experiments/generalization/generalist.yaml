# The generalist (docs/results/generalization.md): the physics improved DDPG of
# physics_improved_ddpg_random.yaml trained on generated worlds only, a fresh one per episode
# (docs/worlds.md#training-on-generated-worlds): no BARN world and no shipped held-out world in training.
# `world` gives the robot, sensors and physics rates only; it is not trained on.
world: ../../worlds/paper30.yaml
seed: 0
env:
  tier: physics
  starts: {random: true, min_geodesic_m: 2.0, clearance_m: 0.3}
  worlds:
    generate:
      kinds: [cave, rooms, maze, pillars, corridor]
      seed: 1
      params:
        cave: {fill: [0.25, 0.4], moving: [0, 1]}
        rooms: {door: [2, 4], blocks: [0, 4], moving: [0, 1]}
        maze: {corridor: [2, 4], braid: [0, 0.5]}
        pillars: {density: [0.05, 0.2], moving: [0, 1]}
        corridor: {folds: [2, 5], gap: [3, 8], moving: [0, 1]}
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
# keep_best: the run ends with the policy of its best test (40 episodes on fresh generated worlds every
# 100 episodes, random pairs, seeds apart from rlnav eval's); record: the last episode, its world
# beside it.
train: {episodes: 4000, eval_every: 20, test_every: 100, test_episodes: 40, keep_best: true}
record: {every: 0, last: true, eval: false, lidar: false}
