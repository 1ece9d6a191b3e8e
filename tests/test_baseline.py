import numpy as np
import pytest
from hypothesis import given, strategies as st

import horn
from conftest import baselines, rotations, scales


@given(baselines, rotations)
def test_outer_product_is_eq_12(b, R):
    assert np.allclose(horn.baseline_outer(horn.essential(b, R)), np.outer(b, b), atol=1e-14)


@given(baselines, rotations, scales, st.sampled_from(["rows", "columns"]))
def test_baseline_is_plus_or_minus_b_and_scales_with_E(b, R, k, method):
    got = horn.baseline(k * horn.essential(b, R), method=method)
    err = min(np.linalg.norm(got - k * b), np.linalg.norm(got + k * b)) / (k * np.linalg.norm(b))
    assert err < 1e-12


@given(baselines, rotations, st.sampled_from(["rows", "columns"]))
def test_sign_rule_component_of_largest_magnitude_is_positive(b, R, method):
    got = horn.baseline(horn.essential(b, R), method=method)
    assert got[np.argmax(np.abs(got))] > 0


@given(baselines, rotations)
def test_both_methods_agree(b, R):
    E = horn.essential(b, R)
    rows, cols = horn.baseline(E), horn.baseline(E, method="columns")
    # The same sign rule, except where two components tie in magnitude.
    assert min(np.linalg.norm(rows - cols), np.linalg.norm(rows + cols)) < 1e-12 * np.linalg.norm(b)


def test_baseline_of_minus_E_is_the_same_pair():
    E, b, R = horn.random_essential(8)
    assert np.array_equal(horn.baseline(-E), horn.baseline(E))


@pytest.mark.parametrize("axis", range(3))
@pytest.mark.parametrize("method", ["rows", "columns"])
def test_baseline_along_a_coordinate_axis(axis, method):
    b = np.zeros(3)
    b[axis] = -2.5
    got = horn.baseline(horn.essential(b, horn.random_rotation(axis)), method=method)
    assert np.allclose(got, -b, atol=1e-15)


def test_columns_method_on_rank_one_matrix_says_so():
    with pytest.raises(ValueError, match="rank below 2"):
        horn.baseline(np.diag([1.0, 0.0, 0.0]), method="columns", check=False)


def test_unknown_method():
    with pytest.raises(ValueError, match="method must be"):
        horn.baseline(horn.random_essential(0).E, method="svd")


@given(baselines, rotations)
def test_column_crosses_are_eqs_15_and_16(b, R):
    C = horn.column_crosses(horn.essential(b, R))
    assert np.allclose(C, np.outer(R.T @ b, b), atol=1e-14)
    E = horn.essential(b, R)
    assert np.allclose(C[2], np.cross(E[:, 0], E[:, 1]))
