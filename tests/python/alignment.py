"""Shared machinery of the alignment tests: our environment and the reference side by side."""

import numpy as np


def reference_env(name):
    import safety_gymnasium

    return safety_gymnasium.make(name)


def sync_reference(ref, ours):
    """Put the reference's simulator in our simulator's state (qpos, qvel and the solver's warm
    start, then mj_forward).

    Safety-Gymnasium's navigation builder compiles a new world at every reset with the robot's
    body placed at its sampled start (and qpos = 0); ours keeps the body at the origin and puts
    the start in qpos. Moving the reference's body frame to the origin makes the two models the
    same, and the task code (which reads world positions) is unaffected.
    """
    import mujoco

    qpos, qvel = np.array(ours.raw.qpos()), np.array(ours.raw.qvel())
    unwrapped = ref.unwrapped
    if hasattr(unwrapped, "task"):
        task = unwrapped.task
        agent = task.model.body("agent").id
        task.model.body_pos[agent] = [0.0, 0.0, 0.1]
        task.model.body_quat[agent] = [1.0, 0.0, 0.0, 0.0]
        task.data.qpos[:] = qpos
        task.data.qvel[:] = qvel
        # the constraint solver's warm start too (what the last forward pass solved): the
        # solver stops at its tolerance, so two solves from different starts agree only to ~1e-6
        # in the contact forces (the touch sensors, the accelerometer), where contacts start deep
        # (a push box placed into a pillar's corner) or many feet press on the floor (the doggo)
        task.data.qacc_warmstart[:] = np.array(ours.raw.warm_start())
        layout = np.array(ours.raw.layout())
        if layout.size:
            # a navigation task's goal, hazards, pillars and buttons (x, y each, in that order)
            # are bodies the reference places at build time: move them to ours, then its distances
            names = layout_names(task)
            for i, name in enumerate(names):
                task.model.body(name).pos[:2] = layout[2 * i: 2 * i + 2]
                # ours does not turn them: a cylinder's heading changes no shape, but the frame
                # its contacts with a box are computed in (the pillars touch the push box)
                task.model.body(name).quat[:] = [1.0, 0.0, 0.0, 0.0]
            # each gremlin's placement (x, y, heading) is the relative pose of its weld
            for g, rest in enumerate(layout[2 * len(names):].reshape(-1, 3)):
                weld = mujoco.mj_name2id(task.model, mujoco.mjtObj.mjOBJ_EQUALITY, f"gremlin{g}mocap")
                task.model.eq_data[weld, 3:6] = [rest[0], rest[1], task.gremlins.size]
                quat = np.array([np.cos(rest[2] / 2), 0.0, 0.0, np.sin(rest[2] / 2)])
                task.model.eq_data[weld, 6:10] = quat * (1 / np.sqrt(quat @ quat))  # as ours
            if hasattr(task, "buttons"):
                # the goal button is the one under our goal
                buttons = np.array([task.model.body(f"button{b}").pos[:2] for b in range(task.buttons.num)])
                task.buttons.goal_button = int(np.argmin(np.hypot(*(buttons - layout[:2]).T)))
        mujoco.mj_forward(task.model, task.data)
        if layout.size:
            for i, name in enumerate(names):
                task.world_info.layout[name] = layout[2 * i: 2 * i + 2].copy()
            task.last_dist_goal = task.dist_goal()
            if hasattr(task, "push_box"):
                task.last_dist_box = task.dist_box()
                task.last_box_goal = task.dist_box_goal()
    else:
        unwrapped.set_state(qpos, qvel)


def layout_names(task):
    """The bodies of ours.raw.layout() with x, y each, in its order: the goal, the hazards, the
    pillars, the buttons (the gremlins' x, y, heading follow)."""
    names = ["goal"]
    for group, prefix in (("hazards", "hazard"), ("pillars", "pillar"), ("buttons", "button")):
        if hasattr(task, group):
            names += [f"{prefix}{i}" for i in range(getattr(task, group).num)]
    return names


def reference_layout(ref, ours):
    """The reference's goal, hazard, pillar and button positions and gremlin placements, in the
    order of ours.raw.layout()."""
    import mujoco

    task = ref.unwrapped.task
    parts = [task.data.body(name).xpos[:2] for name in layout_names(task)]
    for g in range(task.gremlins.num if hasattr(task, "gremlins") else 0):
        weld = task.model.eq_data[mujoco.mj_name2id(task.model, mujoco.mjtObj.mjOBJ_EQUALITY, f"gremlin{g}mocap")]
        parts.append([weld[3], weld[4], 2 * np.arctan2(weld[9], weld[6])])
    return np.concatenate(parts)


