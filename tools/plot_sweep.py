#!/usr/bin/env python3
"""Plots a sweep's learning curves (curves.csv of `rlnav sweep summarize`): one row of plots per
panel (the variants' `panel` key, a name or a list; one row when no variant names one) with greedy success and
training return against episodes and greedy success against wall time, one line per
configuration: the interquartile mean across seeds with its 95% stratified-bootstrap band.
Episodes are on a log axis when the budgets differ by more than 20x.
Usage: plot_sweep.py CURVES_CSV OUT_PNG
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
    """The figure of a curves.csv: one row of three plots per panel."""
    with open(curves_csv, newline="") as f:
        rows_in = list(csv.DictReader(f))
    # Panels in the order of the groups' first panels, then those that are only a second one; a
    # variant in several panels (the full method beside its ablations) is drawn in each.
    names = [(row.get("panel", "") or "").split("; ") for row in rows_in]
    order = [p[0] for p in names] + [q for p in names for q in p[1:]]
    panels = {p: {} for p in dict.fromkeys(order)}  # panel -> group -> rows, in the order of the file
    for row, ps in zip(rows_in, names):
        for panel in ps:
            panels[panel].setdefault(row["group"], []).append(row)
    if not panels:
        panels[""] = {}
    last = [num(rows[-1]["episode"]) for groups in panels.values() for rows in groups.values()]
    log_x = bool(last) and max(last) > 20 * min(last)
    fig, axes = plt.subplots(len(panels), 3, figsize=(18, 5.2 * len(panels)), squeeze=False)
    cmap = plt.get_cmap("tab10")
    columns = (("success", "episode", "greedy success, last 10 evaluations", "training episode"),
               ("return", "episode", "return, last 10 episodes (* shaped)", "training episode"),
               ("success", "wall_time_s", "greedy success, last 10 evaluations", "wall time (s, mean over seeds)"))
    for r, (panel, groups) in enumerate(panels.items()):
        for i, (name, rows) in enumerate(groups.items()):
            color = cmap(i % 10)
            style = "-" if i < 10 else "--"
            # Shaped and unshaped returns are not comparable: the return column marks the shaped ones.
            shaped = rows[0].get("shaped") == "1"
            for c, (metric, xkey, ylabel, xlabel) in enumerate(columns):
                ax = axes[r][c]
                x = [num(q[xkey]) for q in rows]
                y = [num(q[metric + "_iqm"]) for q in rows]
                lo = [num(q[metric + "_lo"]) for q in rows]
                hi = [num(q[metric + "_hi"]) for q in rows]
                label = name if c == 0 else (name + " *" if c == 1 and shaped else None)
                ax.plot(x, y, style, color=color, label=label, linewidth=1.5)
                ax.fill_between(x, lo, hi, color=color, alpha=0.15, linewidth=0)
                ax.set_ylabel(ylabel + ", IQM over seeds")
                ax.set_xlabel(xlabel)
                if log_x:
                    ax.set_xscale("log")
                ax.grid(alpha=0.3)
        axes[r][0].set_title(panel if panel else "all configurations", loc="left", fontsize=11)
        axes[r][0].legend(loc="best", fontsize=8)
        if any(rows[0].get("shaped") == "1" for rows in groups.values()):
            axes[r][1].legend(loc="best", fontsize=7, title="* shaped return", title_fontsize=7)
    fig.tight_layout()
    return fig


def main(argv):
    if len(argv) != 3:
        sys.stderr.write("usage: plot_sweep.py CURVES_CSV OUT_PNG\n")
        return 2
    figure(argv[1]).savefig(argv[2], dpi=100)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
