"""horn.baseline_columns: the baseline from cross products of columns of E (eqs 14-18)."""
import numpy as np
import pytest
from hypothesis import given, strategies as st
from hypothesis.extra.numpy import arrays

import horn
from conftest import baselines, rotations, scales


@given(baselines, rotations, scales)
def test_baseline_from_columns_is_plus_or_minus_b_and_scales_with_E(b, R, k):
    got = horn.baseline_from_columns(k * horn.essential(b, R))
    err = min(np.linalg.norm(got - k * b), np.linalg.norm(got + k * b)) / (k * np.linalg.norm(b))
    assert err < 1e-12
    assert got[np.argmax(np.abs(got))] > 0


@given(baselines, rotations)
def test_both_methods_agree(b, R):
    E = horn.essential(b, R)
    rows, cols = horn.baseline_from_essential(E), horn.baseline_from_columns(E)
    # The same sign rule, except where two components tie in magnitude.
    assert min(np.linalg.norm(rows - cols), np.linalg.norm(rows + cols)) < 1e-12 * np.linalg.norm(b)


@pytest.mark.parametrize("axis", range(3))
def test_baseline_along_a_coordinate_axis(axis):
    b = np.zeros(3)
    b[axis] = -2.5
    got = horn.baseline_from_columns(horn.essential(b, horn.random_rotation(axis)))
    assert np.allclose(got, -b, atol=1e-15)


def test_columns_method_on_rank_one_matrix_says_so():
    with pytest.raises(ValueError, match="rank below 2"):
        horn.baseline_from_columns(np.diag([1.0, 0.0, 0.0]), check=False)


@given(baselines, rotations)
def test_column_crosses_are_eqs_15_and_16(b, R):
    C = horn.column_crosses(horn.essential(b, R))
    assert np.allclose(C, np.outer(R.T @ b, b), atol=1e-14)
    E = horn.essential(b, R)
    assert np.allclose(C[2], np.cross(E[:, 0], E[:, 1]))


def test_column_crosses_of_huge_entries_are_not_nan():
    assert np.array_equal(horn.column_crosses(np.full((3, 3), 1e200)), np.zeros((3, 3)))
    M = np.array([[1.0, 2, 3], [4, 5, 6], [7, 8, 10]])
    assert np.allclose(horn.column_crosses(1e100 * M), 1e200 * horn.column_crosses(M), rtol=1e-14, atol=0)
    with pytest.raises(ValueError, match="too large for float64"):
        horn.column_crosses(1e200 * M)


def test_column_crosses_do_not_underflow_where_entries_differ_in_size():
    assert np.array_equal(horn.column_crosses(np.diag([1e200, 1e-200, 1.0])), np.diag([1e-200, 1e200, 1.0]))
    assert np.array_equal(horn.cofactors(np.diag([1e200, 1e-200, 1.0])), np.diag([1e-200, 1e200, 1.0]))
    E = np.array([[1.0, 1e100, 1e100], [0, 1e-100, 0], [0, 0, 1e-100]])
    assert np.array_equal(horn.column_crosses(E)[0], [1e-200, -1.0, -1.0])


@given(arrays(np.float64, (3, 3), elements=st.floats(-1.0, 1.0, allow_nan=False)),
       arrays(np.int64, (3, 3), elements=st.integers(-200, 100)))
def test_column_crosses_are_as_accurate_as_arithmetic_with_an_unbounded_exponent_for_entries_of_any_size(M, k):
    from fractions import Fraction as F
    E = M * 10.0 ** k.astype(float)
    got = horn.column_crosses(E)
    e = [[F(float(x)) for x in row] for row in E]
    col = lambda j: [e[i][j] for i in range(3)]
    for i, (p, q) in enumerate(((1, 2), (2, 0), (0, 1))):
        u, w = col(p), col(q)
        for j, (a, b) in enumerate(((1, 2), (2, 0), (0, 1))):
            exact, size = u[a] * w[b] - u[b] * w[a], abs(u[a] * w[b]) + abs(u[b] * w[a])
            assert abs(F(float(got[i, j])) - exact) <= F(2) ** -52 * size + F(2) ** -1074
