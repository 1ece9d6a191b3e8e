import numpy as np
import pytest
import sympy as sp
from hypothesis import given
from hypothesis.extra.numpy import arrays
from hypothesis import strategies as st

import horn
from conftest import baselines, rotations, scales

small_ints = arrays(np.int64, (3, 3), elements=st.integers(-9, 9))


@given(small_ints)
def test_cofactors_is_sympys_cofactor_matrix_and_its_transpose_the_adjugate(M):
    exact = sp.Matrix(M.tolist())
    C = horn.cofactors(M)
    assert sp.Matrix(C.astype(int).tolist()) == exact.cofactor_matrix()
    assert sp.Matrix(C.T.astype(int).tolist()) == exact.adjugate()
    assert np.array_equal(C, np.rint(C))


def test_cofactor_statement_symbolically():
    E = sp.Matrix(3, 3, sp.symbols("e0:9"))
    cols = [E[:, j] for j in range(3)]
    C = sp.Matrix.hstack(cols[1].cross(cols[2]), cols[2].cross(cols[0]), cols[0].cross(cols[1]))
    assert sp.expand(C - E.cofactor_matrix()) == sp.zeros(3)
    assert sp.expand(C.T - E.adjugate()) == sp.zeros(3)


@given(baselines, rotations)
def test_cofactors_of_essential_is_bbT_R(b, R):
    assert np.allclose(horn.cofactors(horn.essential(b, R)), np.outer(b, b) @ R, atol=1e-14)


@given(baselines, rotations)
def test_rotation_eq_24_gives_R_for_b_and_FR_for_minus_b(b, R):
    E = horn.essential(b, R)
    assert np.abs(horn.rotation_from_essential(E, b) - R).max() < 1e-12
    assert np.abs(horn.rotation_from_essential(E, -b) - horn.flip(b) @ R).max() < 1e-12


def test_rotation_rejects_a_baseline_that_is_not_of_E():
    E, b, R = horn.random_essential(3)
    with pytest.raises(ValueError, match="not a baseline of E"):
        horn.rotation_from_essential(E, b + [0.1, 0, 0])
    with pytest.raises(ValueError, match="zero"):
        horn.rotation_from_essential(E, [0, 0, 0])


def test_singular_matrix_cofactors_need_no_inverse():
    E = np.diag([1.0, 1.0, 0.0])
    assert np.array_equal(horn.cofactors(E), np.diag([0.0, 0.0, 1.0]))


@given(baselines, rotations, scales)
def test_the_readable_path_and_the_kernel_path_agree(b, R, k):
    """rotation_from_essential (eq 24 as matrices) against the rotations decompose returns."""
    E = k * horn.essential(b, R)
    sol = horn.decompose(E)
    for kb, kR in zip(sol.b, sol.R):
        assert np.abs(horn.rotation_from_essential(E, kb) - kR).max() < 1e-14


@pytest.mark.parametrize("length", [1e200, 1e-200, 1e155])
def test_a_baseline_far_too_long_or_short_is_refused_without_a_warning(length):
    import warnings
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(ValueError, match="b is not a baseline of E"):
            horn.rotation_from_essential(horn.skew([1, 0, 0]), [length, 0, 0])
        try:      # unchecked, eq 24 gives (e1 e1^T - L (e1 e1^T - I)) / L^2 for b = L e1, if float64 holds it
            R = horn.rotation_from_essential(horn.skew([1, 0, 0]), [length, 0, 0], check=False)
        except ValueError as err:
            assert length < 1 and "far too long or too short" in str(err)
            return
    assert length > 1 and np.allclose(R * length, np.diag([0.0, 1.0, 1.0]), rtol=0, atol=1e-15)
