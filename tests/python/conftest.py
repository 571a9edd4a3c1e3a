import dataclasses
import os
import re
import sys
import warnings

# On a CPU with AVX-512 (AVX512_SKX), numpy 1.23 computes float64 sin and cos with Intel's SVML,
# which differs from the C library's in the last bit for about 60% of inputs (measured on this
# project's AMD EPYC VM). The reference's gremlins move by np.sin/np.cos of the time and ours by
# the C library's, and a gremlin's contact amplifies that last bit past the alignment's 1e-9
# (test_button_presses_and_contact_costs_in_both[1]: 1.6e-6 in the reward). numpy's own switch
# turns that dispatch off before numpy is imported, in this process and the ones it starts, so that
# the reference computes them as the C library does, as it does on machines without AVX-512.
# (On those, numpy warns that the feature is not there: the warning is not the test's business.)
os.environ.setdefault("NPY_DISABLE_CPU_FEATURES", "AVX512_SKX")
with warnings.catch_warnings():
    warnings.simplefilter("ignore")
    import numpy as np

sys.path.insert(0, os.path.dirname(__file__))
# the reference stack prints deprecation notes of packages we do not use
warnings.filterwarnings("ignore")

# Safety-Gymnasium 1.0.0 declares dataclass fields with numpy-array defaults, which Python 3.11
# refuses ("mutable default ... is not allowed"). Give each such field a factory that copies the
# array instead: the same values, one copy per instance, and nothing else changes.
if sys.version_info >= (3, 11):
    _get_field = dataclasses._get_field

    def _get_field_allowing_arrays(cls, name, type_, *rest):
        default = cls.__dict__.get(name, dataclasses.MISSING)
        if isinstance(default, np.ndarray):
            setattr(cls, name, dataclasses.field(default_factory=default.copy))
        return _get_field(cls, name, type_, *rest)

    dataclasses._get_field = _get_field_allowing_arrays


# The tiers. `scripts/test.sh` (what a contributor runs) checks each robot and each task once:
# the navigation tasks at level 1, every task family on the point robot and every other robot on
# Goal, and of the layout-distribution tests (statistical, the slowest) the point's Goal1 alone;
# `scripts/test.sh --full` (CI) runs every robot x task x level. The levels share their code, and
# so do the robots across tasks, so the default tier reaches every line the full one does.
_NAVIGATION = re.compile(r"Safety(Point|Car|Racecar|Ant|Doggo)(Goal|Push|Button|Circle)([012])-v0")


def _in_default_tier(item):
    params = getattr(item, "callspec", None)
    params = params.params if params is not None else {}
    name = item.originalname
    if name == "test_button_layouts_come_from_the_reference_distribution":
        return False
    if name == "test_navigation_layouts_come_from_the_reference_distribution":
        return (params.get("robot"), params.get("task"), params.get("level")) == ("Point", "Goal", 1)
    if name == "test_circle_boundary_costs_match":
        return params.get("robot") == "Point" and params.get("level") == 1
    for value in params.values():
        match = _NAVIGATION.fullmatch(value) if isinstance(value, str) else None
        if match:
            robot, task, level = match.groups()
            return level == "1" and (robot == "Point" or task == "Goal")
    return True


def pytest_configure(config):
    config.addinivalue_line("markers", "full: run by scripts/test.sh --full only (see conftest.py's tiers)")


def pytest_collection_modifyitems(config, items):
    for item in items:
        if not _in_default_tier(item):
            item.add_marker("full")  # (by name: the scripts that import this file have no pytest)
