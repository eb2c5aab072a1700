#!/usr/bin/env python3
"""Plots a sweep's learning curves (curves.csv of `rlnav sweep summarize`): greedy success and
return against training episodes (top) and against wall time (bottom), one line per
configuration: the interquartile mean across seeds with its 95% stratified-bootstrap band.
Usage: plot_sweep.py CURVES_CSV OUT_PNG
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(argv):
    if len(argv) != 3:
        sys.stderr.write("usage: plot_sweep.py CURVES_CSV OUT_PNG\n")
        return 2
    data = {}
    with open(argv[1], newline="") as f:
        for row in csv.DictReader(f):
            data.setdefault(row["group"], []).append(row)
    fig, axes = plt.subplots(2, 2, figsize=(14, 9))
    cmap = plt.get_cmap("tab10")
    for i, (name, rows) in enumerate(data.items()):
        color = cmap(i % 10)
        ep = [float(r["episode"]) for r in rows]
        wall = [float(r["wall_time_s"]) for r in rows]
        for col, (metric, label) in enumerate((("success", "greedy success (last 10 evaluations)"), ("return", "training return (last 10 episodes)"))):
            y = [float(r[metric + "_iqm"]) for r in rows]
            lo = [float(r[metric + "_lo"]) for r in rows]
            hi = [float(r[metric + "_hi"]) for r in rows]
            for row, x in enumerate((ep, wall)):
                ax = axes[row][col]
                ax.plot(x, y, color=color, label=name if row == 0 and col == 0 else None, linewidth=1.5)
                ax.fill_between(x, lo, hi, color=color, alpha=0.2, linewidth=0)
                ax.set_ylabel(label + ", IQM over seeds")
                ax.set_xlabel("training episode" if row == 0 else "wall time (s, mean over seeds)")
                ax.grid(alpha=0.3)
    fig.legend(loc="lower center", ncol=2, fontsize=8, frameon=False)
    fig.tight_layout(rect=(0, 0.08, 1, 1))
    fig.savefig(argv[2], dpi=110)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
