"""The Python module: Gymnasium-API checks on both tiers, trajectories equal to C++, VectorEnv,
sensors, runs, bad input (tools/python/rlnav_core.cpp, tools/python/rlnav/__init__.py)."""
import json
import math
import os
import shutil
import subprocess

import numpy as np
import pytest

import rlnav

SRC = os.environ.get("RLNAV_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
PAPER = os.path.join(SRC, "worlds", "paper30.yaml")
BURGER = os.path.join(SRC, "robots", "turtlebot3_burger", "turtlebot3_burger.urdf")
# The CLI beside this build (CTest sets RLNAV_BIN), for the tests that compare its output with Python's.
RLNAV = os.environ.get("RLNAV_BIN") or shutil.which("rlnav")
TIERS = ["grid", "physics"]


def room(tmp_path, obstacle=False):
    rows = ["#" * 14] + ["#" + "." * 12 + "#" for _ in range(8)] + ["#" * 14]
    (tmp_path / "room.txt").write_text("\n".join(rows) + "\n")
    (tmp_path / "room.yaml").write_text(
        "map: room.txt\ncell_size: 0.25\nstart: {cell: [2, 4], yaw: 0}\ngoal: {cell: [11, 5]}\n"
        f"time_limit_s: 30\nrobot: {BURGER}\n")
    return str(tmp_path / "room.yaml")


def rollout(env, seed, steps, action_seed=1):
    rng = np.random.default_rng(action_seed)
    obs, info = env.reset(seed=seed)
    out = [obs]
    rewards = []
    for _ in range(steps):
        if env.tier == "grid":
            a = int(rng.integers(8))
        else:
            a = rng.uniform(-1, 1, 2).astype(np.float32)
        obs, r, term, trunc, info = env.step(a)
        out.append(obs)
        rewards.append(r)
        if term or trunc:
            break
    return np.array(out), np.array(rewards)


# ---- what gymnasium.utils.env_checker.check_env verifies, on both tiers

@pytest.mark.parametrize("tier", TIERS)
def test_spaces_and_signatures(tier):
    env = rlnav.make(PAPER, tier=tier)
    assert env.observation_space.shape == (len(env.observation_names),)
    assert env.observation_space.dtype == np.float32
    if tier == "grid":
        assert env.action_space.n == 8
    else:
        assert env.action_space.shape == (2,)
        assert np.all(env.action_space.low == -1) and np.all(env.action_space.high == 1)
    obs, info = env.reset(seed=3)
    assert isinstance(obs, np.ndarray) and obs.dtype == np.float32 and obs.shape == env.observation_space.shape
    assert isinstance(info, dict)
    a = env.action_space.sample(seed=5) if tier == "physics" else 2
    obs, reward, terminated, truncated, info = env.step(a)
    assert isinstance(reward, float)
    assert isinstance(terminated, bool) and isinstance(truncated, bool)
    for k in ("outcome", "filtered", "path_m", "time_s", "steps", "executed_action"):
        assert k in info
    assert info["steps"] == 1


@pytest.mark.parametrize("tier", TIERS)
def test_same_seed_same_trajectory_inside_the_space_no_nan(tier):
    env = rlnav.make(PAPER, tier=tier)
    a, ra = rollout(env, 7, 60)
    b, rb = rollout(env, 7, 60)
    np.testing.assert_array_equal(a, b)
    np.testing.assert_array_equal(ra, rb)
    c, _ = rollout(env, 8, 60)
    assert not np.array_equal(a[: len(c)], c[: len(a)]) or tier == "grid"
    assert np.all(np.isfinite(a)) and np.all(np.isfinite(ra))
    for o in a:
        assert env.observation_space.contains(o), (o, env.observation_space)


def test_unseeded_resets_continue_a_reproducible_stream():
    e1, e2 = rlnav.make(PAPER, tier="physics"), rlnav.make(PAPER, tier="physics")
    e1.reset(seed=4)
    e2.reset(seed=4)
    o1, _ = e1.reset()
    o2, _ = e2.reset()
    np.testing.assert_array_equal(o1, o2)


def test_grid_trajectory_equals_cpp_rollout():
    env = rlnav.make(PAPER, tier="grid")
    actions = [int(x) for x in np.random.default_rng(2).integers(8, size=40)]
    cpp_obs, cpp_rew = env._core.rollout(11, actions)
    obs, _ = env.reset(seed=11)
    py_obs, py_rew = [obs], []
    for a in actions:
        obs, r, term, trunc, _ = env.step(a)
        py_obs.append(obs)
        py_rew.append(r)
        if term or trunc:
            break
    n = len(py_obs)
    np.testing.assert_array_equal(np.array(py_obs), cpp_obs[:n])
    np.testing.assert_array_equal(np.array(py_rew), cpp_rew[: n - 1])


def test_a_scripted_controller_reaches_the_goal_of_an_empty_room(tmp_path):
    env = rlnav.make(room(tmp_path), tier="physics")
    names = env.observation_names
    i_sin, i_cos = names.index("goal_bearing_sin"), names.index("goal_bearing_cos")
    obs, info = env.reset(seed=0)
    for _ in range(400):
        bearing = math.atan2(obs[i_sin], obs[i_cos])
        # Turn towards the goal, drive when roughly facing it (actions in [-1, 1]: v, omega).
        action = np.array([1.0 if abs(bearing) < 0.5 else -1.0, np.clip(2.0 * bearing, -1, 1)], dtype=np.float32)
        obs, reward, terminated, truncated, info = env.step(action)
        if terminated or truncated:
            break
    assert info["outcome"] == "goal", info
    assert info["path_m"] > 2.0


def test_vector_env_matches_single_envs_and_autoresets():
    n = 3
    venv = rlnav.VectorEnv(PAPER, num_envs=n, tier="physics", threads=2)
    singles = [rlnav.make(PAPER, tier="physics") for _ in range(n)]
    obs, _ = venv.reset(seed=20)
    assert obs.shape == (n, len(venv.observation_names)) and obs.dtype == np.float32
    for i, e in enumerate(singles):
        o, _ = e.reset(seed=20 + i)
        np.testing.assert_array_equal(obs[i], o)
    rng = np.random.default_rng(0)
    ended = 0
    for _ in range(300):
        acts = rng.uniform(-1, 1, (n, 2)).astype(np.float32)
        vo, vr, vt, vtr, vinfo = venv.step(acts)
        for i, e in enumerate(singles):
            o, r, t, tr, info = e.step(acts[i])
            assert vr[i] == r and vt[i] == t and vtr[i] == tr
            if t or tr:
                ended += 1
                assert vinfo["_final_observation"][i]
                np.testing.assert_array_equal(vinfo["final_observation"][i], o)
                assert vinfo["outcome"][i] == info["outcome"]
                o, _ = e.reset()  # the stream's next episode, as the vector env's autoreset
            np.testing.assert_array_equal(vo[i], o)
    assert ended > 0
    grid = rlnav.VectorEnv(PAPER, num_envs=2, tier="grid", threads=1)
    grid.reset(seed=[1, 2])
    obs, r, t, tr, info = grid.step(np.array([0, 3]))
    assert obs.shape[0] == 2


def test_sensors_at_a_placed_pose(tmp_path):
    env = rlnav.make(room(tmp_path), tier="physics")
    env.reset(seed=0)
    obs, info = env.place(1.0, 1.125, 0.0)
    s = env.sense()
    assert s["pose"]["x"] == pytest.approx(1.0) and s["pose"]["yaw"] == pytest.approx(0.0)
    ranges = s["lidar"]["ranges"]
    assert ranges.dtype == np.float64 and len(ranges) >= 90
    # At rest the IMU reads gravity (specific force, +z up) within noise.
    assert s["imu"]["linear_acceleration"][2] == pytest.approx(9.81, abs=0.5)
    # The beam straight ahead sees the east wall: x = 13 * 0.25 = 3.25 m, minus the lidar's offset.
    ahead = ranges[int(round((0.0 - s["lidar"]["angle_min"]) / s["lidar"]["angle_increment"])) % len(ranges)]
    assert ahead == pytest.approx(3.25 - s["lidar"]["origin"]["x"], abs=0.05)
    assert len(s["state"]["values"]) == len(s["state"]["names"])
    assert all({"frame", "range", "too_close"} <= set(u) for u in s["ultrasonic"])


@pytest.mark.skipif(RLNAV is None, reason="no rlnav executable (set RLNAV_BIN)")
def test_sense_has_the_clis_keys(tmp_path):
    # One schema: `rlnav sense --json` and Env.sense() give the same keys at every level.
    world = room(tmp_path)
    env = rlnav.make(world, tier="physics", overrides={"env.route_hint": False})
    env.reset(seed=0)
    env.place(1.0, 1.125, 0.0)
    py = env.sense()
    cli = json.loads(subprocess.run([RLNAV, "sense", "--world", world, "--pose", "1.0,1.125,0.0", "--json"], check=True,
                                    capture_output=True, text=True).stdout)

    def keys(x):
        if isinstance(x, dict):
            return {k: keys(v) for k, v in x.items()}
        if isinstance(x, list) and x and isinstance(x[0], dict):
            return [keys(v) for v in x]
        return None
    assert keys(py) == keys(cli)
    assert py["pose"]["x"] == pytest.approx(cli["pose"]["x"])
    assert list(py["state"]["names"]) == cli["state"]["names"]


def test_render_returns_an_rgb_frame():
    env = rlnav.make(PAPER, tier="physics", render_mode="rgb_array", width=160, height=120)
    env.reset(seed=0)
    img = env.render()
    assert img.shape == (120, 160, 3) and img.dtype == np.uint8
    assert img.std() > 5  # a picture, not a blank
    assert rlnav.make(PAPER, tier="grid").render() is None


def test_bad_input_raises_with_the_clis_messages(tmp_path):
    with pytest.raises(rlnav.InputError, match="nowhere.yaml"):
        rlnav.make(str(tmp_path / "nowhere.yaml"))
    assert issubclass(rlnav.InputError, ValueError)
    with pytest.raises(rlnav.InputError, match="tier"):
        rlnav.make(PAPER, tier="quantum")
    with pytest.raises(rlnav.InputError, match="reward.nonsense|nonsense"):
        rlnav.make(PAPER, tier="physics", overrides={"reward.nonsense": 1})
    env = rlnav.make(PAPER, tier="physics")
    with pytest.raises(RuntimeError, match="reset"):
        env.step(np.zeros(2, np.float32))
    env.reset(seed=0)
    with pytest.raises(rlnav.InputError, match="size 3"):
        env.step(np.zeros(3, np.float32))
    with pytest.raises(rlnav.InputError, match="not finite"):
        env.step(np.array([np.nan, 0], np.float32))
    with pytest.raises(rlnav.InputError, match="free cell"):
        env.place(-5.0, 0.0)
    g = rlnav.make(PAPER, tier="grid")
    g.reset(seed=0)
    with pytest.raises(rlnav.InputError, match="out of range"):
        g.step(8)
    with pytest.raises(rlnav.InputError, match="physics"):
        g.sense()
    # A finished episode refuses further steps.
    while True:
        _, _, t, tr, _ = g.step(4)
        if t or tr:
            break
    with pytest.raises(RuntimeError, match="finished"):
        g.step(0)
    with pytest.raises(rlnav.InputError, match="shape"):
        rlnav.VectorEnv(PAPER, num_envs=2, tier="physics").step(np.zeros((3, 2), np.float32))


def test_run_load_run_and_eval(tmp_path):
    cfg = os.path.join(SRC, "experiments", "paper", "grid_q_learning.yaml")
    s = rlnav.run(cfg, seed=1, overrides={"train.episodes": 15}, out=tmp_path / "run")
    assert s["episodes"] == 15 and s["seed"] == 1
    r = rlnav.load_run(s["run_dir"])
    ep = r["episodes"]
    assert ep["episode"].dtype == np.int64 and list(ep["episode"]) == list(range(1, 16))
    assert ep["return"].dtype == np.float64
    assert r["summary"]["final_success"] == s["final_success"]
    assert r["state"] == "finished"
    e = rlnav.eval(os.path.join(s["run_dir"], "checkpoint.bin"), episodes=3)
    assert e["episodes"] == 3 and 0 <= e["success_rate"] <= 1
    # The CLI's eval JSON and Python's dict: the same keys, and the same values but the wall time.
    if RLNAV is None:
        pytest.skip("no rlnav executable (set RLNAV_BIN)")
    ck = os.path.join(s["run_dir"], "checkpoint.bin")
    cli = json.loads(subprocess.run([RLNAV, "eval", ck, "--episodes", "3", "--json"], check=True,
                                    capture_output=True, text=True).stdout)
    assert set(cli) == set(e)
    for k in cli:
        if k == "wall_time_s":
            continue
        v = e[k].tolist() if hasattr(e[k], "tolist") else e[k]
        assert v == cli[k], k
    with pytest.raises(rlnav.InputError, match="already holds run files"):
        rlnav.run(cfg, overrides={"train.episodes": 5}, out=tmp_path / "run")
    with pytest.raises(rlnav.InputError):
        rlnav.load_run(tmp_path / "nothing")


FAKE_GYMNASIUM = '''
# The parts of Gymnasium's API rlnav uses, with Gymnasium's signatures (gymnasium is not packaged
# for Debian 12, so the real one cannot be installed here).
import numpy as np
registry = {}
class Env:
    def reset(self, *, seed=None, options=None):
        self.np_random_seed = seed
class _Spec:
    def __init__(self, id, entry_point, kwargs):
        self.id, self.entry_point, self.kwargs = id, entry_point, kwargs
def register(id, entry_point, kwargs=None, **_):
    registry[id] = _Spec(id, entry_point, kwargs or {})
def make(id, **kw):
    import importlib
    s = registry[id]
    mod, fn = s.entry_point.split(":")
    return getattr(importlib.import_module(mod), fn)(**{**s.kwargs, **kw})
'''
FAKE_SPACES = '''
import numpy as np
class Box:
    def __init__(self, low, high, shape=None, dtype=np.float32):
        self.low, self.high, self.dtype = np.asarray(low, dtype), np.asarray(high, dtype), np.dtype(dtype)
        self.shape = self.low.shape
    def contains(self, x):
        x = np.asarray(x)
        return x.shape == self.shape and bool(np.all(x >= self.low) and np.all(x <= self.high))
class Discrete:
    def __init__(self, n):
        self.n = n
'''


def test_with_gymnasium_the_envs_are_gymnasium_envs_and_registered(tmp_path):
    import subprocess
    import sys
    pkg = tmp_path / "gymnasium"
    pkg.mkdir()
    (pkg / "__init__.py").write_text(FAKE_GYMNASIUM + "\nfrom . import spaces\n")
    (pkg / "spaces.py").write_text(FAKE_SPACES)
    code = (
        "import gymnasium, rlnav, numpy as np\n"
        "assert 'rlnav/Paper30-grid-v0' in gymnasium.registry and 'rlnav/Paper30-physics-v0' in gymnasium.registry\n"
        "env = gymnasium.make('rlnav/Paper30-physics-v0')\n"
        "assert isinstance(env, gymnasium.Env)\n"
        "assert isinstance(env.observation_space, gymnasium.spaces.Box)\n"
        "assert isinstance(env.action_space, gymnasium.spaces.Box)\n"
        "obs, info = env.reset(seed=3)\n"
        "assert env.observation_space.contains(obs)\n"
        "g = gymnasium.make('rlnav/Paper30-grid-v0')\n"
        "assert isinstance(g.action_space, gymnasium.spaces.Discrete) and g.action_space.n == 8\n"
        "print('ok')\n")
    env = dict(os.environ, PYTHONPATH=f"{tmp_path}:{os.environ.get('PYTHONPATH', '')}")
    r = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True)
    assert r.returncode == 0 and r.stdout.strip() == "ok", r.stderr


