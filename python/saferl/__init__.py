"""saferl's fast C++ environments for Python, with the Gymnasium API.

    import saferl
    env = saferl.make("SafetyHalfCheetahVelocity-v1")
    obs, info = env.reset(seed=0)
    obs, reward, cost, terminated, truncated, info = env.step(env.action_space.sample())

``step`` returns the cost as Safety-Gymnasium does: a float after the reward. With several
constraints it is their sum, and ``info["costs"]`` maps each cost's name to its value. A
navigation task's costs are the reference's (``cost``, the indicator of the summed costs: what
``step`` returns) and its named parts (``hazards``, ``vases_contact``, ``gremlins``, ...: each
the indicator Safety-Gymnasium reports as ``info["cost_hazards"]`` and so on), which training can
constrain separately (the config's ``constraints``).

Training runs the C++ trainer; a trained policy acts from numpy:

    run = saferl.train(env="PointCircle", algo="cpo", config={"iterations": 20}, out="runs/pc")
    policy = saferl.load("runs/pc")
    action = policy.act(obs)                      # one observation, or a batch (N x d)
    result = policy.evaluate(episodes=10)         # {"returns": [...], "costs": [...], ...}
"""

import os

import numpy as np

from ._saferl import Env as _Env
from ._saferl import EnvSpec, __version__, env_names, env_spec, mujoco_version
from ._saferl import _evaluation_reset_seed
from ._saferl import _Policy, _register, _resume, _train, _VecEnv

try:
    import gymnasium as _gym
    from gymnasium import spaces as _spaces
except ImportError:  # the raw environments work without Gymnasium
    _gym = None

__all__ = ["make", "make_vec", "env_names", "env_spec", "EnvSpec", "SaferlEnv", "VecEnv", "train", "resume",
           "load", "Policy", "register", "mujoco_version", "__version__"]


class SaferlEnv(_gym.Env if _gym is not None else object):
    """A saferl environment behind the Gymnasium interface (plus the cost)."""

    metadata = {"render_modes": ["rgb_array"]}

    def __init__(self, name, render_mode=None, width=640, height=480, camera_name=None):
        if render_mode not in (None, "rgb_array"):
            raise ValueError(f"render_mode {render_mode!r}: saferl draws 'rgb_array' frames (or None)")
        self._env = _Env(name)
        self.render_mode = render_mode
        self._frame_size = (int(width), int(height))
        self._camera = camera_name or ""
        spec = self._env.spec
        self.cost_names = list(spec.cost_names)
        self._constrained = [self.cost_names.index(n) for n in spec.constraints]
        self.max_episode_steps = spec.max_episode_steps
        self.dt = spec.dt
        if _gym is not None:
            self.observation_space = _spaces.Box(-np.inf, np.inf, (spec.observation_size,), np.float64)
            self.action_space = _spaces.Box(
                np.asarray(spec.action_low, np.float32), np.asarray(spec.action_high, np.float32),
                dtype=np.float32)

    @property
    def raw(self):
        """The underlying C++ environment (state access: qpos, qvel, set_state, observation, layout,
        set_layout, warm_start)."""
        return self._env

    def _info(self, costs=None):
        x, y, vx, vy = self._env.torso()
        info = {"x": x, "y": y, "vx": vx, "vy": vy}
        if costs is not None:
            info["costs"] = dict(zip(self.cost_names, (float(c) for c in costs)))
        return info

    def reset(self, *, seed=None, options=None):
        if _gym is not None:
            super().reset(seed=seed)
        obs = self._env.reset(seed)
        return obs, self._info()

    def step(self, action):
        action = np.asarray(action, dtype=np.float64).reshape(-1)
        obs, reward, costs, terminated, truncated = self._env.step(action)
        cost = float(np.sum(costs[self._constrained]))
        return obs, float(reward), cost, bool(terminated), bool(truncated), self._info(costs)

    def render(self):
        """With ``render_mode="rgb_array"``: the current state as a uint8 array (height, width, 3),
        drawn offscreen by MuJoCo's renderer (EGL; no display needed), by a camera that follows
        the robot or by the model's camera ``camera_name`` (the navigation tasks have the
        reference's ``fixednear``, ``fixedfar`` and the robot's ``vision``);
        ``None`` otherwise (as Gymnasium's environments without a render mode)."""
        if self.render_mode != "rgb_array":
            return None
        return self._env.render(*self._frame_size, self._camera)


