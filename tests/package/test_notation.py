"""horn.notation: the paper's conventions against OpenCV's, whose camera 1 is the paper's right camera."""
import numpy as np
import pytest
from hypothesis import given, strategies as st

import horn
from hypothesis.extra.numpy import arrays

# OpenCV's iterative SVD loses digits where entries of E differ by many orders of magnitude
# (seen: errors of 3e-7 with a baseline component near 1e-143, where horn stays within 1e-12
# of the truth, see test_solutions).  Agreement is therefore asked on ordinary inputs: entries
# zero or of magnitude at least 1e-3.
ordinary = st.one_of(st.just(0.0), st.floats(1e-3, 1.0), st.floats(-1.0, -1e-3))
baselines = arrays(np.float64, 3, elements=ordinary).filter(lambda b: np.linalg.norm(b) > 1e-3)
rotations = arrays(np.float64, 4, elements=ordinary).filter(
    lambda q: np.linalg.norm(q) > 0.1).map(horn.rotation_from_quaternion)

cv2 = pytest.importorskip("cv2")


@given(baselines, rotations)
def test_decompose_essential_mat_gives_the_same_two_rotations_and_t_parallel_to_b(b, R):
    E = horn.essential(b, R)
    R1, R2, t = cv2.decomposeEssentialMat(E)
    ours = horn.decompose(E)
    for Rcv in (R1, R2):
        assert min(np.abs(Rcv - Rh).max() for Rh in ours.R) < 1e-9
    assert np.abs(R1 - R2).max() > 1e-3
    t = t.ravel()
    assert np.isclose(np.linalg.norm(t), 1)
    assert np.linalg.norm(np.cross(t, b / np.linalg.norm(b))) < 1e-9


def test_opencv_essential_is_ours_under_the_mapping():
    E, b, R = horn.random_essential(0)
    R_cv, t_cv = horn.to_opencv(b, R)
    rng = np.random.default_rng(1)
    x1 = rng.standard_normal((5, 3))
    x2 = x1 @ R_cv.T + t_cv  # x2 = R x1 + t
    assert np.abs(np.einsum("ni,ij,nj->n", x2, E, x1)).max() < 1e-12
    # ... and swapping the cameras transposes E.
    b2, R2 = horn.swap_cameras(b, R)
    assert np.allclose(horn.essential(b2, R2), E.T)
    assert np.allclose(horn.from_opencv(*horn.to_opencv(b, R))[0], b)


@given(st.integers(0, 10_000))
def test_positive_solution_matches_recover_pose(seed):
    s = horn.synthetic_scene(seed, 25)
    points1, points2 = s.r[:, :2].copy(), s.l[:, :2].copy()  # camera 1 = right, camera 2 = left
    n, R_cv, t_cv, _ = cv2.recoverPose(s.E, points1, points2)
    assert n == 25
    b, R = horn.positive_solution(s.E, s.l, s.r)
    assert np.allclose(R_cv, R, atol=1e-9)
    assert np.allclose(t_cv.ravel(), b / np.linalg.norm(b), atol=1e-9)
