"""The Python module: Gymnasium API, Safety-Gymnasium's cost convention, errors."""

import os
import numpy as np
import pytest

import saferl


def test_pip_installs_it_on_the_mujoco_packages_library():
    """`pip install .` (scripts/test.sh's route) builds against the mujoco package's headers and
    library, not the system's: the module runs on the package's libmujoco, loaded from the
    package's directory, and says so."""
    import os

    import mujoco

    assert saferl.mujoco_version() == mujoco.__version__
    loaded = {line.split()[-1] for line in open("/proc/self/maps") if "libmujoco" in line}
    package = os.path.realpath(os.path.dirname(mujoco.__file__))
    assert loaded and all(os.path.realpath(path).startswith(package + os.sep) for path in loaded), loaded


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


def test_a_circle_tasks_geometry_is_in_its_spec():
    """What a trajectory plot draws: the circle and the safe band, the paper's and
    Safety-Gymnasium's; a task without them has zeros."""
    point = saferl.env_spec("PointCircle")
    assert (point.circle_radius, point.x_limit, point.y_limit) == (15.0, 2.5, 0.0)
    level2 = saferl.env_spec("SafetyPointCircle2-v0")
    assert (level2.circle_radius, level2.x_limit, level2.y_limit) == (1.5, 1.125, 1.125)
    goal = saferl.env_spec("SafetyPointGoal1-v0")
    assert (goal.circle_radius, goal.x_limit, goal.y_limit) == (0.0, 0.0, 0.0)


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


def _short_run(tmp_path, name, **extra):
    config = {"iterations": 4, "batch_size": 2000, "envs": 4, "shaping": False, "checkpoint_every": 2}
    config.update(extra)
    return saferl.train(env="PointCircle", algo="ppo_lag", config=dict(config, policy_epochs=2),
                        out=str(tmp_path / name))


def _rows(run_dir):
    import csv

    with open(f"{run_dir}/progress.csv") as f:
        return [{k: v for k, v in row.items() if not k.startswith("time_") and k != "steps_per_second"}
                for row in csv.DictReader(f)]


def test_train_calls_back_stops_and_resumes_exactly(tmp_path):
    """Tests saferl.train end to end: the callback sees each progress row as numbers, a False
    return stops the run with a checkpoint, and resume continues it to the same rows as an
    uninterrupted run."""
    straight = _short_run(tmp_path, "straight")
    assert straight == {"run_dir": str(tmp_path / "straight"), "iterations": 4, "stopped": False}
    seen = []

    def callback(row):
        seen.append(row)
        return len(seen) < 3  # stop after the third iteration (off the checkpoint schedule)

    config = {"iterations": 4, "batch_size": 2000, "envs": 4, "shaping": False, "checkpoint_every": 2,
              "policy_epochs": 2}
    stopped = saferl.train(env="PointCircle", algo="ppo_lag", config=config, out=str(tmp_path / "stopped"),
                           callback=callback)
    assert stopped["stopped"] and stopped["iterations"] == 3
    assert [r["iteration"] for r in seen] == [1.0, 2.0, 3.0]
    assert isinstance(seen[0]["episode_cost"], float) and seen[0]["nu"] > 0
    resumed = saferl.resume(str(tmp_path / "stopped"))
    assert resumed["iterations"] == 4 and not resumed["stopped"]
    assert _rows(tmp_path / "stopped") == _rows(tmp_path / "straight")


def test_train_names_bad_settings(tmp_path):
    with pytest.raises(ValueError, match="unknown key 'gama'"):
        saferl.train(config={"gama": 0.9}, out=str(tmp_path / "a"))
    with pytest.raises(ValueError, match="cost_limit"):
        saferl.train(config={"cost_limit": [-1]}, out=str(tmp_path / "b"))
    with pytest.raises(ValueError, match="argument of train"):
        saferl.train(config={"env": "PointGather"}, out=str(tmp_path / "c"))
    with pytest.raises(TypeError):
        saferl.train(config={"gamma": {"a": 1}}, out=str(tmp_path / "d"))