def test_methods_after_close_say_the_env_is_closed():
    env = rlnav.make(PAPER, tier="grid")
    env.reset(seed=0)
    env.close()
    for call in (lambda: env.reset(seed=0), lambda: env.step(0), lambda: env.reference_length_m, lambda: env.world):
        with pytest.raises(RuntimeError, match="closed"):
            call()
    env.close()  # twice is fine
    vec = rlnav.VectorEnv(PAPER, num_envs=2, tier="grid", threads=1)
    vec.close()
    with pytest.raises(RuntimeError, match="closed"):
        vec.reset(seed=[0, 1])


def test_out_of_range_integers_are_input_errors(tmp_path):
    # pybind11 raised TypeError or RuntimeError for these; they are bad input like the CLI's.
    env = rlnav.make(PAPER, tier="grid")
    with pytest.raises(rlnav.InputError, match="0..18446744073709551615"):
        env.reset(seed=2**64)
    with pytest.raises(rlnav.InputError):
        env.reset(seed=-1)
    env.reset(seed=2**64 - 1)  # the largest seed is a seed
    with pytest.raises(rlnav.InputError, match="out of range"):
        env.step(2**40)
    phys = rlnav.make(PAPER, tier="physics")
    phys.reset(seed=0)
    with pytest.raises(rlnav.InputError, match="action vector"):
        phys.step(3)
    vec = rlnav.VectorEnv(PAPER, num_envs=2, tier="grid", threads=1)
    obs, _ = vec.reset(seed=2**64 - 1)  # env 1 gets seed 0: seed + i wraps
    assert obs.shape[0] == 2
    with pytest.raises(rlnav.InputError):
        vec.reset(seed=[0, 2**64])
    cfg = os.path.join(SRC, "experiments", "paper", "grid_q_learning.yaml")
    s = rlnav.run(cfg, seed=1, overrides={"train.episodes": 3}, out=tmp_path / "run")
    with pytest.raises(rlnav.InputError, match="seed"):
        rlnav.eval(os.path.join(s["run_dir"], "checkpoint.bin"), episodes=2, seed=-1)
    with pytest.raises(rlnav.InputError, match="episodes"):
        rlnav.eval(os.path.join(s["run_dir"], "checkpoint.bin"), episodes=0)
    with pytest.raises(rlnav.InputError, match="only for physics-tier runs"):
        rlnav.eval(os.path.join(s["run_dir"], "checkpoint.bin"), episodes=1, perturb={"latency_s": 0.1})
    with pytest.raises(rlnav.InputError, match="expected a dict"):
        rlnav.eval(os.path.join(s["run_dir"], "checkpoint.bin"), episodes=1, perturb=["latency_s=0.1"])