def make(name, render_mode=None, width=640, height=480, camera_name=None):
    """A saferl environment by name (see ``env_names()``); ``render_mode="rgb_array"`` makes
    ``render()`` return frames of ``width`` x ``height`` (from the model's camera
    ``camera_name``, as Safety-Gymnasium's ``make`` takes it, or one following the robot)."""
    return SaferlEnv(name, render_mode=render_mode, width=width, height=height, camera_name=camera_name)


class VecEnv:
    """``num_envs`` copies of an environment stepped together in C++ threads (the interpreter lock
    released), Gymnasium's vector conventions with Safety-Gymnasium's cost: ``step(actions [N, a])``
    returns obs [N, d], reward [N], cost [N] (the sum of the default constraints' costs, as
    ``SaferlEnv.step``), terminated [N], truncated [N]
    and info, with ``info["costs"]`` each cost by name ([N] each) and, where a copy's episode
    ended (it is reset at once), ``info["final_observation"]`` (an object array, None elsewhere)
    and the mask ``info["_final_observation"]``."""

    def __init__(self, name, num_envs, threads=None, seed=None):
        import os

        threads = threads or max(1, min(num_envs, os.cpu_count() or 1))
        self._first_seed = seed  # the first reset's seed where reset() is given none
        self._env = _VecEnv(name, int(num_envs), int(threads))
        spec = self._env.spec
        self.num_envs = int(num_envs)
        self.cost_names = list(spec.cost_names)
        self._constrained = [self.cost_names.index(n) for n in spec.constraints]
        self.max_episode_steps = spec.max_episode_steps
        if _gym is not None:
            self.single_observation_space = _spaces.Box(-np.inf, np.inf, (spec.observation_size,), np.float64)
            self.single_action_space = _spaces.Box(
                np.asarray(spec.action_low, np.float32), np.asarray(spec.action_high, np.float32), dtype=np.float32)
            self.observation_space = _spaces.Box(-np.inf, np.inf, (self.num_envs, spec.observation_size), np.float64)
            self.action_space = _spaces.Box(
                np.tile(np.asarray(spec.action_low, np.float32), (self.num_envs, 1)),
                np.tile(np.asarray(spec.action_high, np.float32), (self.num_envs, 1)), dtype=np.float32)

    def reset(self, *, seed=None, options=None):
        """Resets every copy (copy i with seed + i; the first reset without a seed takes
        make_vec's); returns (obs [N, d], info)."""
        if seed is None:
            seed, self._first_seed = self._first_seed, None
        return self._env.reset(seed), {}

    def step(self, actions):
        actions = np.atleast_2d(np.asarray(actions, dtype=np.float64))  # (the C++ side checks N x a)
        obs, reward, costs, terminated, truncated, final = self._env.step(actions)
        terminated, truncated = np.asarray(terminated, bool), np.asarray(truncated, bool)
        done = terminated | truncated
        info = {"costs": {name: costs[:, i].copy() for i, name in enumerate(self.cost_names)}}
        if done.any():
            finals = np.empty(self.num_envs, dtype=object)
            for i in np.flatnonzero(done):
                finals[i] = final[i].copy()
            info["final_observation"] = finals
            info["_final_observation"] = done
        return obs, reward, costs[:, self._constrained].sum(axis=1), terminated, truncated, info

    def close(self):
        pass


def register(name, factory, max_episode_steps=1000):
    """Registers a task written in Python under ``name``, so that ``train(env=name)`` and
    ``load(...).evaluate()`` use it: ``factory()`` returns an object with Safety-Gymnasium's API
    (``reset(seed=...)`` -> (obs, info), ``step(action)`` -> (obs, reward, cost, terminated,
    truncated, info), Box ``observation_space`` and ``action_space``). Episodes are cut at
    ``max_episode_steps``. Slower than saferl's own environments (each step calls into Python),
    the algorithm around it is the same C++ one."""
    _register(str(name), factory, int(max_episode_steps))


