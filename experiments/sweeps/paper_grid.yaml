# The paper's grid comparison as a sweep: `rlnav reproduce paper` runs it (locally or with
# --backend slurm) and writes the paper report; `rlnav sweep` runs it as any other sweep.
# Each algorithm has the budget it needs (docs/results/paper.md): the tabular
# learners with the paper's parameters never converge, so theirs is 100x the paper's 200
# episodes; the tuned baselines get about 3x the episodes they were measured to need; DDPG and
# TD3, which never converge either, 5x.
seeds: {count: 10}
variants:
  # The paper's algorithms, with the paper's parameters where it gives them.
  q_learning:
    config: ../paper/grid_q_learning.yaml
    set: {train.episodes: 20000}
    what: tabular Q-learning, the paper's parameters (epsilon 0.2, alpha 0.85, gamma 0.8)
    panel: the paper's algorithms
  sarsa:
    config: ../paper/grid_sarsa.yaml
    set: {train.episodes: 20000}
    what: tabular SARSA, the paper's parameters
    panel: the paper's algorithms
  dyna_q:
    config: ../paper/grid_dyna_q.yaml
    set: {train.episodes: 20000}
    what: tabular Dyna-Q (n = 25 planning steps), the paper's parameters
    panel: the paper's algorithms
  ddpg:
    config: ../paper/grid_ddpg.yaml
    set: {train.episodes: 1000}
    what: plain DDPG (uniform replay, Gaussian noise, no a priori knowledge)
    panel: the paper's algorithms
  td3:
    config: ../paper/grid_td3.yaml
    set: {train.episodes: 1000}
    what: TD3, no a priori knowledge
    panel: the paper's algorithms
  improved_ddpg:
    config: ../paper/grid_improved_ddpg.yaml
    set: {train.episodes: 300}
    what: DDPG + prioritized replay + OU noise + adaptive epsilon + a priori knowledge
    panel: [the paper's algorithms, ablations of the improved DDPG]  # the reference beside its ablations
  # Tuned baselines: the same learners with settings chosen for this task (how: docs/results/paper.md#tuned-baselines).
  q_learning_tuned:
    config: ../paper/grid_q_learning.yaml
    set: {train.episodes: 10000, env.tabular_state: cell, agent.gamma: 0.99, agent.q_init: 1.0,
          agent.epsilon: {schedule: fixed, value: 0.05}}
    what: Q-learning on the cell alone, gamma 0.99, optimistic Q = 1, epsilon 0.05
    panel: tuned baselines
  sarsa_tuned:
    config: ../paper/grid_sarsa.yaml
    set: {train.episodes: 10000, env.tabular_state: cell, agent.gamma: 0.99, agent.q_init: 1.0,
          agent.epsilon: {schedule: fixed, value: 0.0}}
    what: SARSA on the cell alone, gamma 0.99, optimistic Q = 1, greedy (exploration by optimism)
    panel: tuned baselines
  dyna_q_tuned:
    config: ../paper/grid_dyna_q.yaml
    set: {train.episodes: 2000, env.tabular_state: cell, agent.gamma: 0.99, agent.q_init: 1.0,
          agent.epsilon: {schedule: fixed, value: 0.05}}
    what: Dyna-Q on the cell alone, gamma 0.99, optimistic Q = 1, epsilon 0.05
    panel: tuned baselines
  ddpg_tuned:
    config: ../paper/grid_ddpg.yaml
    set: {train.episodes: 1000, agent.gamma: 0.99, agent.noise: {kind: gaussian, sigma: 0.5}}
    what: plain DDPG with gamma 0.99 and wider exploration noise (sigma 0.5)
    panel: tuned baselines
  # Ablations: one improved-DDPG component off at a time.
  improved_ddpg_no_per:
    config: ../paper/grid_improved_ddpg.yaml
    set: {train.episodes: 300, agent.replay.kind: uniform}
    what: improved DDPG with uniform replay
    panel: ablations of the improved DDPG
  improved_ddpg_no_ou:
    config: ../paper/grid_improved_ddpg.yaml
    set: {train.episodes: 300, agent.noise: {kind: gaussian, sigma: 0.3}}
    what: improved DDPG with Gaussian noise
    panel: ablations of the improved DDPG
  improved_ddpg_no_adaptive_eps:
    config: ../paper/grid_improved_ddpg.yaml
    set: {train.episodes: 300, agent.epsilon: {schedule: fixed, value: 0.0}}
    what: improved DDPG without epsilon-greedy (noise only)
    panel: ablations of the improved DDPG
  improved_ddpg_no_filter:
    config: ../paper/grid_improved_ddpg.yaml
    set: {train.episodes: 1000, prior.filter_illegal: false}
    what: improved DDPG without illegal-action filtering
    panel: ablations of the improved DDPG
  improved_ddpg_no_shaping:
    config: ../paper/grid_improved_ddpg.yaml
    set: {train.episodes: 300, reward.shaping: false}
    what: improved DDPG without reward shaping
    panel: ablations of the improved DDPG
  improved_ddpg_no_demos:
    config: ../paper/grid_improved_ddpg.yaml
    set: {train.episodes: 1000, prior.demonstrations: 0}
    what: improved DDPG without planner demonstrations
    panel: ablations of the improved DDPG