def test_eval_under_a_perturbation_as_the_cli(tmp_path):
    cfg = os.path.join(SRC, "experiments", "paper", "physics_improved_ddpg.yaml")
    s = rlnav.run(cfg, overrides={"train.episodes": 1, "prior.demonstrations": 0, "agent.warmup": 50}, out=tmp_path / "run")
    ck = os.path.join(s["run_dir"], "checkpoint.bin")
    e = rlnav.eval(ck, episodes=1, perturb={"action_delay_steps": 2, "mass_scale": [1.2, 1.4]})
    assert e["perturb"]["action_delay_steps"] == 2 and list(e["perturb"]["mass_scale"]) == [1.2, 1.4]
    with pytest.raises(rlnav.InputError, match="unknown randomization 'speed'"):
        rlnav.eval(ck, episodes=1, perturb={"speed": 2})
    if RLNAV is None:
        pytest.skip("no rlnav executable (set RLNAV_BIN)")
    cli = json.loads(subprocess.run([RLNAV, "eval", ck, "--episodes", "1", "--json", "--perturb", "action_delay_steps=2",
                                     "--perturb", "mass_scale=[1.2, 1.4]"], check=True, capture_output=True, text=True).stdout)
    assert cli["perturb"] == {k: (v.tolist() if hasattr(v, "tolist") else v) for k, v in e["perturb"].items()}
    assert cli["steps"] == e["steps"]


