# The robustness study (docs/results/robustness.md): `rlnav reproduce robustness` runs it (locally or
# with --backend slurm), then evaluates every final checkpoint, and the classical planners, under each
# perturbation of experiments/robustness/perturbations.yaml and writes the table and plot.
seeds: {count: 3}
variants:
  nominal:
    config: ../paper/physics_improved_ddpg_random.yaml
    what: the improved DDPG on random pairs of paper30, the nominal robot
    panel: policies
  randomized:
    config: ../robustness/physics_improved_ddpg_randomized.yaml
    what: the same under env.randomize
    panel: policies
