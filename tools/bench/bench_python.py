"""Python overhead and VectorEnv scaling (docs/python.md): grid steps from Python against the
C++ BM_GridStep, and physics VectorEnv throughput with 1 and 2 threads.

    PYTHONPATH=build/python /usr/bin/python3 tools/bench/bench_python.py
"""
import os
import time

import numpy as np

import rlnav

here = os.path.dirname(os.path.abspath(__file__))
world = os.path.join(here, "..", "..", "worlds", "paper30.yaml")


def median(xs):
    return float(np.median(xs))


def grid_step_us(reps=5, steps=20000):
    env = rlnav.make(world, tier="grid")
    acts = np.random.default_rng(0).integers(8, size=steps).tolist()
    out = []
    for _ in range(reps):
        env.reset(seed=0)
        t0 = time.perf_counter()
        for a in acts:
            _, _, term, trunc, _ = env.step(a)
            if term or trunc:
                env.reset()
        out.append((time.perf_counter() - t0) / steps * 1e6)
    return median(out)


def vector_steps_per_s(num_envs, threads, steps=300, reps=3):
    venv = rlnav.VectorEnv(world, num_envs=num_envs, tier="physics", threads=threads)
    venv.reset(seed=0)
    acts = np.random.default_rng(0).uniform(-1, 1, (steps, num_envs, 2)).astype(np.float32)
    out = []
    for _ in range(reps):
        t0 = time.perf_counter()
        for k in range(steps):
            venv.step(acts[k])
        out.append(steps * num_envs / (time.perf_counter() - t0))
    return median(out)


if __name__ == "__main__":
    print(f"grid env step from Python: {grid_step_us():.2f} us (median of 5 x 20000 steps)")
    single = rlnav.make(world, tier="physics")
    single.reset(seed=0)
    t0 = time.perf_counter()
    n = 0
    a = np.zeros(2, np.float32)
    while time.perf_counter() - t0 < 2.0:
        _, _, term, trunc, _ = single.step(a)
        n += 1
        if term or trunc:
            single.reset()
    print(f"physics env step from Python: {(time.perf_counter() - t0) / n * 1e6:.1f} us")
    for envs in (2, 4, 8):
        one, two = vector_steps_per_s(envs, 1), vector_steps_per_s(envs, 2)
        print(f"physics VectorEnv, {envs} envs: {one:.0f} steps/s on 1 thread, {two:.0f} on 2 ({two / one:.2f}x)")