def test_threads_are_ranged_and_never_hang():
    for t in (-1, 257, 100000):
        with pytest.raises(rlnav.InputError, match="threads"):
            rlnav.VectorEnv(PAPER, num_envs=2, tier="grid", threads=t)


def test_a_config_keeps_its_own_tier_unless_one_is_given():
    cfg = os.path.join(SRC, "experiments", "paper", "physics_improved_ddpg.yaml")
    assert rlnav.make(config=cfg).tier == "physics"
    assert rlnav.VectorEnv(None, 2, config=cfg, threads=1).tier == "physics"
    assert rlnav.make(PAPER).tier == "grid"  # a world alone is the grid tier


def test_envs_have_what_gymnasium_envs_have_without_gymnasium():
    # Debian 12 has no gymnasium: the fallback classes give unwrapped, spec, np_random, a context
    # manager and a repr, and the vector env batched spaces (it had none of these).
    with rlnav.make(PAPER, tier="grid") as env:
        assert env.unwrapped is env
        assert env.spec is None or env.spec.id.startswith("rlnav/")
        env.reset(seed=3)
        a = env.np_random.integers(1000)
        env.reset(seed=3)
        assert env.np_random.integers(1000) == a  # seeded by reset(seed)
        assert "grid tier" in repr(env) and "paper30.yaml" in repr(env)
        # A grid action that is not an integer is named for what it should be (it was "shape (2,)").
        with pytest.raises(rlnav.InputError, match=r"an integer in 0\.\.7"):
            env.step(2.7)
    assert "closed" in repr(env)
    with pytest.raises(RuntimeError, match="closed"):
        env.step(0)
    with rlnav.VectorEnv(PAPER, num_envs=3, tier="grid", threads=1) as vec:
        assert vec.action_space.shape == (3,)
        assert vec.action_space.contains(vec.action_space.sample())
        assert vec.observation_space.shape == (3,) + vec.single_observation_space.shape
        obs, _ = vec.reset(seed=0)
        assert vec.observation_space.contains(obs)
        with pytest.raises(rlnav.InputError, match="integers in 0..7"):
            vec.step(np.array([0.5, 1.0, 2.0]))
        assert "3 x grid tier" in repr(vec)
    phys = rlnav.VectorEnv(PAPER, num_envs=2, tier="physics", threads=1)
    assert phys.action_space.shape == (2, 2)
    phys.close()


