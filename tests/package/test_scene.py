"""horn.scene: the errors of an estimated pose against the true one, which every experiment of the book reports."""
import numpy as np
import pytest
from hypothesis import given, strategies as st

import horn
from conftest import baselines, rotations, scales

_angles = st.floats(0.0, np.pi, allow_nan=False)


@given(baselines, _angles, rotations)
def test_rotation_error_is_the_angle_of_the_rotation_between_the_two(axis, angle, R):
    """Accurate to rounding at every angle, 1e-12 as at pi."""
    got = horn.rotation_error(horn.rodrigues(axis, angle) @ R, R)
    assert abs(got - angle) < 1e-14 * (1 + 1 / max(np.pi - angle, 1e-2))
    assert horn.rotation_error(R, horn.rodrigues(axis, angle) @ R) == pytest.approx(got, abs=1e-15)


def test_rotation_error_is_accurate_for_small_angles_where_arccos_of_the_trace_is_not():
    R = horn.rodrigues([1.0, 2.0, 3.0], 0.4)
    for angle in (1e-6, 1e-9, 1e-12):
        near = horn.rodrigues([0.0, 0.0, 1.0], angle) @ R
        assert abs(horn.rotation_error(near, R) - angle) < 1e-15
        arccos = np.arccos(np.clip((np.trace(near @ R.T) - 1) / 2, -1, 1))
        assert abs(arccos - angle) > 1e-15 or angle > 1e-7     # what the textbook formula gives instead


def test_rotation_error_broadcasts_and_refuses_a_matrix_that_is_not_a_rotation():
    R = horn.random_rotation(0, size=(4, 2))
    assert horn.rotation_error(R, R[0, 0]).shape == (4, 2) and horn.rotation_error(R, R[0, 0])[0, 0] == 0
    with pytest.raises(ValueError, match="R is not orthonormal"):
        horn.rotation_error(2 * np.eye(3), np.eye(3))


@given(baselines, _angles, scales, scales)
def test_baseline_error_is_the_angle_between_the_directions_whatever_their_lengths(b, angle, k1, k2):
    u = b / np.linalg.norm(b)
    w = np.cross(u, [0.6, 0.0, 0.8] if abs(u[1]) > 0.5 else [0.0, 1.0, 0.0])
    w /= np.linalg.norm(w)
    turned = np.cos(angle) * u + np.sin(angle) * w
    assert abs(horn.baseline_error(k1 * turned, k2 * u) - angle) < 1e-15 * (1 + 10 * angle)


def test_baseline_error_counts_the_sign_and_refuses_a_zero_baseline():
    assert horn.baseline_error([1.0, 0, 0], [-1e-300, 0, 0]) == np.pi
    assert horn.baseline_error(np.eye(3), [1.0, 0, 0]).tolist() == [0.0, np.pi / 2, np.pi / 2]
    with pytest.raises(ValueError, match="b_true is zero"):
        horn.baseline_error([1.0, 0, 0], [0, 0, 0])


def test_tiny_angles_keep_their_relative_accuracy():
    """The lengths of q and of u x w are formed without underflow in their squares."""
    R = np.array([[1.0, -1e-170, 0], [1e-170, 1.0, 0], [0, 0, 1.0]])
    assert horn.rotation_error(R, np.eye(3)) == pytest.approx(1e-170, rel=1e-15, abs=0)
    assert horn.baseline_error([1.0, 1e-170, 0], [1.0, 0, 0]) == pytest.approx(1e-170, rel=1e-15, abs=0)
    assert horn.baseline_error([1.0, 1e-160, 0], [1.0, 0, 0]) == pytest.approx(1e-160, rel=1e-15, abs=0)


def test_stacks_that_do_not_broadcast_are_named():
    R = horn.random_rotation(0, size=(2, 3))
    with pytest.raises(ValueError, match=r"stack shapes of R \(2, 3\), R_true \(5,\) do not broadcast"):
        horn.rotation_error(R, horn.random_rotation(1, size=5))
    with pytest.raises(ValueError, match=r"stack shapes of b \(2,\), b_true \(3,\) do not broadcast"):
        horn.baseline_error(np.ones((2, 3)), np.ones((3, 3)))
