import numpy as np
import pytest
from hypothesis import example, given

import horn
from conftest import baselines, rotations


@given(baselines, baselines)
def test_skew_is_the_cross_product(b, v):
    assert np.allclose(horn.skew(b) @ v, np.cross(b, v), atol=1e-15)
    assert np.array_equal(horn.skew(b).T, -horn.skew(b))


@given(baselines)
@example(np.array([1.0, 5e-324, 5e-324]))          # subnormal components: halving them would round them away
def test_unskew_inverts_skew(b):
    assert np.array_equal(horn.unskew(horn.skew(b)), b)


def test_unskew_rejects_a_matrix_that_is_not_skew():
    with pytest.raises(ValueError, match="not skew-symmetric"):
        horn.unskew(np.eye(3))


@given(baselines, rotations)
def test_essential_is_B_times_R(b, R):
    assert np.allclose(horn.essential(b, R), horn.skew(b) @ R, atol=1e-15)


def test_essential_rejects_a_matrix_that_is_not_a_rotation():
    with pytest.raises(ValueError, match="not orthonormal"):
        horn.essential([1, 0, 0], 2 * np.eye(3))
    with pytest.raises(ValueError, match="reflection"):
        horn.essential([1, 0, 0], np.diag([1.0, 1.0, -1.0]))


def test_coplanarity_vanishes_on_a_scene_and_equals_lTEr():
    s = horn.synthetic_scene(3, 50)
    res = horn.coplanarity_residual(s.l, s.r, s.b, s.R)
    assert res.shape == (50,)
    assert np.abs(res).max() < 1e-12
    rng = np.random.default_rng(4)
    l, r = rng.standard_normal((2, 50, 3))
    res = horn.coplanarity_residual(l, r, s.b, s.R)
    assert np.abs(res).min() > 0
    assert np.allclose(res, np.einsum("ni,ij,nj->n", l, s.E, r))


def test_coplanarity_broadcasts_over_poses():
    E, b, R = horn.random_essential(5, size=4)
    l = np.random.default_rng(6).standard_normal((4, 7, 3))
    r = np.random.default_rng(7).standard_normal((4, 7, 3))
    res = horn.coplanarity_residual(l, r, b[:, None], R[:, None])
    assert res.shape == (4, 7)
    for k in range(4):
        assert np.array_equal(res[k], horn.coplanarity_residual(l[k], r[k], b[k], R[k]))


def test_unskew_measures_the_asymmetry_against_the_largest_entry_itself():
    """1.43e-8 of the largest entry is refused at tol=1e-8 and reported as such; 0.95e-8 is accepted."""
    B = horn.skew([1.0, 2.0, 2.1])
    B[0, 1] += 3e-8
    with pytest.raises(ValueError, match=r"\|B \+ B\^T\| is 1\.43e-08 of its largest entry"):
        horn.unskew(B, tol=1e-8)
    B = horn.skew([1.0, 2.0, 2.1])
    B[0, 1] += 2e-8
    assert np.allclose(horn.unskew(B, tol=1e-8), [1.0, 2.0, 2.1])
