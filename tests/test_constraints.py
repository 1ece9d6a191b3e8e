import numpy as np
from hypothesis import given

import horn
from conftest import baselines, rotations, scales


@given(baselines, rotations, scales)
def test_every_essential_matrix_has_small_residuals_at_any_scale(b, R, k):
    res = horn.essential_residual(k * horn.essential(b, R))
    assert res.det < 1e-13 and res.cubic < 1e-13
    assert horn.is_essential(k * horn.essential(b, R))


@given(baselines, rotations, scales)
def test_residuals_are_scale_free(b, R, k):
    M = horn.essential(b, R) + 0.1 * R
    a, c = horn.essential_residual(M), horn.essential_residual(k * M)
    assert np.isclose(a.det, c.det, rtol=1e-12) and np.isclose(a.cubic, c.cubic, rtol=1e-12)


def test_non_essential_matrices_are_rejected():
    for M in (np.eye(3), np.diag([1.0, 0.5, 0.0]), np.diag([1.0, 0.0, 0.0]), horn.random_rotation(1)):
        assert not horn.is_essential(M)
    # det E = 0 alone is not enough: singular values (1, 0.5, 0) fail the cubic constraint.
    res = horn.essential_residual(np.diag([1.0, 0.5, 0.0]))
    assert res.det == 0 and res.cubic > 0.1


def test_tolerance_is_respected():
    E = horn.essential([0.0, 0.0, 1.0], np.eye(3)) + np.diag([0, 0, 1e-6])
    res = horn.essential_residual(E)
    assert 1e-7 < max(res) < 1e-5
    assert not horn.is_essential(E) and horn.is_essential(E, tol=1e-5)


def test_residual_of_a_stack_is_per_member():
    E = np.stack([horn.random_essential(2).E, np.eye(3)])
    ok = horn.is_essential(E)
    assert ok.tolist() == [True, False]
