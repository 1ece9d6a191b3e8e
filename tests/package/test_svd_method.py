import numpy as np
from hypothesis import given

import horn
from conftest import baselines, match, rotations, scales


@given(baselines, rotations, scales)
def test_svd_method_round_trips_and_agrees_with_horn(b, R, k):
    E = k * horn.essential(b, R)
    s, h = horn.svd_decompose(E), horn.decompose(E)
    assert match(horn.Solutions(s.b / k, s.R), b, R) < 1e-10
    # Same order and signs, except where two components of b tie in magnitude.
    if np.abs(np.abs(b[:, None]) - np.abs(b[None, :]))[~np.eye(3, dtype=bool)].min() > 1e-6:
        assert np.allclose(s.b / k, h.b / k, atol=1e-10) and np.allclose(s.R, h.R, atol=1e-10)


def test_svd_stack():
    E, b, R = horn.random_essential(5, size=(4, 2))
    s = horn.svd_decompose(E)
    assert s.b.shape == (4, 2, 2, 3) and s.R.shape == (4, 2, 2, 3, 3)
    for i in range(4):
        for j in range(2):
            assert match(horn.Solutions(s.b[i, j], s.R[i, j]), b[i, j], R[i, j]) < 1e-10