class WithCost:
    """A plain Gymnasium environment with a cost: ``step`` returns Safety-Gymnasium's 6-tuple
    (obs, reward, cost, terminated, truncated, info), so that ``register`` can train on it.

    ``cost`` is a callable ``cost(obs, action, next_obs, reward, info) -> float`` or the name of
    an ``info`` entry the environment already reports (``"cost"``, say). The cost limit is the
    training config's ``cost_limit``::

        saferl.register("Pendulum-Fast", lambda: saferl.WithCost(
            gymnasium.make("Pendulum-v1"), lambda o, a, o2, r, i: float(abs(o2[2]) > 4.0)),
            max_episode_steps=200)
        saferl.train(env="Pendulum-Fast", algo="cpo", config={"cost_limit": [10]})

    The wrapped environment's own time limit, if any, still truncates; ``register``'s
    ``max_episode_steps`` cuts at its own count too."""

    def __init__(self, env, cost):
        if not (callable(cost) or isinstance(cost, str)):
            raise TypeError("WithCost: cost must be a callable (obs, action, next_obs, reward, info) or an info key")
        self.env = env
        self.cost = cost
        self.observation_space = env.observation_space
        self.action_space = env.action_space
        self._obs = None

    def reset(self, *, seed=None, options=None):
        obs, info = self.env.reset(seed=seed, options=options)
        self._obs = obs
        return obs, info

    def step(self, action):
        obs, reward, terminated, truncated, info = self.env.step(action)
        if isinstance(self.cost, str):
            if self.cost not in info:
                raise KeyError(f"WithCost: the environment's info has no {self.cost!r} (it has {sorted(info)})")
            cost = float(info[self.cost])
        else:
            cost = float(self.cost(self._obs, action, obs, reward, info))
        self._obs = obs
        return obs, reward, cost, terminated, truncated, info

    def close(self):
        self.env.close()


def make_vec(name, num_envs, threads=None, seed=None):
    """``num_envs`` copies of a saferl environment stepped in C++ threads (see ``VecEnv``);
    ``seed``, if given, seeds the first ``reset()`` that is given none (copy i: seed + i)."""
    return VecEnv(name, num_envs, threads, seed)


