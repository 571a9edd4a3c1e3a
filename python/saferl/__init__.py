"""saferl's fast C++ environments for Python, with the Gymnasium API.

    import saferl
    env = saferl.make("SafetyHalfCheetahVelocity-v1")
    obs, info = env.reset(seed=0)
    obs, reward, cost, terminated, truncated, info = env.step(env.action_space.sample())

``step`` returns the cost as Safety-Gymnasium does: a float after the reward. With several
constraints it is their sum, and ``info["costs"]`` maps each cost's name to its value.
"""

import numpy as np

from ._saferl import Env as _Env
from ._saferl import EnvSpec, __version__, env_names, env_spec

try:
    import gymnasium as _gym
    from gymnasium import spaces as _spaces
except ImportError:  # the raw environments work without Gymnasium
    _gym = None

__all__ = ["make", "env_names", "env_spec", "EnvSpec", "SaferlEnv", "__version__"]


class SaferlEnv(_gym.Env if _gym is not None else object):
    """A saferl environment behind the Gymnasium interface (plus the cost)."""

    metadata = {"render_modes": []}

    def __init__(self, name):
        self._env = _Env(name)
        spec = self._env.spec
        self.cost_names = list(spec.cost_names)
        self.max_episode_steps = spec.max_episode_steps
        self.dt = spec.dt
        if _gym is not None:
            self.observation_space = _spaces.Box(-np.inf, np.inf, (spec.observation_size,), np.float64)
            self.action_space = _spaces.Box(
                np.asarray(spec.action_low, np.float32), np.asarray(spec.action_high, np.float32),
                dtype=np.float32)

    @property
    def raw(self):
        """The underlying C++ environment (state access: qpos, qvel, set_state, observation)."""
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
        return obs, float(reward), float(np.sum(costs)), bool(terminated), bool(truncated), self._info(costs)


def make(name):
    """A saferl environment by name (see ``env_names()``)."""
    return SaferlEnv(name)
