"""A random policy on the physics tier: one episode, its outcome and return.

    PYTHONPATH=build/python /usr/bin/python3 tools/python/examples/random_rollout.py
"""
import os

import numpy as np

import rlnav

here = os.path.dirname(os.path.abspath(__file__))
world = os.path.join(here, "..", "..", "..", "worlds", "paper30.yaml")
env = rlnav.make(world, tier="physics")
obs, info = env.reset(seed=0)
rng = np.random.default_rng(0)
total = 0.0
while True:
    obs, reward, terminated, truncated, info = env.step(rng.uniform(-1, 1, 2).astype(np.float32))
    total += reward
    if terminated or truncated:
        break
print(f"{info['steps']} steps, {info['time_s']:.1f} s simulated, {info['path_m']:.2f} m driven, "
      f"outcome {info['outcome']}, return {total:.2f}")