def _yaml_value(value):
    """A config value as the YAML text a --set takes (numbers exactly, lists as [a, b])."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (int, np.integer)):
        return str(int(value))
    if isinstance(value, (float, np.floating)):
        return repr(float(value))
    if isinstance(value, str):
        return value
    if isinstance(value, (list, tuple, np.ndarray)):
        return "[" + ", ".join(_yaml_value(v) for v in value) + "]"
    raise TypeError(f"config value {value!r}: expected a number, a bool, a name or a list of numbers")


def train(env="PointCircle", algo="cpo", config=None, out=None, seed=0, callback=None):
    """Trains with saferl's C++ trainer into the run directory ``out`` (new or empty).

    ``config`` holds any config keys (``saferl algos`` and docs/training.md list them); the
    environment's defaults fill the rest, and a key that does not exist or a value out of range
    is a ValueError naming it. ``callback(row)`` is called after each iteration with the progress
    row as a dict (``row["episode_cost"]``, ...); returning False stops the run, with a checkpoint,
    so that ``resume(out)`` continues it. Ctrl-C stops it the same way at the end of the iteration
    and raises KeyboardInterrupt. Returns {"run_dir", "iterations", "stopped"}.
    """
    if out is None:
        out = f"runs/{env}-{algo}-seed{seed}"
    keys = [("env", _yaml_value(env)), ("algo", _yaml_value(algo)), ("seed", _yaml_value(seed))]
    for key, value in (config or {}).items():
        if key in ("env", "algo", "seed"):
            raise ValueError(f"config: {key} is an argument of train(), not a config key here")
        keys.append((str(key), _yaml_value(value)))
    return _train(keys, str(out), callback)


def sweep(file, seeds=5, out="experiments/runs", set=None, only=None, jobs=0, launcher="local", address=None,
          cli=None):
    """Runs ``saferl sweep``: every run x seed of an experiment file, finished runs skipped and
    interrupted ones resumed, on this machine (``launcher="local"``, ``jobs`` at a time) or as
    tasks on a Ray cluster (``launcher="ray"``, at ``address`` or RAY_ADDRESS; docs/cluster.md).
    ``set`` maps config keys to values for every run. The sweep is the command-line tool's
    (``cli``: its path; default the ``saferl`` on PATH, or SAFERL_CLI), its lines printed as they
    come; a sweep that fails raises RuntimeError, one stopped by Ctrl-C KeyboardInterrupt after
    its trainings have written their checkpoints. The runs are in ``out``/NAME (the file's name)."""
    import shutil
    import signal
    import subprocess
    import sys

    program = cli or os.environ.get("SAFERL_CLI") or shutil.which("saferl")
    if not program:
        raise RuntimeError("saferl.sweep runs the saferl command-line tool, and none is on PATH: install it "
                           "(docs/building.md) or pass cli=PATH")
    args = [program, "sweep", str(file), "--seeds", str(int(seeds)), "--out", str(out), "--launcher", launcher]
    if launcher == "local":
        args += ["--jobs", str(int(jobs))]
    elif jobs:
        raise ValueError("jobs is the local launcher's: a Ray cluster runs as many at once as its CPUs hold")
    if address:
        args += ["--address", str(address)]
    for key, value in (set or {}).items():
        args += ["--set", f"{key}={_yaml_value(value)}"]
    if only:
        args += ["--only", *[str(label) for label in ([only] if isinstance(only, str) else only)]]
    # the Ray driver runs in this Python, which has saferl (and, for launcher="ray", Ray)
    environment = dict(os.environ, SAFERL_PYTHON=os.environ.get("SAFERL_PYTHON") or sys.executable)
    process = subprocess.Popen(args, env=environment)
    try:
        status = process.wait()
    except KeyboardInterrupt:
        process.send_signal(signal.SIGINT)  # the sweep stops its trainings with a checkpoint
        process.wait()
        raise
    if status != 0:
        raise RuntimeError(f"saferl sweep {file} failed (exit status {status}); its output says why")


def resume(run_dir, iterations=None, callback=None):
    """Continues the run in ``run_dir`` from its checkpoint (to ``iterations``, a new target, if
    given), as ``train`` runs it. Returns {"run_dir", "iterations", "stopped"}."""
    return _resume(str(run_dir), iterations, callback)


class Policy:
    """A trained policy: its mean network with the run's observation normaliser."""

    def __init__(self, run_dir):
        self._policy = _Policy(str(run_dir))
        self.run_dir = str(run_dir)

    @property
    def env(self):
        return self._policy.env

    @property
    def algo(self):
        return self._policy.algo

    @property
    def iteration(self):
        return self._policy.iteration

    @property
    def cost_limit(self):
        return list(self._policy.cost_limit)

    def act(self, obs, deterministic=True, seed=0):
        """The action for one observation (shape [d] -> [a]) or a batch ([N, d] -> [N, a]): the
        mean, or with ``deterministic=False`` a draw of the Gaussian policy (seeded)."""
        obs = np.asarray(obs, dtype=np.float64)
        single = obs.ndim == 1
        actions = self._policy.act(np.atleast_2d(obs), deterministic, seed)
        return actions[0] if single else actions

    def export(self, path, namespace="saferl_policy"):
        """Writes the policy's mean action, its observation normaliser included, to ``path``: an
        ONNX model for a name ending in .onnx, a C++ header with no dependencies (namespace
        ``namespace``) for .hpp or .h; the same files as ``saferl export``, written whole or not at
        all. Returns ``path``."""
        self._policy.export(os.fspath(path), namespace)
        return path

    def evaluate(self, env=None, episodes=10, seed=0, deterministic=True):
        """Episodes of the policy: {"returns", "costs" (per episode, one per cost), "lengths"}.
        Without ``env``, in the run's own environment, all in C++. With ``env`` (any object with
        Safety-Gymnasium's API: ``reset(seed=)``, ``step(a)`` -> 6-tuple, ``action_space``), in
        that environment from Python, episode e reset with the seed the C++ path gives it and the
        action clipped to the action box as there: on the run's own environment both paths give
        the same episodes. Costs: each of ``env.cost_names`` from ``info["costs"]`` where the
        environment has them (saferl's), else its returned cost. (An int first argument is read
        as ``episodes``, as before ``env`` was added.)"""
        if env is None or isinstance(env, (int, np.integer)):
            episodes = episodes if env is None else int(env)
            return self._policy.evaluate(episodes, seed, deterministic)
        names = list(getattr(env, "cost_names", []))
        low = np.asarray(env.action_space.low, dtype=np.float64)
        high = np.asarray(env.action_space.high, dtype=np.float64)
        out = {"returns": [], "costs": [], "lengths": []}
        for e in range(episodes):
            obs, _ = env.reset(seed=_evaluation_reset_seed(seed, e))
            total, costs, length, done = 0.0, np.zeros(max(1, len(names))), 0, False
            while not done:
                action = np.clip(self.act(obs, deterministic=deterministic, seed=seed * 1000003 + e * 10007 + length),
                                 low, high)
                obs, reward, cost, terminated, truncated, info = env.step(action)
                total += float(reward)
                costs += [info["costs"][n] for n in names] if names and "costs" in info else [float(cost)]
                length += 1
                done = bool(terminated or truncated)
            out["returns"].append(total)
            out["costs"].append(costs.tolist())
            out["lengths"].append(length)
        return out


def load(run_dir):
    """The trained policy of a run directory (its checkpoint)."""
    return Policy(run_dir)
