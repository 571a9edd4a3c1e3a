"""gymnasium.make("saferl/NAME") through Gymnasium's plugin entry point: Gymnasium's own 5-tuple
with the cost in info["cost"], the episodes saferl.make gives (same seed, same actions, step by
step), the time limit in the registry's spec, and Gymnasium's check_env passing."""

import warnings

import gymnasium
import numpy as np
import pytest
import saferl
from gymnasium.utils.env_checker import check_env


@pytest.mark.parametrize("name", ["SafetyPointGoal1-v0", "SafetyHalfCheetahVelocity-v1", "PointCircle"])
def test_gymnasium_make_steps_as_saferl_make(name):
    env = gymnasium.make(f"saferl/{name}")
    ours = saferl.make(name)
    assert env.spec.max_episode_steps == saferl.env_spec(name).max_episode_steps
    obs, info = env.reset(seed=3)
    obs_ours, _ = ours.reset(seed=3)
    np.testing.assert_array_equal(obs, obs_ours)
    rng = np.random.default_rng(0)
    for _ in range(60):
        action = rng.uniform(env.action_space.low, env.action_space.high).astype(np.float32)
        out = env.step(action)
        assert len(out) == 5
        obs, reward, terminated, truncated, info = out
        obs_ours, reward_ours, cost_ours, terminated_ours, truncated_ours, info_ours = ours.step(action)
        np.testing.assert_array_equal(obs, obs_ours)
        assert (reward, info["cost"], terminated, truncated) == (reward_ours, cost_ours, terminated_ours, truncated_ours)
        assert info["costs"] == info_ours["costs"]
        if terminated or truncated:
            break


def test_gymnasium_check_env_passes():
    """Every warning but the one on the observation box's infinite bounds (Safety-Gymnasium's
    boxes are unbounded too: a lidar or a velocity has no bound to give) is an error."""
    env = gymnasium.make("saferl/SafetyPointGoal1-v0")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        warnings.filterwarnings("ignore", message=".*Box observation space (minimum|maximum) value is")
        check_env(env.unwrapped, skip_render_check=True)


def test_every_environment_is_registered():
    """Every built-in environment, as a fresh interpreter lists them (this process may also hold
    tasks another test registered from Python after Gymnasium's plugin ran: not in its registry)."""
    import subprocess
    import sys

    listed = subprocess.run([sys.executable, "-c", "import saferl; print('\\n'.join(saferl.env_names()))"],
                            capture_output=True, text=True, check=True).stdout.split()
    registered = {k for k in gymnasium.registry if k.startswith("saferl/")}
    assert len(listed) > 60 and registered == {f"saferl/{n}" for n in listed}


@pytest.mark.parametrize("first", ["import saferl, gymnasium", "import gymnasium, saferl",
                                   "import saferl, safety_gymnasium, gymnasium",
                                   "import safety_gymnasium, saferl, gymnasium"])
def test_any_import_order_leaves_both_gymnasium_and_safety_gymnasium_whole(first):
    """Gymnasium loads the plugin during its own import, which saferl's import may be running:
    in every order Gymnasium ends whole (Safety-Gymnasium's wrappers read gymnasium.core), the
    registry holds saferl's names, and no plugin warning is printed."""
    import os
    import subprocess
    import sys

    # conftest's patch first: Safety-Gymnasium 1.0.0 needs it on Python 3.11
    code = ("import conftest\n"
            f"{first}\n"
            "import gymnasium.core\n"
            "assert hasattr(gymnasium, 'core') and hasattr(gymnasium, 'make')\n"
            "env = gymnasium.make('saferl/SafetyPointGoal1-v0')\n"
            "assert len(env.step(env.action_space.sample()) if env.reset(seed=0) else ()) == 5\n")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          cwd=os.path.dirname(os.path.abspath(__file__)))
    assert done.returncode == 0, done.stderr
    assert "plugin" not in done.stderr, done.stderr