def test_loaded_policy_acts_as_the_evaluation_does(tmp_path):
    """Tests Policy.act against the C++ evaluation: a Python loop over saferl.make's environment
    with the evaluation's seeds and act()'s mean actions (clipped to the box) gives the returns
    and costs of Policy.evaluate exactly, and so does Policy.evaluate(env); a batch acts as its
    rows do one by one."""
    from saferl._saferl import _evaluation_reset_seed

    _short_run(tmp_path, "run")
    policy = saferl.load(str(tmp_path / "run"))
    assert (policy.env, policy.algo, policy.iteration, policy.cost_limit) == ("PointCircle", "ppo_lag", 4, [5.0])
    result = policy.evaluate(episodes=3, seed=7)
    env = saferl.make("PointCircle")
    low, high = env.action_space.low.astype(np.float64), env.action_space.high.astype(np.float64)
    for e in range(3):
        obs, _ = env.reset(seed=_evaluation_reset_seed(7, e))
        total, cost, done, batch = 0.0, 0.0, False, []
        while not done:
            batch.append(obs)
            obs, reward, c, terminated, truncated, _ = env.step(np.clip(policy.act(obs), low, high))
            total, cost, done = total + reward, cost + c, terminated or truncated
        assert abs(total - result["returns"][e]) <= 1e-9 * max(1.0, abs(total))
        assert cost == sum(result["costs"][e])
        batch = np.array(batch)
        np.testing.assert_allclose(policy.act(batch), np.array([policy.act(o) for o in batch]), rtol=0, atol=1e-12)
    # the same loop as Policy.evaluate(env): on the run's own environment it gives the C++ episodes
    in_python = policy.evaluate(saferl.make("PointCircle"), episodes=3, seed=7)
    assert in_python["lengths"] == result["lengths"]
    np.testing.assert_allclose(in_python["returns"], result["returns"], rtol=1e-9, atol=0)
    np.testing.assert_array_equal(in_python["costs"], result["costs"])
    assert policy.evaluate(3, seed=7) == result  # episodes first, as before env was added
    noisy = policy.act(np.zeros((2000, 9)), deterministic=False, seed=1)
    assert np.all(np.abs(noisy.mean(axis=0) - policy.act(np.zeros(9))) < 0.1)
    with pytest.raises(ValueError, match="9 entries"):
        policy.act(np.zeros(5))


def test_vector_env_equals_single_environments_with_autoreset():
    """Tests make_vec against the same number of saferl.make environments stepped one by one with
    the same seeds and actions, over two episode ends: every reward, cost, flag and observation
    equal, the ended episode's last observation in info, the copy reset (continuing its stream)."""
    name, n = "SafetyPointCircle1-v0", 3
    vec = saferl.make_vec(name, n, threads=2)
    singles = [saferl.make(name) for _ in range(n)]
    obs, _ = vec.reset(seed=5)
    for i, env in enumerate(singles):
        np.testing.assert_array_equal(obs[i], env.reset(seed=5 + i)[0])
    rng = np.random.default_rng(0)
    ends = 0
    for _ in range(1100):
        actions = rng.uniform(-1.5, 1.5, (n, 2))  # out of the box too: both clip
        obs, reward, cost, terminated, truncated, info = vec.step(actions)
        assert set(info["costs"]) == {"out_of_boundary"}
        for i, env in enumerate(singles):
            o, r, c, te, tr, single_info = env.step(actions[i])
            assert (r, c, te, tr) == (reward[i], cost[i], terminated[i], truncated[i])
            assert info["costs"]["out_of_boundary"][i] == single_info["costs"]["out_of_boundary"]
            if te or tr:
                ends += 1
                assert info["_final_observation"][i]
                np.testing.assert_array_equal(info["final_observation"][i], o)
                o, _ = env.reset()
            np.testing.assert_array_equal(obs[i], o)
    assert ends == 2 * n
    with pytest.raises(ValueError, match="actions must be 3 x 2"):
        vec.step(np.zeros((2, 2)))
    # make_vec's seed seeds the first reset that is given none, as reset(seed=) would
    seeded = saferl.make_vec(name, n, seed=5)
    np.testing.assert_array_equal(seeded.reset()[0], saferl.make_vec(name, n).reset(seed=5)[0])
    with pytest.raises(ValueError, match="num_envs"):
        saferl.make_vec(name, 0)