def test_run_reports_progress_and_a_callbacks_exception_stops_it(tmp_path):
    cfg = os.path.join(SRC, "experiments", "paper", "grid_q_learning.yaml")
    seen = []
    s = rlnav.run(cfg, seed=2, overrides={"train.episodes": 12}, out=tmp_path / "a", progress=seen.append)
    assert [d["episode"] for d in seen] == list(range(1, 13))
    assert all(d["episodes"] == 12 and 0 <= d["success"] <= 1 for d in seen)
    assert seen[-1]["evaluations"] == 12 and seen[-1]["kept_episode"] is None
    assert s["episodes"] == 12

    class Stop(Exception):
        pass

    def stop_at_5(d):
        if d["episode"] == 5:
            raise Stop()

    with pytest.raises(Stop):
        rlnav.run(cfg, seed=2, overrides={"train.episodes": 12}, out=tmp_path / "b", progress=stop_at_5)
    # The run stopped with a checkpoint and continues from it to the same end as the whole run.
    r = rlnav.resume(tmp_path / "b")
    assert r["episodes"] == 12
    a_ep, b_ep = rlnav.load_run(tmp_path / "a")["episodes"], rlnav.load_run(tmp_path / "b")["episodes"]
    for col in ("episode", "steps", "return", "success", "eval_success"):
        assert list(a_ep[col]) == list(b_ep[col]), col
    assert rlnav.resume(tmp_path / "a")["episodes"] == 12  # a finished run: its summary, nothing run
    with pytest.raises(rlnav.InputError, match="progress"):
        rlnav.run(cfg, progress="yes")


