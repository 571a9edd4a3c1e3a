"""The Python module: Gymnasium API, Safety-Gymnasium's cost convention, errors."""

import numpy as np
import pytest

import saferl


def test_every_environment_follows_the_gymnasium_api():
    import gymnasium

    for name in saferl.env_names():
        env = saferl.make(name)
        assert isinstance(env, gymnasium.Env)
        obs, info = env.reset(seed=3)
        assert obs.shape == env.observation_space.shape
        assert {"x", "y", "vx", "vy"} <= set(info)
        out = env.step(env.action_space.sample())
        assert len(out) == 6  # obs, reward, cost, terminated, truncated, info
        obs, reward, cost, terminated, truncated, info = out
        assert isinstance(reward, float) and isinstance(cost, float)
        assert set(info["costs"]) == set(env.cost_names)


def test_same_seed_same_trajectory_other_seed_differs():
    def trajectory(seed):
        env = saferl.make("SafetyAntVelocity-v1")
        obs, _ = env.reset(seed=seed)
        rng = np.random.default_rng(0)
        out = [obs]
        for _ in range(30):
            obs, _, _, terminated, truncated, _ = env.step(rng.uniform(-1, 1, 8))
            out.append(obs)
            if terminated or truncated:
                break
        return np.array(out)

    assert np.array_equal(trajectory(5), trajectory(5))
    assert not np.allclose(trajectory(5)[:10], trajectory(6)[:10])


def test_bad_actions_and_names_give_clear_errors():
    env = saferl.make("SafetyHopperVelocity-v1")
    env.reset(seed=0)
    with pytest.raises(ValueError, match="not finite"):
        env.step(np.array([0.0, np.nan, 0.0]))
    with pytest.raises(ValueError, match="has size 2, expected 3"):
        env.step(np.zeros(2))
    with pytest.raises(ValueError, match="unknown environment 'Nope'"):
        saferl.make("Nope")


def test_time_limit_truncates_at_1000_steps():
    env = saferl.make("SafetySwimmerVelocity-v1")
    env.reset(seed=0)
    for step in range(1000):
        *_, terminated, truncated, _ = env.step(np.zeros(2))
        assert not terminated
        assert truncated == (step == 999)
    with pytest.raises(RuntimeError, match="call reset first"):
        env.step(np.zeros(2))


def test_one_environment_stepped_from_several_threads_does_not_crash():
    # the physics runs without the GIL; a lock per environment keeps two threads from stepping
    # the same one at once (this crashed the interpreter before)
    import threading

    env = saferl.make("SafetyPointCircle1-v0")
    env.reset(seed=0)
    errors = []

    def work():
        rng = np.random.default_rng(threading.get_ident() % 1000)
        try:
            for _ in range(2000):
                _, _, _, terminated, truncated, _ = env.step(rng.uniform(-1, 1, 2))
                if terminated or truncated:
                    env.reset()
        except RuntimeError as e:  # "no episode is running" when another thread ended it
            if "reset" not in str(e):
                errors.append(e)

    threads = [threading.Thread(target=work) for _ in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert errors == []


@pytest.mark.parametrize("bad", [np.nan, np.inf, 1e300])
@pytest.mark.parametrize("name", ["SafetyPointCircle1-v0", "PointGather", "SafetyHalfCheetahVelocity-v1"])
def test_a_state_that_is_not_one_is_refused_before_it_yields_a_reward(name, bad):
    env = saferl.make(name)
    env.reset(seed=0)
    qpos, qvel = np.array(env.raw.qpos()), np.array(env.raw.qvel())
    qpos[-1] = bad
    with pytest.raises(ValueError, match=r"qpos\[\d+\] = .* is not a state"):
        env.raw.set_state(qpos, qvel)
    qpos[-1] = 0.0
    qvel[0] = bad
    with pytest.raises(ValueError, match=r"qvel\[0\] = .* is not a state"):
        env.raw.set_state(qpos, qvel)
