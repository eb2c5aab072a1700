configs: [c.yaml]
grid:
  agent.actor_lr: [5.0e-5, 1.0e-4, 2.0e-4]
  train.episodes: [40]
seeds: [0, 1, 2]
slurm: {time: "00:30:00", cpus_per_task: 2, mem: 2G, partition: p, extra: ["--exclusive"], pack: 2}