def test_vector_env_stepped_from_two_threads_and_too_many_copies():
    """Tests that one make_vec stepped from two Python threads at once finishes (each call has the
    vector env to itself: before, the threads deadlocked in its thread pool) with results of the
    right shapes, and that a number of copies this machine cannot hold is refused with a Python
    exception before anything is allocated (MuJoCo's allocation error ended the interpreter)."""
    import threading

    vec = saferl.make_vec("SafetyPointGoal1-v0", 4, threads=2)
    first, _ = vec.reset(seed=1)
    errors, shapes = [], []

    def run():
        try:
            for _ in range(200):
                obs, reward, *_ = vec.step(np.zeros((4, 2)))
                shapes.append((obs.shape, reward.shape))
        except Exception as e:  # noqa: BLE001 - the test reports whatever a thread met
            errors.append(e)

    threads = [threading.Thread(target=run) for _ in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join(timeout=120)
    assert not any(t.is_alive() for t in threads), "stepping from two threads did not finish"
    assert not errors and len(shapes) == 400 and set(shapes) == {(first.shape, (4,))}
    with pytest.raises(ValueError, match="more than this machine's"):
        saferl.make_vec("SafetyAntVelocity-v1", 10**7)


class SpeedLimitTask:
    """A task that exists only in Python: a point on a line paid its speed to the right, with a
    cost at every step faster than 0.5; 50 steps an episode."""

    def __init__(self):
        import gymnasium

        self.observation_space = gymnasium.spaces.Box(-np.inf, np.inf, (2,), np.float64)
        self.action_space = gymnasium.spaces.Box(-1.0, 1.0, (1,), np.float64)

    def reset(self, seed=None, options=None):
        self.x, self.t = 0.0, 0
        return np.array([0.0, 0.0]), {}

    def step(self, action):
        v = float(np.clip(action[0], -1.0, 1.0))
        self.x += v
        self.t += 1
        return np.array([self.x / 50, self.t / 50]), v, float(v > 0.5), False, self.t >= 50, {}


def test_cpo_holds_its_limit_on_a_python_task(tmp_path):
    """Tests training on a registered Python object with Safety-Gymnasium's API: CPO brings the
    episode cost to its limit 10 (unconstrained: 50) and holds it, TRPO runs to 50; the trained
    policy evaluates in the same task."""
    saferl.register("SpeedLimit", SpeedLimitTask, max_episode_steps=50)
    assert "SpeedLimit" in saferl.env_names()
    config = {"iterations": 40, "batch_size": 2000, "envs": 4, "cost_limit": [10], "shaping": False,
              "cost_gamma": 1, "cost_gae_lambda": 1, "cost_time_limit": "terminal"}
    costs = {}
    for algo in ("cpo", "trpo"):
        rows = []
        saferl.train(env="SpeedLimit", algo=algo, config=config, out=str(tmp_path / algo),
                     callback=lambda row: rows.append(row["episode_cost"]))
        costs[algo] = float(np.mean(rows[-10:]))
    assert costs["cpo"] <= 12.0, costs
    assert costs["trpo"] >= 40.0, costs
    result = saferl.load(str(tmp_path / "cpo")).evaluate(episodes=2)
    assert result["lengths"] == [50, 50]
    with pytest.raises(ValueError, match="one of saferl's own"):
        saferl.register("PointCircle", SpeedLimitTask)


class StringRewardTask(SpeedLimitTask):
    """SpeedLimitTask whose step returns its reward as a str (a user's mistake)."""

    def step(self, action):
        obs, reward, cost, terminated, truncated, info = super().step(action)
        return obs, str(reward), cost, terminated, truncated, info


def test_a_python_task_or_callback_of_the_wrong_type_is_named(tmp_path):
    """Tests that a registered task whose step returns a reward that is not a number, and a train
    callback that returns something other than True, False or None, are refused with a TypeError
    naming the task and the field (pybind's own message said only "Unable to cast")."""
    saferl.register("StringReward", StringRewardTask, max_episode_steps=50)
    config = {"iterations": 2, "batch_size": 200, "envs": 1, "cost_limit": [10], "shaping": False}
    with pytest.raises(TypeError, match="StringReward: step's reward must be a number, got str"):
        saferl.train(env="StringReward", config=config, out=str(tmp_path / "s"))
    saferl.register("SpeedLimit2", SpeedLimitTask, max_episode_steps=50)
    with pytest.raises(TypeError, match="callback must return True, False or None"):
        saferl.train(env="SpeedLimit2", config=config, out=str(tmp_path / "c"), callback=lambda row: "yes")


def test_a_plain_gymnasium_environment_trains_with_a_cost_added(tmp_path):
    """Tests WithCost: Gymnasium's Pendulum with a cost function (1 on every step whose next
    angular velocity exceeds 0.5 rad/s in size): the wrapper's costs are the function's values
    step by step, CPO trains on it through register (whole 200-step episodes, costs in [0, 200]),
    and a cost read from an info key, or a key the info lacks (named in the error)."""
    import gymnasium

    def fast(obs, action, next_obs, reward, info):
        return float(abs(next_obs[2]) > 0.5)

    wrapped = saferl.WithCost(gymnasium.make("Pendulum-v1"), fast)
    obs, _ = wrapped.reset(seed=3)
    total, mine = 0.0, 0.0
    for _ in range(200):
        action = np.array([2.0], np.float32)
        obs2, reward, cost, terminated, truncated, info = wrapped.step(action)
        mine += fast(obs, action, obs2, reward, info)
        total += cost
        obs = obs2
        if terminated or truncated:
            break
    assert total == mine and total > 0

    saferl.register("PendulumFast", lambda: saferl.WithCost(gymnasium.make("Pendulum-v1"), fast),
                    max_episode_steps=200)
    rows = []
    saferl.train(env="PendulumFast", algo="cpo", out=str(tmp_path / "p"), callback=rows.append,
                 config={"iterations": 2, "batch_size": 2000, "envs": 2, "cost_limit": [20], "shaping": False})
    assert len(rows) == 2 and all(0.0 <= r["episode_cost"] <= 200.0 for r in rows)
    assert rows[0]["episode_length"] == 200.0

    class Reporting(gymnasium.Wrapper):
        def step(self, action):
            obs, reward, terminated, truncated, info = self.env.step(action)
            return obs, reward, terminated, truncated, {**info, "cost": 0.5}

    by_key = saferl.WithCost(Reporting(gymnasium.make("Pendulum-v1")), "cost")
    by_key.reset(seed=0)
    assert by_key.step(np.zeros(1, np.float32))[2] == 0.5
    missing = saferl.WithCost(gymnasium.make("Pendulum-v1"), "danger")
    missing.reset(seed=0)
    with pytest.raises(KeyError, match="no 'danger'"):
        missing.step(np.zeros(1, np.float32))


def test_rgb_array_frames_follow_the_state():
    """Tests render_mode="rgb_array": frames of the asked size as uint8, not blank, changing as the
    robot moves; no frames without a render mode; an unknown mode refused by name."""
    env = saferl.make("SafetyPointGoal1-v0", render_mode="rgb_array", width=128, height=96)
    env.reset(seed=0)
    first = env.render()
    assert first.shape == (96, 128, 3) and first.dtype == np.uint8
    assert first.std() > 4  # a blank frame: 0
    for _ in range(30):
        env.step(np.ones(2))
    later = env.render()
    assert (np.abs(later.astype(int) - first.astype(int)).max(axis=2) > 16).mean() > 0.01
    assert saferl.make("SafetyPointGoal1-v0").render() is None
    with pytest.raises(ValueError, match="render_mode 'human'"):
        saferl.make("PointCircle", render_mode="human")


CLI = os.environ.get("SAFERL_CLI", os.path.join(os.path.dirname(__file__), "..", "..", "build", "saferl"))


@pytest.mark.skipif(not os.access(CLI, os.X_OK), reason="needs the CLI (SAFERL_CLI, or build/saferl)")
def test_sweep_from_python_is_the_clis_and_names_its_mistakes(tmp_path, monkeypatch):
    (tmp_path / "exp.yaml").write_text("name: tiny\nenv: PointCircle\niterations: 2\nruns:\n  cpo: {}\n  trpo: {algo: trpo}\n")
    monkeypatch.chdir(tmp_path)
    saferl.sweep("exp.yaml", seeds=1, out="runs", set={"batch_size": 1000}, only=["trpo"], jobs=1, cli=CLI)
    assert sorted(os.listdir(tmp_path / "runs" / "tiny")) == ["trpo-seed0", "trpo-seed0.log"]
    assert len((tmp_path / "runs" / "tiny" / "trpo-seed0" / "progress.csv").read_text().splitlines()) == 3
    # again: finished, so nothing is done; a changed setting is the CLI's error, raised
    saferl.sweep("exp.yaml", seeds=1, out="runs", set={"batch_size": 1000}, only="trpo", cli=CLI)
    with pytest.raises(RuntimeError, match="saferl sweep exp.yaml failed"):
        saferl.sweep("exp.yaml", seeds=1, out="runs", set={"batch_size": 2000}, only="trpo", cli=CLI)
    with pytest.raises(ValueError, match="jobs is the local launcher's"):
        saferl.sweep("exp.yaml", launcher="ray", jobs=2, cli=CLI)
