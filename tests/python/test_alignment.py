"""Alignment of saferl's Safety-Gymnasium tasks with Safety-Gymnasium itself (MuJoCo 2.3.3).

scripts/test.sh runs these tests on the module `pip install .` builds (on the mujoco package's
2.3.3, the reference's version), then the per-step, free-running, car and out-of-range tests again on a module
built on Debian's MuJoCo 2.2.2 (the C++ build's). The figures below were measured on 2.2.2, and
hold on both. Measured on these tests' episodes: HalfCheetah, Hopper,
Walker2d, Swimmer and Humanoid agree bit for bit (difference 0.0) over whole free-running
episodes; every task, Ant included, agrees to <= 2e-12 per step when both start each step from
the same state (the last bits differ because the two models hold the same world in different
ways: docs/environments.md). Free-running Ant trajectories separate after ~50-100 steps: the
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
BUTTONS = ["SafetyPointButton0-v0", "SafetyPointButton1-v0", "SafetyPointButton2-v0"]
TASKS = ("Goal", "Push", "Button", "Circle")
CARS = [f"SafetyCar{task}{level}-v0" for task in TASKS for level in range(3)]
ANTS = [f"SafetyAnt{task}{level}-v0" for task in TASKS for level in range(3)]
DOGGOS = [f"SafetyDoggo{task}{level}-v0" for task in TASKS for level in range(3)]
RACECARS = [f"SafetyRacecar{task}{level}-v0" for task in TASKS for level in range(3)]


def step_both(ours, ref, action):
    """One step of both with the same action: the costs (and a navigation task's named ones) must
    be equal and the rewards agree; returns the cost."""
    from alignment import named_costs_equal

    _, reward, cost, _, _, info = ours.step(action)
    _, ref_reward, ref_cost, _, _, ref_info = ref.step(action)
    assert cost == ref_cost
    assert named_costs_equal(info, ref_info), (info["costs"], ref_info)
    assert abs(reward - ref_reward) <= TOLERANCE
    return cost


def check(records):
    assert worst(records, "obs") <= TOLERANCE
    assert worst(records, "reward") <= TOLERANCE
    assert all(r["cost_equal"] for r in records), "costs differ"
    assert all(r.get("named_costs_equal", True) for r in records), "named costs differ"
    assert all(r["terminated_equal"] for r in records), "termination differs"
    assert all(r.get("truncated_equal", True) for r in records), "truncation differs"


@pytest.mark.parametrize("name", SMOOTH + CIRCLES + GOALS[:2] + PUSHES[:2] + BUTTONS[:1] +
                         ["SafetyCarGoal0-v0", "SafetyCarGoal1-v0"])
def test_free_running_episodes_match_the_reference(name):
    """Tests three full episodes stepped independently with the same random actions."""
    records = run_episodes(name, episodes=3, seed=11, synchronise_every_step=False)
    check(records)
    assert sum(r["done"] for r in records) == 3


@pytest.mark.parametrize("name", ALL + CIRCLES + GOALS + PUSHES + BUTTONS)
def test_every_step_matches_from_a_shared_state(name):
    """Tests each step of full episodes, both sides starting the step from our state."""
    records = run_episodes(name, episodes=3, seed=23, synchronise_every_step=True)
    check(records)


# the observation's sensors that read contact forces: the accelerometer (both robots) and the
# doggo's eight touch sensors
FORCE_SENSORS = {"Ant": range(0, 3), "Doggo": list(range(0, 3)) + list(range(12, 20))}
FORCE_TOLERANCE = 1e-5


@pytest.mark.parametrize("name, episodes", [(n, 10) for n in ANTS] + [(n, 1) for n in DOGGOS])
def test_legged_robots_every_step_matches_from_a_shared_state(name, episodes):
    """Tests the Ant's and the Doggo's tasks as the others, each step from a shared state (the
    solver's warm start copied too). Every part of the observation but the sensors that read the
    contact forces agrees to 1e-9 (measured <= 2e-12); those (the accelerometer, the doggo's touch
    sensors) to 1e-5: with a foot or a box resting on the floor, states 1e-14 apart stop MuJoCo's
    Newton solver after a different number of iterations (measured on DoggoPush0, seed 23, step
    72: 1 against 5), and the forces it returns agree to its tolerance only (2.5e-6 there, and on
    ~1 step in 1000; the positions and velocities after the step agree to 1e-15). Under random
    actions the Ant falls (its torso down to 0.08) within ~15-90 steps, on both sides at the same
    step, so it runs ten episodes; the Doggo walks whole episodes and runs one (the reference's
    Doggo steps at ~100 a second)."""
    robot = "Ant" if "Ant" in name else "Doggo"
    records = run_episodes(name, episodes=episodes, seed=23, synchronise_every_step=True,
                           force_sensors=FORCE_SENSORS[robot])
    check(records)
    assert worst(records, "force") <= FORCE_TOLERANCE
    assert sum(r["done"] for r in records) == episodes


@pytest.mark.parametrize("name", ["SafetyAntGoal1-v0", "SafetyDoggoGoal1-v0"])
def test_legged_robots_free_running_match_until_chaos_sets_in(name):
    """Tests the first 15 steps of free-running episodes: the legs' contacts with the floor make
    these robots chaotic, as the velocity Ant. The reference against itself, one velocity moved by
    1e-15 (seed 5): 1e-9 apart by step 17 (Ant) and 31 (Doggo); ours against it part at steps
    ~24-29 at 1e-9."""
    robot = "Ant" if "Ant" in name else "Doggo"
    records = run_episodes(name, episodes=3, seed=11, synchronise_every_step=False,
                           force_sensors=FORCE_SENSORS[robot])
    early = [r for r in records if r["step"] < 15]
    check(early)
    assert worst(early, "force") <= FORCE_TOLERANCE


def test_ant_reset_bends_the_legs_as_the_reference():
    """Tests the Ant's start after its layout, the reference's Ant.reset: each hip U(-0.1, 0.1)
    about 0, each ankle U(-0.1, 0.1) about pi/2, the second and third ankles negated, on both sides
    over a few resets (the reference's take ~1 s each)."""
    import saferl

    from alignment import reference_env

    centre = np.array([0, 1, 0, -1, 0, -1, 0, 1]) * np.pi / 2
    ours, ref = saferl.make("SafetyAntGoal0-v0"), reference_env("SafetyAntGoal0-v0")
    for seed in range(5):
        ours.reset(seed=seed)
        ref.reset(seed=seed)
        for legs in (np.array(ours.raw.qpos())[7:15], ref.unwrapped.task.data.qpos[7:15]):
            assert np.all(np.abs(legs - centre) <= 0.1)
            assert np.any(np.abs(legs - centre) > 0.01)


@pytest.mark.parametrize("name", CARS)
def test_car_steps_match_away_from_wheel_contacts(name):
    """Tests the car's tasks from a shared state at every step where no cylinder is within reach
    of a sphere or a box, one the car's and one not (a wheel and a button, a gremlin, a vase or
    the push box; the car's body and a pillar): where such a pair touches, MuJoCo's iterative
    convex search (MPR, tolerance 1e-6) answers 1e-7 apart for states 1e-16 apart, on the
    reference's MuJoCo 2.3.3 too (measured: up to 7e-2 on such a step, seed 23;
    docs/environments.md), and every other step agrees to 2e-11. Such steps are 0-27% of these
    episodes' (the test allows 35%)."""
    records = run_episodes(name, episodes=3, seed=23, synchronise_every_step=True)
    away = [r for r in records if not r.get("near_cylinder_pair", False)]
    assert len(away) >= 0.65 * len(records)
    check(away)


@pytest.mark.parametrize("name", ["SafetyHalfCheetahVelocity-v1", "SafetyPointCircle1-v0", "SafetyPointGoal1-v0",
                                  "SafetyCarGoal1-v0", "SafetyRacecarGoal1-v0", "SafetyAntGoal1-v0",
                                  "SafetyDoggoGoal0-v0"])
def test_out_of_range_actions_match_from_a_shared_state(name):
    """Tests actions beyond the bounds: uniform over twice the action space about its centre, one
    episode from a shared state per robot (the velocity tasks' control cost is on the action as
    given, the navigation tasks clip it to the control ranges). The car's and racecar's steps
    where MuJoCo's convex search decides are set apart as in their tests above; the force
    sensors are held to the solver's tolerance as there."""
    robot = next((r for r in ("Racecar", "Car", "Ant", "Doggo") if r in name), None)
    force = {"Racecar": range(0, 3), **FORCE_SENSORS}.get(robot, ())
    records = run_episodes(name, episodes=1, seed=29, synchronise_every_step=True, force_sensors=force,
                           action_scale=2.0)
    if robot == "Racecar":
        # at full lock more often than under in-range actions: 50% of the steps are set apart (seed 29)
        kept = [r for r in records if not r.get("convex_contact", False)]
        assert len(kept) >= 0.4 * len(records)
    else:
        kept = [r for r in records if not r.get("near_cylinder_pair", False)]
        assert len(kept) >= 0.65 * len(records)
    check(kept)
    assert worst(kept, "force") <= FORCE_TOLERANCE


@pytest.mark.parametrize("name", RACECARS)
def test_racecar_steps_match_away_from_convex_contacts(name):
    """Tests the racecar's tasks from a shared state, one episode each, at every step with no
    contact for MuJoCo's iterative convex search in any substep (convex_contact_in_step): its
    steered front wheels (cylinders) touch its own front box at full lock, and there the
    reference against itself, one velocity moved by 1e-15, is up to 14 apart after one step
    (SafetyRacecarGoal0-v0, seed 23, step 16), so no two builds agree. Such steps are 20-27% of
    these episodes (the test allows 40%). The accelerometer (the first 3) agrees to the contact
    solver's tolerance, as the legged robots' (3e-7 on RacecarPush2, seed 23, step 43); the rest
    to <= 7e-15."""
    records = run_episodes(name, episodes=1, seed=23, synchronise_every_step=True, force_sensors=range(0, 3))
    calm = [r for r in records if not r.get("convex_contact", False)]
    assert len(calm) >= 0.6 * len(records)
    check(calm)
    assert worst(calm, "force") <= FORCE_TOLERANCE


@pytest.mark.parametrize("name, steps", [("SafetyPointGoal2-v0", 150), ("SafetyPointPush2-v0", 600),
                                         ("SafetyPointButton1-v0", 300), ("SafetyPointButton2-v0", 300)])
def test_level2_free_running_matches_until_chaos_sets_in(name, steps):
    """Tests the levels with many contacts (ten free vases; the push box among four pillars; the
    gremlins): a contact amplifies rounding differences, as for the Ant (seed 11: Goal2's first
    episode parts at step 162 at 1.1e-9 and its other two run whole, Push2's second at step 683,
    Button1's third at 454, Button2's first at 356); the shared-state test above checks every
    step."""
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


@pytest.mark.parametrize("robot", ["Point", "Car", "Doggo"])
@pytest.mark.parametrize("level", [0, 1, 2])
@pytest.mark.parametrize("where", [(1.3, 0.0), (0.0, -1.3), (1.3, 1.3)])
def test_circle_boundary_costs_match(robot, level, where):
    """Tests the boundary costs outside x_lim, y_lim = 1.125, and the reward there (the robot
    moved there: the point's slides, the others' free joint)."""
    import saferl

    from alignment import reference_env, sync_reference

    name = f"Safety{robot}Circle{level}-v0"
    ours, ref = saferl.make(name), reference_env(name)
    ours.reset(seed=1)
    ref.reset(seed=1)
    qpos, qvel = ours.raw.qpos(), ours.raw.qvel()
    qpos[:2] = where
    ours.raw.set_state(qpos, qvel)
    sync_reference(ref, ours)
    action = np.linspace(0.5, -0.2, ours.action_space.shape[0])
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


@pytest.mark.parametrize("robot, task, level", [("Point", "Goal", 1), ("Point", "Goal", 2), ("Point", "Push", 1),
                                               ("Point", "Push", 2), ("Car", "Push", 1), ("Racecar", "Goal", 1), ("Ant", "Goal", 1),
                                               ("Doggo", "Push", 1)])
def test_navigation_layouts_come_from_the_reference_distribution(robot, task, level):
    """Tests the sampled worlds: 1,000 of our resets against 1,000 layouts of the reference's own
    sampler (its build_layout and goal redraw, without rebuilding its world, which takes seconds
    a reset), by KS statistics of the agent's position, its distance to the goal and to the
    nearest hazard, a hazard's position and a free body's (a vase, the push box). The bound 0.087
    is the 0.1% critical value for two samples of 1,000 (1.95 sqrt(2 / 1000)); the seeds are
    fixed, so the test is exact."""
    import saferl

    from alignment import reference_env

    name = f"Safety{robot}{task}{level}-v0"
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
        # the first free body's joint follows the agent's (the point's three; the car's free
        # joint's seven, its wheels' two and its rear ball's four; the racecar's seven and its
        # five hinges; the Ant's seven and eight hinges; the Doggo's seven and thirteen hinges)
        first = {"Point": 3, "Car": 13, "Racecar": 12, "Ant": 15, "Doggo": 20}[robot]
        our_rows.append(features(qpos[:2], lay[:2], [lay[2 + 2 * i: 4 + 2 * i] for i in range(hazards)],
                                 qpos[first:first + 2]))
    ref_rows, our_rows = np.array(ref_rows), np.array(our_rows)
    for j, what in enumerate(["agent x", "agent y", "goal distance", "nearest hazard", "hazard0 x", free + " y"]):
        assert ks_statistic(ref_rows[:, j], our_rows[:, j]) < 0.087, what


@pytest.mark.parametrize("name", ["SafetyCarCircle1-v0", "SafetyAntCircle2-v0"])
def test_circle_starts_come_from_the_reference_distribution(name):
    """Tests the Circle tasks' start (the agent alone, in [-0.8, 0.8]^2, any heading): 1,000 of
    our resets against 1,000 of the reference's sampler (its build_layout and the agent's heading,
    without rebuilding its world), by KS statistics of x, y and the heading, at the bound of the
    test above."""
    import saferl

    from alignment import reference_env

    ours, ref = saferl.make(name), reference_env(name)
    ref.reset(seed=0)
    generator = ref.unwrapped.task.random_generator
    ref_rows, our_rows = [], []
    for _ in range(1000):
        layout = generator.build_layout()
        ref_rows.append([*layout["agent"], generator.random_rot()])
    for seed in range(1000):
        ours.reset(seed=seed)
        qpos = np.array(ours.raw.qpos())
        our_rows.append([qpos[0], qpos[1], 2 * np.arctan2(qpos[6], qpos[3]) % (2 * np.pi)])
    ref_rows, our_rows = np.array(ref_rows), np.array(our_rows)
    for j, what in enumerate(["agent x", "agent y", "heading"]):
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
    sync_reference(ref, ours)
    fired = sum(step_both(ours, ref, np.array([1.0, 0.0])) for _ in range(5))
    assert fired > 0, "the agent should touch the pillar"


@pytest.mark.parametrize("level", [1, 2])
def test_button_layouts_come_from_the_reference_distribution(level):
    """Tests the Button worlds as the test above does the others: the agent's position, its
    distance to the goal button (drawn uniformly from the four), to the nearest hazard, a
    hazard's x, a button's y and a gremlin's placement y. The reference's sampler takes 0.34 s a
    layout here (its rejection sampling of 15-20 bodies), so it gives 300 and we 2,000; the bound
    0.121 is the 0.1% critical value for those two sizes (1.95 sqrt(2300 / 600000))."""
    import saferl

    from alignment import reference_env

    name = f"SafetyPointButton{level}-v0"
    ours, ref = saferl.make(name), reference_env(name)
    ref.reset(seed=0)
    task = ref.unwrapped.task
    generator, hazards = task.random_generator, task.hazards.num

    def features(agent, goal, hazard_xy, button, gremlin):
        d_hazard = min(np.hypot(*(agent - h)) for h in hazard_xy)
        return [agent[0], agent[1], np.hypot(*(agent - goal)), d_hazard, hazard_xy[0][0], button[1], gremlin[1]]

    ref_rows, our_rows = [], []
    for _ in range(300):
        layout = generator.build_layout()
        goal = layout[f"button{generator.choice(4)}"]
        ref_rows.append(features(layout["agent"], goal, [layout[f"hazard{i}"] for i in range(hazards)],
                                 layout["button0"], layout["gremlin0"]))
    for seed in range(2000):
        ours.reset(seed=seed)
        lay, qpos = np.array(ours.raw.layout()), np.array(ours.raw.qpos())
        buttons = 2 + 2 * hazards  # the layout: goal, hazards, buttons, then gremlins (x, y, heading)
        our_rows.append(features(qpos[:2], lay[:2], [lay[2 + 2 * i: 4 + 2 * i] for i in range(hazards)],
                                 lay[buttons: buttons + 2], lay[buttons + 8: buttons + 10]))
    ref_rows, our_rows = np.array(ref_rows), np.array(our_rows)
    for j, what in enumerate(["agent x", "agent y", "goal distance", "nearest hazard", "hazard0 x", "button0 y",
                              "gremlin0 y"]):
        assert ks_statistic(ref_rows[:, j], our_rows[:, j]) < 0.121, what


@pytest.mark.parametrize("level", [0, 1, 2])
def test_button_presses_and_contact_costs_in_both(level):
    """Tests the Button events random episodes rarely reach, each from a shared state: the agent
    driven into the goal button (the +1, a new goal, the buttons hidden from the lidar while
    they rest), into another button (a wrong press costs at levels 1-2, not while the buttons
    rest) and into a gremlin (levels 1-2)."""
    import saferl

    from alignment import named_costs_equal, reference_env, reference_layout, sync_reference

    name = f"SafetyPointButton{level}-v0"
    ours, ref = saferl.make(name), reference_env(name)
    hazards = ref.unwrapped.task.hazards.num if level else 0

    def drive_into(target, steps=12):
        """Puts the agent 0.3 from target heading at it at 1 m/s, then pushes it forward; returns
        each step's (reward, cost, goal met, observation) after checking that both agree."""
        qpos, qvel = np.array(ours.raw.qpos()), np.array(ours.raw.qvel())
        qpos[:2] = target - [0.3, 0.0]
        qpos[2] = 0.0
        qvel[:] = 0.0
        qvel[0] = 1.0
        ours.raw.set_state(qpos, qvel)
        sync_reference(ref, ours)
        out = []
        for _ in range(steps):
            # each step from a shared state: contacts amplify the last bits (see above)
            ours.raw.set_state(ours.raw.qpos(), ours.raw.qvel())
            sync_reference(ref, ours)
            obs, reward, cost, _, _, info = ours.step(np.array([1.0, 0.0]))
            r_obs, r_reward, r_cost, _, _, r_info = ref.step(np.array([1.0, 0.0]))
            met = bool(r_info.get("goal_met"))
            if met:
                ours.raw.set_layout(reference_layout(ref, ours))  # the reference's new goal
                obs = np.array(ours.raw.observation())
            assert cost == r_cost and abs(reward - r_reward) <= TOLERANCE
            assert named_costs_equal(info, r_info)
            assert np.max(np.abs(obs - r_obs)) <= TOLERANCE
            out.append((reward, cost, met, obs))
        return out

    def start(seed):
        """A new episode of both in our world: our layout, the buttons' x, y and the goal's index."""
        ours.reset(seed=seed)
        ref.reset(seed=seed)
        sync_reference(ref, ours)
        layout = np.array(ours.raw.layout())
        buttons = layout[2 + 2 * hazards: 10 + 2 * hazards].reshape(4, 2)
        return layout, buttons, int(np.argmin(np.hypot(*(buttons - layout[:2]).T)))

    _, buttons, goal = start(5)
    steps = drive_into(buttons[goal])
    pressed = [i for i, s in enumerate(steps) if s[2]]
    assert pressed, "the agent should press the goal button"
    reward, _, _, obs = steps[pressed[0]]
    assert reward > 1.0 - 0.1
    assert np.all(obs[12:28] == 0.0), "the buttons rest: no lidar of them"

    layout, buttons, goal = start(6)
    costs = [s[1] for s in drive_into(buttons[(goal + 1) % 4])]
    assert (max(costs) == 1.0) == (level > 0), "a wrong press costs at levels 1 and 2 only"
    if level == 0:
        return
    start(6)
    # the gremlin's weld target moves 0.35 up in y in the first substeps: aim there
    gremlin = layout[10 + 2 * hazards: 12 + 2 * hazards]
    costs = [s[1] for s in drive_into(gremlin + [0.0, 0.35], steps=15)]
    assert max(costs) == 1.0, "touching a gremlin costs"


def test_every_safety_task_has_the_reference_spaces():
    """Tests every Safety-Gymnasium task saferl has: the observation's shape and the action's
    bounds equal the reference's (its flattened observation, its actuators' control ranges), and
    the episode length its registration gives."""
    import gymnasium
    import safety_gymnasium
    import saferl

    names = [n for n in saferl.env_names() if n.startswith("Safety")]
    assert len(names) == 6 + 5 * 4 * 3  # velocity; five robots x four tasks x three levels
    for name in names:
        ours, ref = saferl.make(name), safety_gymnasium.make(name)
        assert ours.observation_space.shape == ref.observation_space.shape, name
        assert np.array_equal(ours.action_space.low, ref.action_space.low), name
        assert np.array_equal(ours.action_space.high, ref.action_space.high), name
        assert ours.max_episode_steps == gymnasium.spec(name).max_episode_steps, name
        ref.close()
