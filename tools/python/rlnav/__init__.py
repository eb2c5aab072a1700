"""rlnav from Python: the grid and physics environments with the Gymnasium API, a vectorized
env stepped in C++ threads, the sensors, and runs (docs/python.md).

    import rlnav
    env = rlnav.make("worlds/paper30.yaml", tier="physics")
    obs, info = env.reset(seed=0)
    obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
"""
import csv
import json
import math
import os

import numpy as np

from . import _core, _paths
from ._core import InputError, NoAnswer

__all__ = ["make", "Env", "VectorEnv", "run", "resume", "load_run", "eval", "InputError", "NoAnswer", "spaces"]

try:  # real Gymnasium spaces and registration when it is installed; our own small ones otherwise
    import gymnasium as _gym
    from gymnasium import spaces as _gym_spaces
except ImportError:  # pragma: no cover - depends on the machine
    _gym = None
    _gym_spaces = None


class _Space:
    """What the small spaces below share: a seedable generator and `x in space`."""

    _rng = None

    def seed(self, seed=None):
        self._rng = np.random.default_rng(seed)

    def _rng_for(self, seed):
        if seed is not None:
            return np.random.default_rng(seed)
        if self._rng is None:
            self._rng = np.random.default_rng()
        return self._rng

    def __contains__(self, x):
        return self.contains(x)


class _Box(_Space):
    """A box of float32 values (the subset of gymnasium.spaces.Box rlnav needs)."""

    def __init__(self, low, high, dtype=np.float32):
        self.low = np.asarray(low, dtype=dtype)
        self.high = np.asarray(high, dtype=dtype)
        self.shape = self.low.shape
        self.dtype = np.dtype(dtype)

    def sample(self, seed=None):
        rng = self._rng_for(seed)
        lo = np.where(np.isfinite(self.low), self.low, -1e6)
        hi = np.where(np.isfinite(self.high), self.high, 1e6)
        return rng.uniform(lo, hi).astype(self.dtype)

    def contains(self, x):
        x = np.asarray(x)
        return x.shape == self.shape and bool(np.all(x >= self.low) and np.all(x <= self.high))

    def __repr__(self):
        return f"Box({self.low.min()}, {self.high.max()}, {self.shape}, {self.dtype})"


class _Discrete(_Space):
    """n actions 0..n-1 (the subset of gymnasium.spaces.Discrete rlnav needs)."""

    def __init__(self, n):
        self.n = int(n)
        self.shape = ()
        self.dtype = np.dtype(np.int64)

    def sample(self, seed=None):
        rng = self._rng_for(seed)
        return int(rng.integers(self.n))

    def contains(self, x):
        try:
            return 0 <= int(x) < self.n and float(x) == int(x)
        except (TypeError, ValueError):
            return False

    def __repr__(self):
        return f"Discrete({self.n})"


class _MultiDiscrete(_Space):
    """One Discrete(n) per env of a vector env (the subset of gymnasium.spaces.MultiDiscrete rlnav needs)."""

    def __init__(self, nvec):
        self.nvec = np.asarray(nvec, dtype=np.int64)
        self.shape = self.nvec.shape
        self.dtype = np.dtype(np.int64)

    def sample(self, seed=None):
        rng = self._rng_for(seed)
        return rng.integers(self.nvec).astype(np.int64)

    def contains(self, x):
        x = np.asarray(x)
        return x.shape == self.shape and x.dtype.kind in "iu" and bool(np.all(x >= 0) and np.all(x < self.nvec))

    def __repr__(self):
        return f"MultiDiscrete({self.nvec})"


def _batch(space, n):
    """num_envs copies of a single env's space, as gymnasium.vector.utils.batch_space makes them."""
    if _gym is not None:
        from gymnasium.vector.utils import batch_space
        return batch_space(space, n)
    if isinstance(space, _Discrete):
        return _MultiDiscrete([space.n] * n)
    return _Box(np.broadcast_to(space.low, (n,) + space.shape), np.broadcast_to(space.high, (n,) + space.shape),
                dtype=space.dtype)


class spaces:  # noqa: N801 - a namespace like gymnasium.spaces
    Box = _gym_spaces.Box if _gym_spaces else _Box
    Discrete = _gym_spaces.Discrete if _gym_spaces else _Discrete


class _Closed:
    """Stands for the C++ env after close(): every use says so."""

    def __init__(self, what):
        self._what = what

    def __getattr__(self, name):
        raise RuntimeError(f"this {self._what} is closed (close() was called); make a new one")


_U64 = 2**64