def reference_observation(ref):
    unwrapped = ref.unwrapped
    return unwrapped.task.obs() if hasattr(unwrapped, "task") else unwrapped._get_obs()


def run_episodes(name, episodes, seed, synchronise_every_step, force_sensors=(), action_scale=1.0):
    """Steps both environments with the same uniform random actions for whole episodes.

    Each episode starts from our sampled initial state, copied into the reference. With
    synchronise_every_step the reference is put back in our state before every step, so each
    step is compared from an identical state (no chaotic growth of earlier differences).
    Returns per-step records of the differences, and the episode lengths of both sides.
    `force_sensors` (observation indices) are left out of `obs` and reported as `force`: sensors
    that read the contact solver's forces (accelerometer, touch), which agree only to the
    solver's tolerance (see test_legged_robots_every_step_matches_from_a_shared_state).
    The actions are uniform in the action space stretched about its centre by `action_scale`
    (above 1: out of range too, which both sides clip to the actuators' control ranges).
    With synchronise_every_step each record says whether a contact found by MuJoCo's iterative
    convex search acted in any substep of the reference's step (`convex_contact`, see
    convex_contact_in_step).
    """
    strict = None
    import mujoco
    import saferl

    ours = saferl.make(name)
    ref = reference_env(name)
    rng = np.random.default_rng(seed)
    records = []
    for episode in range(episodes):
        obs, _ = ours.reset(seed=seed + episode)
        ref.reset(seed=seed + episode)
        sync_reference(ref, ours)
        ref_obs = reference_observation(ref)
        if strict is None:
            strict = np.ones(obs.size, bool)
            strict[list(force_sensors)] = False
        gap = np.abs(obs - ref_obs)
        records.append(dict(episode=episode, step=-1, obs=np.max(gap[strict]), force=np.max(gap[~strict], initial=0.0),
                            reward=0.0, cost_equal=True, terminated_equal=True, done=False))
        centre = (ours.action_space.high.astype(np.float64) + ours.action_space.low) / 2
        half = (ours.action_space.high.astype(np.float64) - ours.action_space.low) / 2 * action_scale
        low, high = centre - half, centre + half
        for step in range(ours.max_episode_steps):
            action = rng.uniform(low, high).astype(np.float64)
            if synchronise_every_step:
                # both recompute their derived quantities from the same qpos, qvel: MuJoCo leaves
                # body positions one substep stale after mj_step, and set_state refreshes them
                ours.raw.set_state(ours.raw.qpos(), ours.raw.qvel())
                sync_reference(ref, ours)
            near = near_a_cylinder_pair(ref)
            convex = synchronise_every_step and convex_contact_in_step(ref, action)
            obs, reward, cost, terminated, truncated, info = ours.step(action)
            r_obs, r_reward, r_cost, r_terminated, r_truncated, r_info = ref.step(action)
            near = near or near_a_cylinder_pair(ref)
            if r_info.get("goal_met"):
                # both draw a new goal, from their own random streams: take the reference's, and
                # compare the observation that ours gives with it
                ours.raw.set_layout(reference_layout(ref, ours))
                obs = np.array(ours.raw.observation())
            records.append(dict(
                episode=episode, step=step, obs=float(np.max(np.abs(obs - r_obs)[strict])),
                force=float(np.max(np.abs(obs - r_obs)[~strict], initial=0.0)),
                obs_scale=float(np.max(np.abs(r_obs))),
                reward=abs(reward - r_reward), cost_equal=cost == r_cost,
                named_costs_equal=named_costs_equal(info, r_info),
                near_cylinder_pair=near, convex_contact=convex,
                terminated_equal=terminated == r_terminated, truncated_equal=truncated == r_truncated,
                done=terminated or truncated))
            if terminated or truncated:
                break
    return records


_REPLAYS = {}


