import dataclasses
import os
import sys
import warnings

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
