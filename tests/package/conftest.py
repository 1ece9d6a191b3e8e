"""Hypothesis settings and strategies shared by the tests."""
import numpy as np
from hypothesis import HealthCheck, settings, strategies as st
from hypothesis.extra.numpy import arrays

import horn

settings.register_profile("horn", deadline=None, max_examples=150, derandomize=True,
                          suppress_health_check=[HealthCheck.too_slow])
settings.load_profile("horn")

unit_floats = st.floats(-1.0, 1.0, allow_nan=False, allow_infinity=False)

#: Baselines of any direction, lengths from 1e-3 to about 1.7.
baselines = arrays(np.float64, 3, elements=unit_floats).filter(lambda b: np.linalg.norm(b) > 1e-3)

#: Rotations from quaternions bounded away from zero, so half-turns (w = 0) are drawn too.
rotations = arrays(np.float64, 4, elements=unit_floats).filter(
    lambda q: np.linalg.norm(q) > 0.1).map(horn.rotation_from_quaternion)

#: Powers of ten across the float range where the squared terms would over- or underflow.
scales = st.integers(-150, 150).map(lambda k: 10.0 ** k)


def match(sol, b, R):
    """Largest relative error of the solution in ``sol`` that is closest to ``(b, R)``."""
    nb = np.linalg.norm(b)
    errs = [max(np.linalg.norm(sb - b) / nb, np.abs(sR - R).max()) for sb, sR in zip(sol.b, sol.R)]
    return min(errs)
