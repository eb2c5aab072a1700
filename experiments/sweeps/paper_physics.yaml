# The physics-tier comparison as a sweep: `rlnav reproduce physics` runs it (locally or with
# --backend slurm), then evaluates every final checkpoint on 100 episodes of the paper's start and
# goal and on 100 random pairs and writes the report (docs/results/physics.md).
seeds: {count: 5}
variants:
  ddpg:
    config: ../paper/physics_ddpg.yaml
    what: plain DDPG (geodesic progress reward, no a priori knowledge)
    panel: algorithms
  td3:
    config: ../paper/physics_td3.yaml
    what: TD3, the same reward and budget
    panel: algorithms
  improved_ddpg:
    config: ../paper/physics_improved_ddpg.yaml
    what: DDPG + prioritized replay + OU noise + adaptive epsilon + a priori knowledge
    panel: algorithms
  improved_ddpg_no_per:
    config: ../paper/physics_improved_ddpg.yaml
    set: {agent.replay.kind: uniform}
    what: uniform replay
    panel: ablations of the improved DDPG
  improved_ddpg_no_ou:
    config: ../paper/physics_improved_ddpg.yaml
    set: {agent.noise: {kind: gaussian, sigma: 0.2}}
    what: Gaussian noise
    panel: ablations of the improved DDPG
  improved_ddpg_no_adaptive_eps:
    config: ../paper/physics_improved_ddpg.yaml
    set: {agent.epsilon: {schedule: fixed, value: 0.0}}
    what: no epsilon-greedy
    panel: ablations of the improved DDPG
  improved_ddpg_no_filter:
    config: ../paper/physics_improved_ddpg.yaml
    set: {prior.filter_illegal: false}
    what: no illegal-action filter
    panel: ablations of the improved DDPG
  improved_ddpg_no_shaping:
    config: ../paper/physics_improved_ddpg.yaml
    set: {reward.shaping: false}
    what: no shaping (sparse goal, collision and time terms)
    panel: ablations of the improved DDPG
  improved_ddpg_no_demos:
    config: ../paper/physics_improved_ddpg.yaml
    set: {prior.demonstrations: 0}
    what: no demonstrations
    panel: ablations of the improved DDPG
