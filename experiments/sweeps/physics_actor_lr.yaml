# A physics-tier study (docs/sweeps.md): the improved DDPG's actor learning rate, 3 values x 3
# seeds, 40 episodes each; `rlnav sweep` runs it locally or with --backend slurm.
configs: [../paper/physics_improved_ddpg.yaml]
grid:
  agent.actor_lr: [5.0e-5, 1.0e-4, 2.0e-4]
  train.episodes: [40]
seeds: [0, 1, 2]
slurm: {time: "00:30:00"}
