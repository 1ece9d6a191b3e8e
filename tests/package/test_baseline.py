"""horn.baseline: b b^T from E (eq 12) and b from its largest row (eq 13)."""
import numpy as np
import pytest
from hypothesis import given

import horn
from horn import _kernel
from conftest import baselines, rotations, scales


@given(baselines, rotations)
def test_outer_product_is_eq_12(b, R):
    assert np.allclose(horn.baseline_outer(horn.essential(b, R)), np.outer(b, b), atol=1e-14)


@given(baselines, rotations, scales)
def test_baseline_is_plus_or_minus_b_and_scales_with_E(b, R, k):
    got = horn.baseline_from_essential(k * horn.essential(b, R))
    err = min(np.linalg.norm(got - k * b), np.linalg.norm(got + k * b)) / (k * np.linalg.norm(b))
    assert err < 1e-12


@given(baselines, rotations)
def test_sign_rule_component_of_largest_magnitude_is_positive(b, R):
    got = horn.baseline_from_essential(horn.essential(b, R))
    assert got[np.argmax(np.abs(got))] > 0


def test_baseline_of_minus_E_is_the_same_pair():
    E, b, R = horn.random_essential(8)
    assert np.array_equal(horn.baseline_from_essential(-E), horn.baseline_from_essential(E))


@pytest.mark.parametrize("axis", range(3))
def test_baseline_along_a_coordinate_axis(axis):
    b = np.zeros(3)
    b[axis] = -2.5
    got = horn.baseline_from_essential(horn.essential(b, horn.random_rotation(axis)))
    assert np.allclose(got, -b, atol=1e-15)


@given(baselines, rotations, scales)
def test_the_readable_path_and_the_kernel_path_agree(b, R, k):
    """baseline_outer (eq 12 as matrices) against the kernel's b, which decompose returns."""
    E = k * horn.essential(b, R)
    kernel_b = horn.decompose(E).b[0]
    assert np.array_equal(kernel_b, horn.baseline_from_essential(E))
    outer = horn.baseline_outer(E)
    assert np.abs(np.outer(kernel_b, kernel_b) - outer).max() <= 1e-14 * np.abs(outer).max()


def test_outer_product_too_large_for_float64_raises_and_names_the_member():
    E = horn.random_essential(1, size=3).E
    E[1] *= 1e200
    with pytest.raises(ValueError, match=r"b b\^T is too large for float64 \(first at stack index \(1,\)\)"):
        horn.baseline_outer(E)


def test_baseline_of_the_largest_matrices_raises_instead_of_inf():
    E = horn.essential([1.0, 0, 0], horn.rodrigues([1, 0, 0], np.pi / 4))   # entries 0.707 |b|
    E = E * (1.7 / np.abs(E).max()) * 1e308
    with pytest.raises(ValueError, match="too large for float64"):
        horn.baseline_from_essential(E)
    assert np.isfinite(horn.baseline_from_essential(horn.essential([1.0, 0, 0], np.eye(3)) * 1.7e308)).all()


def test_the_kernel_needs_only_the_gram_entries():
    E, b, R = horn.random_essential(4)
    x = (E / 4).ravel().tolist()
    assert np.allclose(_kernel.baseline(_kernel.gram(x), _kernel.SCALAR), 0.25 * horn.baseline_from_essential(E))
