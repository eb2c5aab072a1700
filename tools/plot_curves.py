#!/usr/bin/env python3
"""Plots learning curves written by `rlnav reproduce paper` (curves.csv) into one PNG.

Left: mean training return per episode (the paper's Figure 4); right: greedy success per episode.
Bands are the 95% bootstrap intervals computed by rlnav. Usage: plot_curves.py CURVES_CSV OUT_PNG
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(argv):
    if len(argv) != 3:
        sys.stderr.write("usage: plot_curves.py CURVES_CSV OUT_PNG\n")
        return 2
    data = {}
    with open(argv[1], newline="") as f:
        for row in csv.DictReader(f):
            data.setdefault(row["algorithm"], []).append(row)
    fig, axes = plt.subplots(1, 2, figsize=(14, 5.5))
    cmap = plt.get_cmap("tab20")
    for i, (name, rows) in enumerate(data.items()):
        ep = [int(r["episode"]) for r in rows]
        colour = cmap(i % 20)
        style = "-" if not name.startswith("improved_ddpg_no_") else "--"
        width = 2.2 if name == "improved_ddpg" else 1.2
        for ax, key in ((axes[0], "return"), (axes[1], "eval_success")):
            m = [float(r[key + "_mean"]) for r in rows]
            lo = [float(r[key + "_ci_low"]) for r in rows]
            hi = [float(r[key + "_ci_high"]) for r in rows]
            ax.plot(ep, m, style, color=colour, lw=width, label=name)
            ax.fill_between(ep, lo, hi, color=colour, alpha=0.15, lw=0)
    axes[0].set_title("Mean return per training episode")
    axes[0].set_xlabel("episode")
    axes[0].set_ylabel("return")
    axes[1].set_title("Greedy success after each episode")
    axes[1].set_xlabel("episode")
    axes[1].set_ylabel("success rate across seeds")
    axes[1].set_ylim(-0.05, 1.05)
    for ax in axes:
        ax.grid(alpha=0.3)
    axes[1].legend(loc="center left", bbox_to_anchor=(1.01, 0.5), fontsize=8)
    fig.tight_layout()
    fig.savefig(argv[2], dpi=110)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
