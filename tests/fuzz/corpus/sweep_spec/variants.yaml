seeds: {count: 3}
max_attempts: 2
variants:
  a:
    config: c.yaml
    set: {train.episodes: 20}
    what: one
    panel: first
  b:
    config: d.yaml
    set: {agent.gamma: 0.9, train.episodes: 10}
