#!/usr/bin/env python3
"""Plots run folders' learning curves side by side (the CSV `rlnav plot` writes): greedy success
over the last 10 evaluations, training return and steps over the last 10 episodes, against
training episodes, one line per run.
Usage: plot_runs.py CURVES_CSV OUT_PNG
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def num(text):
    """A CSV field: empty means missing (docs/formats.md#run-results)."""
    return float(text) if text else float("nan")


def figure(curves_csv):
    """The figure of the CSV: three plots, one line per run in the order of the file."""
    runs = {}
    with open(curves_csv, newline="") as f:
        for row in csv.DictReader(f):
            runs.setdefault(row["run"], []).append(row)
    fig, axes = plt.subplots(1, 3, figsize=(18, 5.2), squeeze=False)
    cmap = plt.get_cmap("tab10")
    columns = (("success", "greedy success (last 10 evaluations)"),
               ("return", "training return (last 10 episodes)"),
               ("steps", "steps per episode (last 10 episodes)"))
    for i, (name, rows) in enumerate(runs.items()):
        x = [num(r["episode"]) for r in rows]
        for c, (key, ylabel) in enumerate(columns):
            ax = axes[0][c]
            ax.plot(x, [num(r[key]) for r in rows], "-" if i < 10 else "--", color=cmap(i % 10),
                    label=name if c == 0 else None, linewidth=1.5)
            ax.set_xlabel("training episode")
            ax.set_ylabel(ylabel)
            ax.grid(alpha=0.3)
    if runs:
        axes[0][0].legend(loc="best", fontsize=8)
    fig.tight_layout()
    return fig


def main(argv):
    if len(argv) != 3:
        sys.stderr.write("usage: plot_runs.py CURVES_CSV OUT_PNG\n")
        return 2
    figure(argv[1]).savefig(argv[2], dpi=100)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
