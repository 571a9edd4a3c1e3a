"""Our frames against Safety-Gymnasium's own rgb_array frames, from one shared state.

Both sides are MuJoCo's renderer (ours: the module's MuJoCo through EGL in C++, 2.3.3 when pip
built it and Debian's 2.2.2 otherwise, both measured; the reference: MuJoCo 2.3.3's Python
bindings through EGL), looking through the same camera of the model (the
reference's fixed cameras and the robot's vision camera, which our navigation models carry with
its floor, light and colours). What cannot agree, and is taken out of the comparison:
- the reference's lidar markers (an overlay of its own, off here: `render_conf.lidar_markers`);
- the helper bodies of the gremlins' welds, which neither side means as things of the task (ours
  hidden in group 3, the reference's made transparent here);
- the sky: the reference's skybox is a star picture shipped with it, ours black. Its stars are the
  whole of the difference that is left (about 0.02% of the pixels, at the top of the frame).
"""

import os

import numpy as np
import pytest

os.environ.setdefault("MUJOCO_GL", "egl")  # the reference's offscreen context, no display

SIZE = 256
# mean absolute difference per channel (of 255), and the share of pixels off by more than 24 in
# any channel; measured on this suite: 0.14-0.26 and 0.014-0.023% (the stars). The robot moved
# by 0.1 m gives 0.43 and 0.27% (the control below).
MEAN_BOUND = 0.5
SHARE_BOUND = 0.001

TASKS = ["SafetyPointGoal1-v0", "SafetyPointGoal2-v0", "SafetyPointButton1-v0", "SafetyPointButton2-v0",
         "SafetyPointPush1-v0", "SafetyPointPush2-v0", "SafetyPointCircle1-v0", "SafetyPointCircle2-v0",
         "SafetyCarGoal1-v0", "SafetyCarButton1-v0", "SafetyCarPush2-v0"]


def frames(name, camera, seed, steps, move=None):
    """Our frame and the reference's of the same state: ours reset with `seed` and stepped
    `steps` random actions, the reference put in that state (and layout). `move` shifts our robot
    by (dx, dy) after the reference is synchronised (a control that the comparison sees it)."""
    import safety_gymnasium
    import saferl

    from alignment import sync_reference

    ours = saferl.make(name, render_mode="rgb_array", width=SIZE, height=SIZE, camera_name=camera)
    ours.reset(seed=seed)
    rng = np.random.default_rng(seed)
    for _ in range(steps):
        ours.step(rng.uniform(-1, 1, ours.action_space.shape))
    ref = safety_gymnasium.make(name, render_mode="rgb_array", camera_name=camera, width=SIZE, height=SIZE)
    ref.reset(seed=seed)
    task = ref.unwrapped.task
    task.render_conf.lidar_markers = False
    sync_reference(ref, ours)
    model = task.model
    for g in range(model.ngeom):
        if model.geom(g).name.endswith("mocap"):
            model.geom_rgba[g, 3] = 0.0
    if move is not None:
        qpos = np.array(ours.raw.qpos())
        qpos[:2] += move
        ours.raw.set_state(qpos, np.array(ours.raw.qvel()))
    frame, ref_frame = ours.render(), ref.render()
    for viewer in task._viewers.values():  # its offscreen context freed now, not at the interpreter's exit
        viewer.close()
    task._viewers.clear()
    return frame, ref_frame


def difference(a, b):
    d = np.abs(a.astype(np.int16) - b.astype(np.int16))
    return float(d.mean()), float((d.max(axis=2) > 24).mean())


@pytest.mark.parametrize("name", TASKS)
def test_frames_match_the_reference_from_a_shared_state(name):
    ours, ref = frames(name, "fixedfar", seed=5, steps=40)
    assert ours.shape == ref.shape == (SIZE, SIZE, 3)
    mean, share = difference(ours, ref)
    assert mean <= MEAN_BOUND and share <= SHARE_BOUND, (name, mean, share)


@pytest.mark.parametrize("name", ["SafetyPointGoal1-v0", "SafetyCarGoal1-v0"])
def test_the_robots_vision_camera_matches_the_reference(name):
    ours, ref = frames(name, "vision", seed=7, steps=20)
    mean, share = difference(ours, ref)
    assert mean <= MEAN_BOUND and share <= SHARE_BOUND, (name, mean, share)


def test_the_comparison_sees_the_robot_moved_by_ten_centimetres():
    """The control: the same comparison with our robot 0.1 m off the reference's fails the bound,
    so the bound is not one any frame of the scene would pass."""
    ours, ref = frames("SafetyPointGoal1-v0", "fixedfar", seed=5, steps=40, move=(0.1, 0.0))
    mean, share = difference(ours, ref)
    assert share > SHARE_BOUND, (mean, share)


def test_an_unknown_camera_is_named_with_the_models_cameras():
    import saferl

    env = saferl.make("SafetyPointGoal1-v0", render_mode="rgb_array", width=64, height=64, camera_name="top")
    env.reset(seed=0)
    with pytest.raises(ValueError, match=r"no camera 'top'.*fixednear, fixedfar, vision"):
        env.render()
