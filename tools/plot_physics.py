#!/usr/bin/env python3
"""Plots the physics comparison's learning curves (curves.csv of `rlnav reproduce physics`).

Top row: greedy success against training episodes, the paper's algorithms (left) and the
improved DDPG's ablations (right); bottom row: the same against wall time. Bands: 95%
bootstrap intervals across seeds from rlnav. Usage: plot_physics.py CURVES_CSV OUT_PNG
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def num(text):
    """A CSV field: empty means missing (docs/formats.md#run-results)."""
    return float(text) if text else float("nan")

PAPER = ("ddpg", "td3", "improved_ddpg")


def main(argv):
    if len(argv) != 3:
        sys.stderr.write("usage: plot_physics.py CURVES_CSV OUT_PNG\n")
        return 2
    data = {}
    with open(argv[1], newline="") as f:
        for row in csv.DictReader(f):
            data.setdefault(row["algorithm"], []).append(row)
    fig, axes = plt.subplots(2, 2, figsize=(14, 9), sharey=True)
    cmap = plt.get_cmap("tab10")
    for i, (name, rows) in enumerate(data.items()):
        rows = [r for r in rows if r["eval_success_mean"] != ""]
        if not rows:
            continue
        col = 0 if name in PAPER else 1
        colour = cmap(i % 10)
        width = 2.2 if name == "improved_ddpg" else 1.3
        for row_i, xkey in ((0, "episode"), (1, "wall_time_s_mean")):
            ax = axes[row_i][col]
            x = [num(r[xkey]) for r in rows]
            m = [num(r["eval_success_mean"]) for r in rows]
            lo = [num(r["eval_success_ci_low"]) for r in rows]
            hi = [num(r["eval_success_ci_high"]) for r in rows]
            ax.plot(x, m, color=colour, lw=width, label=name)
            ax.fill_between(x, lo, hi, color=colour, alpha=0.15, lw=0)
        if name == "improved_ddpg":  # the reference line in the ablation panels too
            for row_i, xkey in ((0, "episode"), (1, "wall_time_s_mean")):
                x = [num(r[xkey]) for r in rows]
                axes[row_i][1].plot(x, [num(r["eval_success_mean"]) for r in rows], color=colour, lw=2.2,
                                    label=name if row_i == 0 else None)
    axes[0][0].set_title("The paper's algorithms")
    axes[0][1].set_title("Improved DDPG ablations (one component off)")
    for ax in axes[0]:
        ax.set_xlabel("training episode")
    for ax in axes[1]:
        ax.set_xlabel("wall time (s, mean over seeds)")
    for row in axes:
        row[0].set_ylabel("greedy success across seeds")
        for ax in row:
            ax.set_ylim(-0.05, 1.05)
            ax.grid(alpha=0.3)
    axes[0][0].legend(loc="upper left", fontsize=9)
    axes[0][1].legend(loc="upper left", fontsize=8)
    fig.tight_layout()
    fig.savefig(argv[2], dpi=100)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
