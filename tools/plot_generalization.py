#!/usr/bin/env python3
"""Plots success against BARN's difficulty (generalization_worlds.csv of `rlnav reproduce generalization`).

One row of panels per robot of the BARN suites, one panel per difficulty metric: the worlds cut into
five bins of equal count by the metric, each method's success over the bin's episodes (every seed
pooled) at the bin's median metric. Usage: plot_generalization.py WORLDS_CSV OUT_PNG
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

METRICS = [
    ("closest_wall_m", "distance to the closest obstacle (m)"),
    ("visibility_m", "average visibility (m)"),
    ("dispersion", "dispersion"),
    ("characteristic_dimension_m", "characteristic dimension (m)"),
    ("tortuosity", "tortuosity"),
]
BINS = 5


def main(argv):
    if len(argv) != 3:
        sys.stderr.write("usage: plot_generalization.py WORLDS_CSV OUT_PNG\n")
        return 2
    with open(argv[1], newline="") as f:
        rows = [r for r in csv.DictReader(f) if r["group"]]
    if not rows:
        sys.stderr.write("plot_generalization.py: no BARN rows in %s\n" % argv[1])
        return 1
    groups, methods = [], []
    for r in rows:
        for lst, v in ((groups, r["group"]), (methods, r["method"])):
            if v not in lst:
                lst.append(v)
    fig, axes = plt.subplots(len(groups), len(METRICS), figsize=(3.3 * len(METRICS), 2.8 * len(groups)),
                             squeeze=False, sharey=True)
    for gi, group in enumerate(groups):
        for mi, (metric, label) in enumerate(METRICS):
            ax = axes[gi][mi]
            for method in methods:
                # A world's episodes pooled over suites and seeds, then the worlds binned by the metric.
                per_world = {}
                for r in rows:
                    if r["group"] != group or r["method"] != method or not r[metric]:
                        continue
                    w = per_world.setdefault(r["world"], [float(r[metric]), 0, 0])
                    w[1] += int(r["successes"])
                    w[2] += int(r["episodes"])
                pts = sorted(per_world.values())
                if not pts:
                    continue
                xs, ys = [], []
                for b in range(BINS):
                    part = pts[b * len(pts) // BINS:(b + 1) * len(pts) // BINS]
                    if not part:
                        continue
                    xs.append(part[len(part) // 2][0])
                    ys.append(sum(p[1] for p in part) / max(1, sum(p[2] for p in part)))
                ax.plot(xs, ys, marker="o", label=method)
            ax.set_title("%s: %s" % (group, metric), fontsize=9)
            ax.set_xlabel(label, fontsize=8)
            ax.set_ylim(-0.05, 1.05)
            ax.grid(alpha=0.3)
        axes[gi][0].set_ylabel("success")
    axes[0][0].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(argv[2], dpi=100)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
