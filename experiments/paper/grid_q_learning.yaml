# The paper's tabular baseline on its 30x30 grid; parameters as Section IV gives them.
world: ../../worlds/paper30.yaml
seed: 0
agent:
  type: q_learning
  alpha: 0.85                 # paper: learning rate 0.85
  gamma: 0.8                  # paper: discount 0.8
  epsilon: {schedule: fixed, value: 0.2}   # paper: random action probability 0.2
reward: {goal: 10.0, collision: -10.0, step: -0.1, shaping: false}
train:
  episodes: 200               # the paper's budget; experiments/sweeps/paper_grid.yaml gives each algorithm its own