def _uint64(value, what):
    """A seed in 0..2^64-1 as an int, else InputError (pybind11 would raise TypeError)."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)) or not 0 <= int(value) < _U64:
        raise InputError(f"{what} {value!r}: must be an int in 0..{_U64 - 1}")
    return int(value)


def _index(value, what, n):
    """An action index in 0..n-1 as an int, else InputError."""
    if n <= 0:
        raise InputError("this env takes an action vector (Box), not an index")
    if not 0 <= int(value) < n:
        raise InputError(f"{what} {int(value)} out of range 0..{n - 1}")
    return int(value)


def _overrides(overrides):
    """{"agent.alpha": 0.5} or ["agent.alpha=0.5"] as the CLI's --set strings (values as YAML)."""
    if overrides is None:
        return []
    if isinstance(overrides, dict):
        # JSON is YAML: numbers, booleans, strings, lists and mappings keep their types.
        return [f"{k}={json.dumps(v)}" for k, v in overrides.items()]
    if isinstance(overrides, (list, tuple)):
        return [str(o) for o in overrides]
    raise InputError("overrides: expected a dict or a list of 'key=value' strings")


def _path(p):
    return "" if p is None else os.fspath(p)


def _spaces_of(spec):
    obs = spaces.Box(spec["observation_low"], spec["observation_high"], dtype=np.float32)
    if spec["num_actions"] > 0:
        act = spaces.Discrete(spec["num_actions"])
    else:
        act = spaces.Box(spec["action_low"], spec["action_high"], dtype=np.float32)
    return obs, act


_EnvBase = _gym.Env if _gym else object