def test_ctrl_c_stops_a_python_run_with_a_checkpoint(tmp_path):
    # A child Python trains; its progress callback says when it is under way; SIGINT then stops it
    # as the CLI is stopped (it ran to the end before): KeyboardInterrupt naming the resume.
    import signal
    import sys
    cfg = os.path.join(SRC, "experiments", "paper", "grid_q_learning.yaml")
    code = (
        "import sys, rlnav\n"
        "def cb(d):\n"
        "    if d['episode'] == 3: print('started', flush=True)\n"
        "try:\n"
        f"    rlnav.run({cfg!r}, seed=4, overrides={{'train.episodes': 100000000, 'train.checkpoint_interval_s': 0}},\n"
        f"              out={str(tmp_path / 'r')!r}, progress=cb)\n"
        "except KeyboardInterrupt as e:\n"
        "    print('interrupted:', e, flush=True)\n"
        "    sys.exit(130)\n")
    p = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, text=True, env=os.environ.copy())
    assert p.stdout.readline().strip() == "started"
    p.send_signal(signal.SIGINT)
    out, _ = p.communicate(timeout=300)
    assert p.returncode == 130, out
    assert "checkpoint written" in out and "rlnav.resume(" in out
    assert os.path.isfile(tmp_path / "r" / "checkpoint.bin")