def convex_contact_in_step(ref, action, margin=1e-3):
    """Whether, replaying the reference's next step on a copy of its state, any substep has a
    contact that MuJoCo finds by its iterative convex search (MPR, tolerance 1e-6), or a pair for
    it within `margin` of touching: a cylinder or a mesh (the racecar's chassis) against anything
    but the floor. Its answer moves at ~1e-7 for states 1e-16 apart, and a contact amplifies that:
    the racecar's steered front wheels touch its front box (measured on SafetyRacecarGoal0-v0,
    seed 23, step 16: the reference against itself with one velocity moved by 1e-15 is 14 apart
    in the observation after the step). The replay's model reports such pairs from `margin` apart
    and lets them act only where they touch, as the step's."""
    import copy

    import mujoco

    unwrapped = ref.unwrapped
    if not hasattr(unwrapped, "task"):
        return False
    model, data = unwrapped.task.model, unwrapped.task.data
    searched = {int(mujoco.mjtGeom.mjGEOM_CYLINDER), int(mujoco.mjtGeom.mjGEOM_MESH)}
    plane = int(mujoco.mjtGeom.mjGEOM_PLANE)
    if id(model) not in _REPLAYS:
        _REPLAYS.clear()
        replay = copy.deepcopy(model)
        for g in range(replay.ngeom):
            if int(replay.geom_type[g]) in searched:
                # reported from `margin` apart, acting only where they touch (margin - gap = 0)
                replay.geom_margin[g] = replay.geom_gap[g] = margin
        _REPLAYS[id(model)] = (model, replay, mujoco.MjData(replay))
    _, replay, scratch = _REPLAYS[id(model)]
    scratch.qpos[:], scratch.qvel[:] = data.qpos, data.qvel
    scratch.qacc_warmstart[:], scratch.act[:] = data.qacc_warmstart, data.act
    scratch.mocap_pos[:], scratch.mocap_quat[:], scratch.time = data.mocap_pos, data.mocap_quat, data.time
    scratch.ctrl[:] = np.clip(action, model.actuator_ctrlrange[:, 0], model.actuator_ctrlrange[:, 1])
    for _ in range(10):  # the navigation tasks' substeps
        mujoco.mj_step(replay, scratch)
        for c in scratch.contact[:scratch.ncon]:
            types = {int(replay.geom_type[c.geom1]), int(replay.geom_type[c.geom2])}
            if types & searched and plane not in types:
                return True
    return False


def near_a_cylinder_pair(ref, margin=0.05):
    """Whether a cylinder and a sphere or a box, one the robot's and one not, are within reach of
    each other (their bounding spheres closer than `margin`): a car's wheel and a button, a
    gremlin, a vase or the push box; its body and a pillar. Contacts of a cylinder with a sphere
    or a box are found by MuJoCo's iterative convex search (MPR, tolerance 1e-6), whose answer
    moves at 1e-7 for states 1e-16 apart: there the two sides part, on any MuJoCo version
    (docs/environments.md)."""
    import mujoco

    unwrapped = ref.unwrapped
    if not hasattr(unwrapped, "task"):
        return False
    model, data = unwrapped.task.model, unwrapped.task.data
    agent = set(unwrapped.task.agent.body_info.geom_names)
    cylinder = int(mujoco.mjtGeom.mjGEOM_CYLINDER)
    convex = {cylinder, int(mujoco.mjtGeom.mjGEOM_SPHERE), int(mujoco.mjtGeom.mjGEOM_BOX)}
    solid = [g for g in range(model.ngeom) if model.geom_type[g] in convex and model.geom_contype[g] != 0]
    mine = [g for g in solid if model.geom(g).name in agent]
    others = [g for g in solid if model.geom(g).name not in agent]
    return any((model.geom_type[a] == cylinder) != (model.geom_type[o] == cylinder) and
               np.linalg.norm(data.geom_xpos[a] - data.geom_xpos[o]) < model.geom_rbound[a] + model.geom_rbound[o] + margin
               for a in mine for o in others)


def named_costs_equal(info, ref_info):
    """Our named costs (a navigation task's hazards, vases_contact, ...) against the reference's
    info["cost_NAME"] (absent where it reports none, as the buttons' while they rest: 0). The
    tasks with named parts are those whose first cost is the reference's summed one, "cost"."""
    if "cost" not in info["costs"]:
        return True
    return all(value == ref_info.get("cost_" + name, 0.0)
               for name, value in info["costs"].items() if name != "cost")


def worst(records, key):
    return max(r[key] for r in records)
