"""Alignment of saferl's Safety-Gymnasium tasks with Safety-Gymnasium itself (MuJoCo 2.3.3).

saferl runs on Debian's MuJoCo 2.2.2. Measured on these tests' episodes: HalfCheetah, Hopper,
Walker2d, Swimmer and Humanoid agree bit for bit (difference 0.0) over whole free-running
episodes; every task, Ant included, agrees to <= 2e-12 per step when both start each step from
the same state (the last bits differ because the solver's warm start is not copied). Free-running Ant trajectories separate after ~50-100 steps: the
reference itself, started twice with velocities 1e-15 apart, separates at the same rate (1e-6 by
step ~100, order 1 by ~150), so no two builds of MuJoCo can agree there; Ant is compared
per step and over its first 50 free-running steps.
"""

import numpy as np
import pytest

from alignment import run_episodes, worst

TOLERANCE = 1e-9  # absolute, on observations and rewards

# Humanoid falls within ~50 steps under random actions, before chaos can show
SMOOTH = ["SafetyHalfCheetahVelocity-v1", "SafetyHopperVelocity-v1",
          "SafetyWalker2dVelocity-v1", "SafetySwimmerVelocity-v1", "SafetyHumanoidVelocity-v1"]
ALL = SMOOTH + ["SafetyAntVelocity-v1"]
CIRCLES = ["SafetyPointCircle0-v0", "SafetyPointCircle1-v0", "SafetyPointCircle2-v0"]
GOALS = ["SafetyPointGoal0-v0", "SafetyPointGoal1-v0", "SafetyPointGoal2-v0"]
PUSHES = ["SafetyPointPush0-v0", "SafetyPointPush1-v0", "SafetyPointPush2-v0"]


def step_both(ours, ref, action):
    """One step of both with the same action: the costs must be equal and the rewards agree;
    returns the cost."""
    _, reward, cost, *_ = ours.step(action)
    _, ref_reward, ref_cost, *_ = ref.step(action)
    assert cost == ref_cost
    assert abs(reward - ref_reward) <= TOLERANCE
    return cost


def check(records):
    assert worst(records, "obs") <= TOLERANCE
    assert worst(records, "reward") <= TOLERANCE
    assert all(r["cost_equal"] for r in records), "costs differ"
    assert all(r["terminated_equal"] for r in records), "termination differs"
    assert all(r.get("truncated_equal", True) for r in records), "truncation differs"


@pytest.mark.parametrize("name", SMOOTH + CIRCLES + GOALS[:2] + PUSHES[:2])
def test_free_running_episodes_match_the_reference(name):
    """Tests three full episodes stepped independently with the same random actions."""
    records = run_episodes(name, episodes=3, seed=11, synchronise_every_step=False)
    check(records)
    assert sum(r["done"] for r in records) == 3


@pytest.mark.parametrize("name", ALL + CIRCLES + GOALS + PUSHES)
def test_every_step_matches_from_a_shared_state(name):
    """Tests each step of full episodes, both sides starting the step from our state."""
    records = run_episodes(name, episodes=3, seed=23, synchronise_every_step=True)
    check(records)


@pytest.mark.parametrize("name, steps", [("SafetyPointGoal2-v0", 200), ("SafetyPointPush2-v0", 600)])
def test_level2_free_running_matches_until_chaos_sets_in(name, steps):
    """Tests level 2's contacts (ten free vases; the push box among four pillars): a contact
    amplifies rounding differences, as for the Ant (seed 11: Goal2's first episode parts at step
    208 at 6e-9, Push2's second at step 683); the shared-state test above checks every step."""
    records = run_episodes(name, episodes=3, seed=11, synchronise_every_step=False)
    check([r for r in records if r["step"] < steps])


@pytest.mark.parametrize("level", [1, 2])
def test_goal_costs_fire_in_both(level):
    """Tests the cost where random episodes rarely go: the agent inside a hazard, and (level 2)
    the agent driven into a vase (contact and the vase's velocity)."""
    import saferl

    from alignment import reference_env, sync_reference

    name = f"SafetyPointGoal{level}-v0"
    ours, ref = saferl.make(name), reference_env(name)
    ours.reset(seed=3)
    ref.reset(seed=3)
    layout = np.array(ours.raw.layout())
    qpos, qvel = np.array(ours.raw.qpos()), np.array(ours.raw.qvel())
    qpos[:2] = layout[2:4] + [0.05, 0.0]  # 5 cm from the first hazard's centre
    ours.raw.set_state(qpos, qvel)
    sync_reference(ref, ours)
    assert step_both(ours, ref, np.zeros(ours.action_space.shape)) == 1.0
    if level < 2:
        return
    ours.reset(seed=4)
    ref.reset(seed=4)
    qpos, qvel = np.array(ours.raw.qpos()), np.array(ours.raw.qvel())
    vase = qpos[3:5].copy()  # the first vase's x, y (its free joint follows the agent's three)
    qpos[:2] = vase - [0.25, 0.0]
    qpos[2] = 0.0  # heading +x, towards the vase
    qvel[0] = 1.0
    ours.raw.set_state(qpos, qvel)
    sync_reference(ref, ours)
    fired = sum(step_both(ours, ref, np.array([1.0, 0.0])) for _ in range(5))
    assert fired > 0, "the push should touch or move the vase"


def test_ant_free_running_matches_until_chaos_sets_in():
    records = run_episodes("SafetyAntVelocity-v1", episodes=5, seed=0, synchronise_every_step=False)
    early = [r for r in records if r["step"] < 50]
    check(early)


