"""A small sweep from Python: plain and improved DDPG x three seeds on the paper's grid, trained
in C++, then a table of greedy success and episodes to converge.

    PYTHONPATH=build/python /usr/bin/python3 tools/python/examples/small_sweep.py [OUT_DIR]
"""
import os
import sys
import tempfile

import numpy as np

import rlnav

here = os.path.dirname(os.path.abspath(__file__))
configs = os.path.join(here, "..", "..", "..", "experiments", "paper")
out = sys.argv[1] if len(sys.argv) > 1 else tempfile.mkdtemp(prefix="rlnav_sweep_")
rows = []
for name in ("grid_ddpg", "grid_improved_ddpg"):
    for seed in range(3):
        s = rlnav.run(os.path.join(configs, name + ".yaml"), seed=seed, overrides={"train.episodes": 100},
                      out=os.path.join(out, f"{name}_seed{seed}"))
        run = rlnav.load_run(s["run_dir"])
        last = run["episodes"]["eval_success"][-50:]
        rows.append((name, seed, float(np.nanmean(last)), s["episodes_to_converge"], s["converged"]))
print(f"{'config':<18}{'seed':>5}{'success(last 50)':>18}{'episodes to converge':>22}")
for name, seed, succ, etc, conv in rows:
    print(f"{name:<18}{seed:>5}{succ:>18.2f}{etc if conv else 'never':>22}")
print(f"runs in {out}")
