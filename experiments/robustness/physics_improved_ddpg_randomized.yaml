# The improved DDPG trained on random start/goal pairs of paper30
# (experiments/paper/physics_improved_ddpg_random.yaml, everything else the same) under domain
# randomization (docs/environments.md#domain-randomization): each episode draws a late, jittered,
# miscalibrated robot with another lidar, so the policy meets the real one's differences in training
# (docs/results/robustness.md); and it localizes on the map.
world: ../../worlds/paper30.yaml
seed: 0
env:
  tier: physics
  starts: {random: true, min_geodesic_m: 2.0, clearance_m: 0.3}
  # The EKF's pose corrected by the scan matched to the known map each step, as a real TurtleBot
  # localizes on its map (AMCL): odometry alone drifts without bound under a wheel radius error or a
  # gyro bias, which no policy can undo (docs/environments.md#localization-on-the-map). The lidar's
  # mounting yaw is calibrated from the fixes on the way.
  localization: map
  # The 270-degree lidar leaves the back blind: those sectors are filled by rays on the known map
  # from the pose estimate, so the walls behind read the same with either lidar (docs/environments.md).
  blind_sectors: map
  # Ranges around a real TurtleBot3 over Wi-Fi: ROS 2 commands 0-260 ms late, a 50 Hz loop that
  # slips a physics step now and then, servos and wheels within a few percent of the URDF, payloads
  # to +50 %, a lidar mounted within 5 degrees, a gyro bias left after the OpenCR firmware's
  # calibration at boot. Delay and mount reach the robustness grid's middle strengths (2 steps,
  # 5 degrees): trained to 1 step and 3 degrees, the policies kept 60-88 % of their success there.
  randomize:
    action_delay_steps: [0, 2]
    latency_s: [0, 0.06]
    control_jitter_s: 0.005
    wheel_speed_noise: 0.03
    wheel_gain_error: [-0.05, 0.05]
    wheel_radius_error: [-0.03, 0.03]
    wheel_separation_error: [-0.05, 0.05]
    mass_scale: [0.8, 1.5]
    friction_scale: [0.6, 1.2]
    lidar_models: [360x360, 720x270]   # the Burger's LDS-01, or a Hokuyo-like 270-degree lidar
    lidar_range_offset_m: [-0.03, 0.03]
    lidar_range_scale_error: [-0.02, 0.02]
    lidar_burst_prob: 0.2
    lidar_yaw_offset_deg: [-5, 5]
    imu_gyro_bias: [-0.002, 0.002]
    imu_accel_bias: [-0.1, 0.1]
    obstacle_speed_scale: [0.7, 1.5]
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
