# The perturbation grid of `rlnav reproduce robustness` (docs/results/robustness.md): every policy of
# experiments/sweeps/robustness.yaml and each planner, unperturbed and under each env.randomize key at
# its strengths (weakest first; the acceptance looks at the middle one), on each task.
episodes: 50
# A planner drives the first variant's env (nominal: odometry), NAME@VARIANT another's (randomized:
# localized on the map); dwa costs ~10x a policy's episode, add it for a longer study.
planners: [pure_pursuit, pure_pursuit@randomized]
tasks:
  paper: {worlds: [../../worlds/paper30.yaml], random_pairs: false}
  heldout: {worlds: [../../worlds/heldout_rooms.yaml, ../../worlds/heldout_zigzag.yaml], random_pairs: true}
perturbations:
  action_delay_steps: [1, 2, 4]
  latency_s: [0.05, 0.1, 0.2]
  control_jitter_s: [0.005, 0.01, 0.02]
  wheel_gain_error: [[-0.03, 0.03], [-0.05, 0.05], [-0.1, 0.1]]
  wheel_radius_error: [[-0.02, 0.02], [-0.03, 0.03], [-0.06, 0.06]]
  mass_scale: [1.25, 1.5, 2]
  friction_scale: [0.8, 0.6, 0.4]
  lidar_models: [720x270]
  lidar_range_offset_m: [0.02, 0.05, 0.1]
  lidar_burst_prob: [0.1, 0.3, 0.6]
  lidar_yaw_offset_deg: [2, 5, 10]
  imu_gyro_bias: [[-0.001, 0.001], [-0.002, 0.002], [-0.005, 0.005]]
  obstacle_speed_scale: [1.25, 1.5, 2]