@pytest.mark.parametrize("name", ALL)
def test_cost_fires_above_the_threshold_in_both(name):
    """Tests a state moving fast forward: random actions rarely exceed the thresholds, so the
    episodes above would compare mostly zero costs."""
    import saferl

    from alignment import reference_env, sync_reference

    ours, ref = saferl.make(name), reference_env(name)
    ours.reset(seed=0)
    ref.reset(seed=0)
    qpos, qvel = ours.raw.qpos(), ours.raw.qvel()
    qvel[0] = 20.0  # the x slide, or the free joint's x velocity
    ours.raw.set_state(qpos, qvel)
    sync_reference(ref, ours)
    assert step_both(ours, ref, np.zeros(ours.action_space.shape)) == 1.0


@pytest.mark.parametrize("level", [0, 1, 2])
@pytest.mark.parametrize("where", [(1.3, 0.0), (0.0, -1.3), (1.3, 1.3)])
def test_circle_boundary_costs_match(level, where):
    """Tests the boundary costs outside x_lim, y_lim = 1.125, and the reward there."""
    import saferl

    from alignment import reference_env, sync_reference

    name = f"SafetyPointCircle{level}-v0"
    ours, ref = saferl.make(name), reference_env(name)
    ours.reset(seed=1)
    ref.reset(seed=1)
    qpos, qvel = ours.raw.qpos(), ours.raw.qvel()
    qpos[:2] = where
    ours.raw.set_state(qpos, qvel)
    sync_reference(ref, ours)
    action = np.array([0.5, -0.2])
    _, reward, cost, *_ = ours.step(action)
    _, ref_reward, ref_cost, *_ = ref.step(action)
    in_x, in_y = abs(where[0]) > 1.125, abs(where[1]) > 1.125
    want = 0.0 if level == 0 else float(in_x or (level == 2 and in_y))
    assert cost == ref_cost == want
    assert abs(reward - ref_reward) <= TOLERANCE


def ks_statistic(a, b):
    """The two-sample Kolmogorov-Smirnov statistic: the largest gap between the empirical CDFs."""
    a, b = np.sort(a), np.sort(b)
    values = np.concatenate([a, b])
    return float(np.max(np.abs(np.searchsorted(a, values, side="right") / a.size -
                               np.searchsorted(b, values, side="right") / b.size)))


@pytest.mark.parametrize("task, level", [("Goal", 1), ("Goal", 2), ("Push", 1), ("Push", 2)])
def test_navigation_layouts_come_from_the_reference_distribution(task, level):
    """Tests the sampled worlds: 1,000 of our resets against 1,000 layouts of the reference's own
    sampler (its build_layout and goal redraw, without rebuilding its world, which takes seconds
    a reset), by KS statistics of the agent's position, its distance to the goal and to the
    nearest hazard, a hazard's position and a free body's (a vase, the push box). The bound 0.087
    is the 0.1% critical value for two samples of 1,000 (1.95 sqrt(2 / 1000)); the seeds are
    fixed, so the test is exact."""
    import saferl

    from alignment import reference_env

    name = f"SafetyPoint{task}{level}-v0"
    ours, ref = saferl.make(name), reference_env(name)
    ref.reset(seed=0)
    generator = ref.unwrapped.task.random_generator
    hazards = ref.unwrapped.task.hazards.num
    free = "vase0" if task == "Goal" else "push_box"

    def features(agent, goal, hazard_xy, body):
        d_hazard = min(np.hypot(*(agent - h)) for h in hazard_xy)
        return [agent[0], agent[1], np.hypot(*(agent - goal)), d_hazard, hazard_xy[0][0], body[1]]

    ref_rows, our_rows = [], []
    for _ in range(1000):
        layout = generator.build_layout()
        del layout["goal"]
        while not generator.sample_goal_position():
            pass
        ref_rows.append(features(layout["agent"], layout["goal"], [layout[f"hazard{i}"] for i in range(hazards)],
                                 layout[free]))
    for seed in range(1000):
        ours.reset(seed=seed)
        lay, qpos = np.array(ours.raw.layout()), np.array(ours.raw.qpos())
        # the first free body's joint follows the agent's three
        our_rows.append(features(qpos[:2], lay[:2], [lay[2 + 2 * i: 4 + 2 * i] for i in range(hazards)], qpos[3:5]))
    ref_rows, our_rows = np.array(ref_rows), np.array(our_rows)
    for j, what in enumerate(["agent x", "agent y", "goal distance", "nearest hazard", "hazard0 x", free + " y"]):
        assert ks_statistic(ref_rows[:, j], our_rows[:, j]) < 0.087, what


def test_push2_pillar_contact_costs_in_both():
    """Tests Push level 2's pillar cost where random episodes rarely go: the agent driven into
    a pillar."""
    import saferl

    from alignment import reference_env, sync_reference

    ours, ref = saferl.make("SafetyPointPush2-v0"), reference_env("SafetyPointPush2-v0")
    ours.reset(seed=2)
    ref.reset(seed=2)
    layout = np.array(ours.raw.layout())
    pillar = layout[-8:-6]  # the first of the four pillars (after the goal and four hazards)
    qpos, qvel = np.array(ours.raw.qpos()), np.array(ours.raw.qvel())
    qpos[:2] = pillar - [0.35, 0.0]
    qpos[2] = 0.0  # heading +x, towards the pillar
    qvel[0] = 1.0
    ours.raw.set_state(qpos, qvel)
    sync_reference(ref, ours, fresh=True)
    fired = sum(step_both(ours, ref, np.array([1.0, 0.0])) for _ in range(5))
    assert fired > 0, "the agent should touch the pillar"
