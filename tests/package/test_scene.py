"""horn.scene: the errors of an estimated pose against the true one, which every experiment of the book reports, and
the planar scenes of the experiments."""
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


@given(st.integers(0, 10_000), st.floats(-0.8, 0.8), st.floats(-0.8, 0.8), st.floats(2.0, 20.0))
def test_a_planar_scene_lies_on_its_plane_in_front_of_both_cameras(seed, a, c, d):
    """Every point on n . P = d, in front of the left camera and 0.1 or more in front of the right one, its rays
    along it with unit z, and the pose that of the rays: the eight-point system has the rank of a plane."""
    plane = np.array([a, c, 1.0, d])
    s = horn.synthetic_scene(seed, 12, plane=plane)
    assert s.points.shape == (12, 3) and np.abs(s.points @ plane[:3] / d - 1).max() < 1e-12
    assert (s.points[:, 2] > 0).all() and ((s.points - s.b) @ s.R)[:, 2].min() >= 0.1 - 1e-12
    assert np.allclose(s.l[:, 2], 1) and np.allclose(s.r[:, 2], 1) and np.allclose(s.l * s.points[:, 2:], s.points)
    assert np.allclose(s.E, horn.essential(s.b, s.R))
    assert np.abs(horn.coplanarity_residual(s.l, s.r, s.b, s.R)).max() < 1e-12
    assert int(horn.eight_point_rank(s.l, s.r)[0]) == 6


def test_a_plane_moves_the_points_of_the_same_draw_along_their_left_rays():
    """The plane takes the place of the depths: a seed gives the same left rays with a plane as without one, where
    the right camera sees every point either way."""
    free = horn.synthetic_scene(3, 10, b=[1.0, 0.0, 0.0], R=np.eye(3), depth=(2.0, 3.0))
    flat = horn.synthetic_scene(3, 10, b=[1.0, 0.0, 0.0], R=np.eye(3), depth=(2.0, 3.0), plane=[0.0, 0.0, 1.0, 5.0])
    assert np.allclose(flat.l, free.l, rtol=1e-15) and np.allclose(flat.points[:, 2], 5.0)
