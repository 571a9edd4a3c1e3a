"""saferl's environments in Gymnasium's registry, as other environment packages put theirs: with
saferl installed, ``gymnasium.make("saferl/SafetyPointGoal1-v0")`` (any name of
``saferl.env_names()`` after ``saferl/``) gives the environment behind Gymnasium's own API, whose
``step`` returns the 5-tuple ``(obs, reward, terminated, truncated, info)`` with the cost in
``info["cost"]`` (and each constraint's in ``info["costs"]``), so that Gymnasium's wrappers,
vector environments and ``check_env`` take it. ``saferl.make`` keeps Safety-Gymnasium's 6-tuple.

Gymnasium calls ``register_envs`` through its plugin entry point (``gymnasium.envs`` in
pyproject.toml) when it is imported; the environments are made only by ``gymnasium.make``."""

# Gymnasium imports this module while its own import is under way, and often while saferl's is
# (saferl imports Gymnasium): only Gymnasium's modules that are loaded by then are imported here,
# saferl's parts when an environment is made or registered, and nothing here may raise, since an
# error would end `import gymnasium` itself (register_envs' errors Gymnasium logs as warnings).
from gymnasium.core import Env
from gymnasium.envs.registration import register


class GymnasiumEnv(Env):
    """A saferl environment with Gymnasium's step API: the cost moves into ``info["cost"]``."""

    metadata = {"render_modes": ["rgb_array"]}

    def __init__(self, name, render_mode=None, width=640, height=480, camera_name=None):
        from . import SaferlEnv

        self._env = SaferlEnv(name, render_mode=render_mode, width=width, height=height, camera_name=camera_name)
        self.render_mode = render_mode
        self.observation_space = self._env.observation_space
        self.action_space = self._env.action_space
        self.cost_names = self._env.cost_names

    @property
    def raw(self):
        """The underlying C++ environment (as ``SaferlEnv.raw``)."""
        return self._env.raw

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        return self._env.reset(seed=seed, options=options)

    def step(self, action):
        obs, reward, cost, terminated, truncated, info = self._env.step(action)
        info["cost"] = cost
        return obs, reward, terminated, truncated, info

    def render(self):
        return self._env.render()


def register_envs():
    """Registers every saferl environment as ``saferl/NAME`` (Gymnasium's plugin namespace is the
    entry point's name, ``saferl``), with its time limit; names registered since (a Python task's
    ``saferl.register``) are not among them."""
    from ._saferl import env_names, env_spec

    for name in env_names():
        register(id=name, entry_point=GymnasiumEnv, kwargs={"name": name},
                 max_episode_steps=env_spec(name).max_episode_steps)
