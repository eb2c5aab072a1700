# The generalization study (docs/results/generalization.md): `rlnav reproduce generalization` trains
# these variants (locally or with --backend slurm), then evaluates every final checkpoint, and the
# classical planners, on each held-out suite of experiments/generalization/suites.yaml.
seeds: {count: 3}
variants:
  generalist:
    config: ../generalization/generalist.yaml
    what: the improved DDPG trained on generated worlds only, a fresh world per episode
    panel: policies
  paper_trained:
    config: ../paper/physics_improved_ddpg_random.yaml
    what: the improved DDPG trained on random pairs of paper30 alone (zero-shot elsewhere)
    panel: policies
