import dataclasses
import os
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
