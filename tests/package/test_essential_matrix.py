"""horn.essential_matrix: the constraints on an essential matrix and the check that decompose makes."""
import numpy as np
import pytest
from hypothesis import given, strategies as st
from hypothesis.extra.numpy import arrays

import horn
from conftest import baselines, rotations, scales


@given(baselines, rotations, scales)
def test_every_essential_matrix_has_small_residuals_at_any_scale(b, R, k):
    res = horn.essential_residual(k * horn.essential(b, R))
    assert res.det < 1e-13 and res.cubic < 1e-13 and res.rank_one < 1e-13
    assert horn.is_essential(k * horn.essential(b, R))


@given(baselines, rotations, scales)
def test_residuals_are_scale_free(b, R, k):
    M = horn.essential(b, R) + 0.1 * R
    a, c = horn.essential_residual(M), horn.essential_residual(k * M)
    assert all(np.isclose(x, y, rtol=1e-12) for x, y in zip(a, c))


def test_non_essential_matrices_are_rejected():
    for M in (np.eye(3), np.diag([1.0, 0.5, 0.0]), np.diag([1.0, 0.0, 0.0]), horn.random_rotation(1)):
        assert not horn.is_essential(M)
    # det E = 0 alone is not enough: singular values (1, 0.5, 0) fail the cubic constraint.
    res = horn.essential_residual(np.diag([1.0, 0.5, 0.0]))
    assert res.det == 0 and res.cubic > 0.1 and res.rank_one > 0.1


def test_tolerance_is_respected():
    E = horn.essential([0.0, 0.0, 1.0], np.eye(3)) + np.diag([0, 0, 1e-6])
    res = horn.essential_residual(E)
    assert 1e-7 < max(res) < 1e-5
    assert not horn.is_essential(E) and horn.is_essential(E, tol=1e-5)


def test_residual_of_a_stack_is_per_member():
    E = np.stack([horn.random_essential(2).E, np.eye(3)])
    ok = horn.is_essential(E)
    assert ok.tolist() == [True, False]


#: Rank-2 matrices U diag(1, t, 0) V^T, whose det is 0 and whose singular values differ unless t = 1.
rank_two = st.tuples(st.floats(0.0, 1.0), rotations, rotations)


@given(rank_two)
def test_the_rank_one_residual_is_at_least_the_cubic_one_when_det_is_zero(m):
    t, U, V = m
    E = U @ np.diag([1.0, t, 0.0]) @ V.T
    res = horn.essential_residual(E)
    cubic = (1 - t * t) / (1 + t * t)              # the cubic residual of diag(1, t, 0)
    assert res.cubic == pytest.approx(cubic, abs=1e-14)
    assert res.rank_one >= cubic - 1e-14
    assert res.rank_one <= 2.5 * cubic + 1e-14


def test_the_rank_one_residual_equals_the_cubic_one_on_aligned_matrices():
    for t in (0.0, 0.3, 0.9, 1 - 1e-9):
        res = horn.essential_residual(np.diag([1.0, t, 0.0]))
        assert res.rank_one == pytest.approx(res.cubic, rel=1e-6)


def test_the_check_resolves_first_order_defects_where_the_scalar_constraint_cannot():
    """The scalar (Tr EE^T)^2 - 2 Tr((EE^T)^2) is second order in the defect: its square root is rounding noise
    of about 1e-8 on exact matrices, while the rank-one residual stays at rounding level."""
    E = horn.random_essential(20, size=2000).E
    M = np.einsum("...ij,...kj->...ik", E, E)
    t1 = np.trace(M, axis1=-2, axis2=-1)
    scalar = np.sqrt(np.abs(t1 ** 2 - 2 * np.einsum("...ij,...ji->...", M, M))) / t1
    res = horn.essential_residual(E)
    assert scalar.max() > 1e-9 and res.rank_one.max() < 1e-14
    assert horn.is_essential(E).all()


@given(baselines, rotations, st.floats(1e-9, 1e-3))
def test_is_essential_is_what_decompose_accepts(b, R, eps):
    E = horn.essential(b, R) + eps * np.linalg.norm(b) * np.diag([1.0, -0.5, 0.25])
    for tol in (1e-8, 1e-6, 1e-4):
        try:
            horn.decompose(E, tol=tol)
            accepted = True
        except ValueError:
            accepted = False
        assert accepted == bool(horn.is_essential(E, tol=tol))


#: Matrices whose entries have magnitudes of their own, from 1e-200 to 1e100.
_spread_entries = st.tuples(arrays(np.float64, (3, 3), elements=st.floats(-1.0, 1.0, allow_nan=False)),
                           arrays(np.int64, (3, 3), elements=st.integers(-200, 100))).map(
    lambda mk: mk[0] * 10.0 ** mk[1].astype(float))


def _exact_det(E):
    from fractions import Fraction as F
    e = [[F(float(x)) for x in row] for row in E]
    terms = [e[0][0] * e[1][1] * e[2][2], -e[0][0] * e[1][2] * e[2][1], -e[0][1] * e[1][0] * e[2][2],
             e[0][1] * e[1][2] * e[2][0], e[0][2] * e[1][0] * e[2][1], -e[0][2] * e[1][1] * e[2][0]]
    return sum(terms), sum(abs(t) for t in terms)


def test_det_does_not_underflow_where_entries_differ_in_size():
    assert horn.det(np.diag([1e150, 1e-150, 1.0])) == 1.0
    assert horn.det(np.diag([1e-300, 1e300, 1.0])) == 1.0
    assert horn.det([[1.0, 1e100, 1e100], [0, 1e-100, 0], [0, 0, 1e-100]]) == 1e-200     # small entries in a big column


@given(_spread_entries)
def test_det_is_as_accurate_as_arithmetic_with_an_unbounded_exponent_for_entries_of_any_size(E):
    """A few units of rounding of the terms' sum of magnitudes, and the final rounding into float64's range."""
    from fractions import Fraction as F
    exact, size = _exact_det(E)
    try:
        got = horn.det(E)
    except ValueError as err:
        assert "too large for float64" in str(err) and abs(exact) > F(1.7e308)
        return
    assert abs(F(float(got)) - exact) <= F(2) ** -50 * size + F(2) ** -1074
