#!/usr/bin/env python3
"""Plots a robustness study (robustness.csv of `rlnav reproduce robustness`).

One row of panels per task, one panel per perturbation key: success against strength (0: the
nominal robot), one line per policy, bars the 95% intervals rlnav wrote. Usage:
plot_robustness.py ROBUSTNESS_CSV OUT_PNG
"""
import csv
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def num(text):
    """A CSV field: empty means missing (docs/formats.md#run-results)."""
    return float(text) if text else float("nan")


def main(argv):
    if len(argv) != 3:
        sys.stderr.write("usage: plot_robustness.py ROBUSTNESS_CSV OUT_PNG\n")
        return 2
    rows = []
    with open(argv[1], newline="") as f:
        rows = list(csv.DictReader(f))
    tasks, keys, policies = [], [], []
    for r in rows:
        for lst, v in ((tasks, r["task"]), (policies, r["policy"])):
            if v not in lst:
                lst.append(v)
        if r["perturbation"] != "none" and r["perturbation"] not in keys:
            keys.append(r["perturbation"])
    if not keys:
        sys.stderr.write("plot_robustness.py: no perturbations in %s\n" % argv[1])
        return 1
    cols = min(len(keys), 5)
    per_task = int(math.ceil(len(keys) / cols))
    fig, axes = plt.subplots(per_task * len(tasks), cols, figsize=(3.2 * cols, 2.6 * per_task * len(tasks)),
                             squeeze=False, sharey=True)
    for ti, task in enumerate(tasks):
        for ki, key in enumerate(keys):
            ax = axes[ti * per_task + ki // cols][ki % cols]
            for pol in policies:
                pts = [r for r in rows if r["task"] == task and r["policy"] == pol and r["perturbation"] in ("none", key)]
                pts.sort(key=lambda r: int(r["strength"]))
                x = [int(r["strength"]) for r in pts]
                y = [num(r["success"]) for r in pts]
                lo = [max(0.0, v - num(r["ci_low"])) for v, r in zip(y, pts)]
                hi = [max(0.0, num(r["ci_high"]) - v) for v, r in zip(y, pts)]
                ax.errorbar(x, y, yerr=[lo, hi], marker="o", capsize=3, label=pol)
                ax.set_xticks(x)
                ax.set_xticklabels(["0"] + [r["value"] for r in pts[1:]], fontsize=7, rotation=20)
            ax.set_title("%s: %s" % (task, key), fontsize=9)
            ax.set_ylim(-0.05, 1.05)
            ax.grid(alpha=0.3)
        for ki in range(len(keys), per_task * cols):
            axes[ti * per_task + ki // cols][ki % cols].axis("off")
    axes[0][0].set_ylabel("success")
    axes[0][0].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(argv[2], dpi=90)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
