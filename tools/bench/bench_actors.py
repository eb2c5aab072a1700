"""Parallel actors (docs/results/benchmarks.md#parallel-actors): whole training runs of a config
with train.actors = 1 and 2, their env steps per wall second, and what the schedule does to sample
efficiency (the first test at or above a success rate: its episode, training steps and wall time;
the kept policy; `rlnav eval` of the final checkpoint).

    python3 tools/bench/bench_actors.py --out /tmp/actors --seeds 0 1 2
    python3 tools/bench/bench_actors.py --config experiments/generalization/generalist.yaml \\
        --seeds 0 --actors 2 --threshold 0.9 --eval-episodes 0 --out /tmp/actors_gen

Runs one at a time (timings of runs side by side would mean nothing); a folder that holds a
finished run is read, not run again.
"""
import argparse
import csv
import json
import os
import subprocess
import sys

here = os.path.dirname(os.path.abspath(__file__))
root = os.path.normpath(os.path.join(here, "..", ".."))


def run(rlnav, config, seed, k, out):
    d = os.path.join(out, f"k{k}_s{seed}")
    if not os.path.exists(os.path.join(d, "summary.json")):
        subprocess.run([rlnav, "run", config, "--seed", str(seed), "--set", f"train.actors={k}", "--out", d, "--quiet"],
                       check=True)
    return d


def first_test_at(d, threshold):
    steps, wall = {}, {}
    total = 0
    with open(os.path.join(d, "episodes.csv")) as f:
        for r in csv.DictReader(f):
            total += int(r["steps"])
            steps[int(r["episode"])] = total
            wall[int(r["episode"])] = float(r["wall_time_s"])
    with open(os.path.join(d, "eval.csv")) as f:
        for r in csv.DictReader(f):
            if float(r["success_rate"]) >= threshold:
                e = int(r["episode"])
                return e, steps[e], wall[e]
    return None, None, None


def evaluate(rlnav, d, episodes):
    if episodes <= 0:
        return "-"
    out = subprocess.run([rlnav, "eval", os.path.join(d, "checkpoint.bin"), "--episodes", str(episodes), "--json"],
                         check=True, capture_output=True, text=True).stdout
    j = json.loads(out)
    return f"{round(j['success_rate'] * j['episodes'])}/{j['episodes']}"


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--config", default=os.path.join(root, "experiments", "paper", "physics_improved_ddpg.yaml"))
    p.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2])
    p.add_argument("--actors", type=int, nargs="+", default=[1, 2])
    p.add_argument("--threshold", type=float, default=1.0, help="the test success rate that counts as reached")
    p.add_argument("--eval-episodes", type=int, default=50)
    p.add_argument("--rlnav", default=os.path.join(root, "build", "bin", "rlnav"))
    p.add_argument("--out", required=True)
    a = p.parse_args()
    os.makedirs(a.out, exist_ok=True)
    print("| seed | actors | env steps | wall s | CPU s | env steps/s | first test >= %g: episode, training steps, wall s "
          "| kept policy (test) | eval |" % a.threshold)
    print("|---|---|---|---|---|---|---|---|---|")
    for s in a.seeds:
        for k in a.actors:
            d = run(a.rlnav, a.config, s, k, a.out)
            with open(os.path.join(d, "summary.json")) as f:
                j = json.load(f)
            e, st, w = first_test_at(d, a.threshold)
            reached = f"{e}, {st:,}, {w:.1f}" if e else "not reached"
            kept = j.get("kept_policy_episode")
            kept_s = f"{kept} ({j['kept_policy_test_success']:.3g})" if kept else "-"
            print(f"| {s} | {k} | {j['env_steps']:,} | {j['wall_time_s']:.1f} | {j['cpu_time_s']:.1f} | "
                  f"{j['steps_per_second']:,.0f} | {reached} | {kept_s} | {evaluate(a.rlnav, d, a.eval_episodes)} |")
            sys.stdout.flush()


if __name__ == "__main__":
    main()
