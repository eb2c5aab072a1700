configs: [c.yaml, d.yaml]
random:
  samples: 4
  seed: 7
  params:
    agent.actor_lr: {log_uniform: [1.0e-5, 1.0e-3]}
    agent.gamma: {uniform: [0.9, 0.99]}
    agent.hidden: {choice: [32, 64]}
seeds: [1]
