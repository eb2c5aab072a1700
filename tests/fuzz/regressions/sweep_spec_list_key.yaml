configs: [c.yaml]
seeds: {count: 1}
variants:
  ? [a]
  : {agent.alpha: 0.5}