class Env(_EnvBase):
    """One environment with the Gymnasium API. Grid tier: Discrete(8) moves; physics tier: a
    Box(-1, 1, (2,)) action mapped to (v, omega). Observations are float32 vectors whose element
    names are `observation_names`.

    Seeding: reset(seed=s) starts a stream of episode seeds, reset() takes the stream's next one;
    an env never reset with a seed starts from the stream of seed 0, so unseeded runs are
    reproducible too (Gymnasium draws OS entropy there instead).
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 10}

    def __init__(self, world=None, tier=None, config=None, overrides=None, render_mode=None,
                 width=640, height=480, camera="top"):
        if render_mode not in (None, "rgb_array"):
            raise InputError(f"render_mode {render_mode!r}: only 'rgb_array'")
        # A tier not given leaves a config's env.tier alone (a world alone is the grid tier).
        self._core = _core.Env(_path(world), tier or "", _path(config), _overrides(overrides))
        self._spec = self._core.spec
        self.observation_space, self.action_space = _spaces_of(self._spec)
        self.observation_names = list(self._spec["observation_names"])
        self.action_names = list(self._spec["action_names"])
        self.tier = self._spec["tier"]
        self.render_mode = render_mode
        self._size = (width, height, camera)
        self.metadata = dict(self.metadata, render_fps=round(1.0 / self._spec["control_dt"]))

    if _gym is None:
        # What gymnasium.Env gives, for machines without Gymnasium (Debian 12 has none).
        spec = None

        @property
        def unwrapped(self):
            return self

        @property
        def np_random(self):
            if self._np_random is None:
                self._np_random = np.random.default_rng()
            return self._np_random

    _np_random = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False

    def __repr__(self):
        state = "closed" if isinstance(self._core, _Closed) else os.path.basename(self._core.world)
        return f"<rlnav.Env {self.tier} tier, {state}>"

    @property
    def world(self):
        return self._core.world

    @property
    def control_dt(self):
        return self._spec["control_dt"]

    def reset(self, seed=None, options=None):
        if options:
            raise InputError(f"reset: options {sorted(options)} are not supported")
        if seed is not None:
            seed = _uint64(seed, "reset: seed")
        if _gym:
            super().reset(seed=seed)
        elif seed is not None:
            self._np_random = np.random.default_rng(seed)
        return self._core.reset(seed)

    def step(self, action):
        n = self._spec["num_actions"]
        if isinstance(action, (int, np.integer)) and not isinstance(action, (bool, np.bool_)):
            return self._core.step(_index(action, "action", n))
        a = np.asarray(action)
        if a.dtype.kind in "iu" and a.ndim == 0:
            return self._core.step(_index(a, "action", n))
        if n > 0:
            # Not "shape (2,)": the grid tier takes one of its moves.
            raise InputError(f"action {action!r}: the grid tier takes an integer in 0..{n - 1} (one of its {n} moves)")
        return self._core.step(np.asarray(a, dtype=np.float32))

    def render(self):
        if self.render_mode != "rgb_array":
            return None
        w, h, cam = self._size
        return self._core.render(w, h, cam)

    def render_rgb(self, width=640, height=480, camera="top"):
        """An RGB frame (height x width x 3, uint8) of the current state, whatever render_mode."""
        return self._core.render(width, height, camera)

    def sense(self):
        """Every sensor's reading at the current state (physics tier), with the keys of
        `rlnav sense --json` (docs/formats.md#sensor-json): lidar, ultrasonic, imu, encoders, the
        true pose and the state vector; lists of numbers as float64 arrays, no return +inf."""
        return self._core.sense()

    def place(self, x, y, yaw=0.0):
        """Put the robot at rest at a pose (metres, radians) without stepping time; returns
        (obs, info) there. Physics tier."""
        return self._core.place(float(x), float(y), float(yaw))

    @property
    def reference_length_m(self):
        """The episode's shortest path in metres, SPL's reference (docs/metrics.md#spl)."""
        return self._core.reference_length_m

    @property
    def reference_time_s(self):
        """That path at the robot's top speed in seconds, the time ratio's reference (docs/metrics.md#time-ratio)."""
        return self._core.reference_time_s

    def close(self):
        self._core = _Closed("env")


def make(world=None, tier=None, config=None, overrides=None, **kwargs):
    """An env for a world file (tier "grid" or "physics"), or for a run config (its env: section,
    reward and prior), with CLI-style overrides: {"reward.shaping": True}."""
    return Env(world=world, tier=tier, config=config, overrides=overrides, **kwargs)


class VectorEnv:
    """num_envs envs stepped together in C++ on `threads` threads with the GIL released.

    reset(seed=None | int | list): an int seeds env i with seed + i, a list one seed per env,
    None continues each env's seed stream. Autoreset is same-step (as Gymnasium < 1.0's vector
    envs and Stable-Baselines3): when env i's episode ends, step() returns the first observation
    of its next episode and infos["final_observation"][i] (with infos["_final_observation"][i]
    True) holds the last one of the episode that ended; rewards, terminated and truncated are
    the ended episode's."""

    def __init__(self, world=None, num_envs=2, tier=None, config=None, overrides=None, threads=0):
        if not 0 <= int(threads) <= 256:
            raise InputError(f"threads {int(threads)}: must be in 0..256 (0: one per core)")
        self._core = _core.VectorEnv(_path(world), int(num_envs), tier or "", _path(config), _overrides(overrides),
                                     int(threads))
        spec = self._core.spec
        self.num_envs = self._core.num_envs
        self.threads = self._core.threads
        self.single_observation_space, self.single_action_space = _spaces_of(spec)
        self.observation_space = _batch(self.single_observation_space, self.num_envs)
        self.action_space = _batch(self.single_action_space, self.num_envs)
        self.observation_names = list(spec["observation_names"])
        self.tier = spec["tier"]
        self._num_actions = spec["num_actions"]

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False

    def __repr__(self):
        state = "closed" if isinstance(self._core, _Closed) else f"{self.threads} threads"
        return f"<rlnav.VectorEnv {self.num_envs} x {self.tier} tier, {state}>"

    def reset(self, seed=None, options=None):
        if options:
            raise InputError(f"reset: options {sorted(options)} are not supported")
        if seed is None:
            seeds = []
        elif isinstance(seed, (int, np.integer)):
            # seed + i wraps at 2^64 like every seed arithmetic in rlnav: 2^64 - 1 is a valid seed too.
            seeds = [(_uint64(seed, "reset: seed") + i) % _U64 for i in range(self.num_envs)]
        else:
            seeds = [_uint64(s, "reset: seed") for s in seed]
        return self._core.reset(seeds)

    def step(self, actions):
        a = np.asarray(actions)
        if self._num_actions > 0 and a.dtype.kind not in "iu":
            raise InputError(f"actions {actions!r}: the grid tier takes integers in 0..{self._num_actions - 1}, one per env")
        if a.dtype.kind not in "iu":
            a = np.asarray(a, dtype=np.float32)
        return self._core.step(a)

    def render(self, index=0, width=640, height=480, camera="top"):
        return self._core.render(int(index), width, height, camera)

    def close(self):
        self._core = _Closed("vector env")


def _train(config, sets, out, quiet, progress, resume="", allow_config_change=False):
    if progress is not None and progress is not True and not callable(progress):
        raise InputError("progress: expected None, True (the progress line on stderr) or a callable(dict)")
    cb = progress if callable(progress) else None
    r = _core.run(_path(config), sets, _path(out), bool(quiet) and progress is not True, resume,
                  bool(allow_config_change), cb)
    if r["interrupted"]:
        # Stopped like the CLI: a checkpoint is written, the run continues from it.
        raise KeyboardInterrupt(f"interrupted at {r['stopped_at']}: checkpoint written in {r['run_dir']}; "
                                f"continue with rlnav.resume({r['run_dir']!r}) or rlnav run --resume {r['run_dir']}")
    with open(_core.run_dir(r["run_dir"])["summary"]) as f:  # a resume of a finished run has it too
        s = json.load(f)
    s["run_dir"] = r["run_dir"]
    return s


def run(config, seed=None, overrides=None, out=None, quiet=True, progress=None):
    """Trains in C++ (as `rlnav run`) and returns the run's summary.json as a dict, with the
    run folder under "run_dir". progress: True prints the CLI's progress line on stderr; a
    callable gets {"episode", "episodes", "success", "evaluations", "kept_episode",
    "kept_success"} after every episode (an exception it raises stops the run, checkpoint
    written, and is raised). Ctrl-C (SIGINT) or SIGTERM stops the run as the CLI does: a
    checkpoint is written and KeyboardInterrupt is raised, naming how to resume."""
    sets = _overrides(overrides)
    if seed is not None:
        sets.append(f"seed={_uint64(seed, 'seed')}")
    return _train(config, sets, out, quiet, progress)


def resume(run_dir, overrides=None, allow_config_change=False, quiet=True, progress=None):
    """Continues a run folder from its checkpoint (as `rlnav run --resume`); returns its summary."""
    return _train(None, _overrides(overrides), None, quiet, progress, resume=_path(run_dir),
                  allow_config_change=allow_config_change)


def _column(values):
    """A CSV column as a numpy array: floats where every value is a number or empty (NaN),
    ints where they are all integers, else strings."""
    try:
        floats = np.array([float(v) if v != "" else math.nan for v in values], dtype=np.float64)
    except ValueError:
        return np.array(values, dtype=str)
    if values and all(v != "" and float(v).is_integer() and "." not in v and "e" not in v.lower() for v in values):
        return floats.astype(np.int64)
    return floats


def load_run(run_dir):
    """A run folder as {"episodes": {column: array}, "summary": dict, "config": text, and
    "train"/"eval" tables when present}; no pandas needed."""
    run_dir = os.fspath(run_dir)
    files = _core.run_dir(run_dir)  # the folder's layout, as the C++ RunDir knows it
    if not os.path.isfile(files["episodes"]):
        raise InputError(f"{run_dir}: not a run folder (no episodes.csv)")

    def table(path):
        if not os.path.isfile(path):
            return None
        with open(path, newline="") as f:
            rows = list(csv.reader(f))
        head, body = rows[0], rows[1:]
        return {h: _column([r[i] if i < len(r) else "" for r in body]) for i, h in enumerate(head)}

    out = {"episodes": table(files["episodes"]), "train": table(files["train"]), "eval": table(files["eval"])}
    out["summary"] = json.load(open(files["summary"])) if os.path.isfile(files["summary"]) else None
    out["config"] = open(files["config"]).read() if os.path.isfile(files["config"]) else None
    out["state"] = files["state"]
    return out


def eval(checkpoint, episodes=100, seed=0, worlds=None, random_pairs=False, perturb=None):  # noqa: A001 - as the CLI's
    """Greedy episodes of a checkpoint on a fixed seeded test set: the keys and values of
    `rlnav eval --json` (docs/formats.md#eval-json). perturb: {key: value} of env.randomize
    keys, as `--perturb key=value` (docs/environments.md#domain-randomization)."""
    if perturb is None:
        perturb = {}
    if not isinstance(perturb, dict):
        raise InputError(f"perturb {perturb!r}: expected a dict of env.randomize keys to values")
    pairs = []
    for k, v in perturb.items():
        text = "[" + ", ".join(str(x) for x in v) + "]" if isinstance(v, (list, tuple)) else str(v)
        pairs.append(f"{k}={text}")
    ws = [] if worlds is None else [_path(w) for w in ([worlds] if isinstance(worlds, (str, os.PathLike)) else worlds)]
    if isinstance(episodes, bool) or not isinstance(episodes, (int, np.integer)) or not 1 <= int(episodes) <= 1000000:
        raise InputError(f"episodes {episodes!r}: must be an int in 1..1000000")
    return _core.eval(_path(checkpoint), ws, int(episodes), _uint64(seed, "seed"), bool(random_pairs), pairs)


def _register():
    # The source tree's worlds (baked in at configure time), or RLNAV_WORLDS.
    worlds = os.environ.get("RLNAV_WORLDS", _paths.WORLDS)
    paper = os.path.normpath(os.path.join(worlds, "paper30.yaml"))
    if _gym is None:
        return
    for tier in ("grid", "physics"):
        env_id = f"rlnav/Paper30-{tier}-v0"
        if env_id not in _gym.registry:
            _gym.register(id=env_id, entry_point="rlnav:make", kwargs={"world": paper, "tier": tier})


_register()
