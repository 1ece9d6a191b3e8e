"""horn.degenerate_configurations: what the package detects when ray pairs do not fix the pose, and a plane's two
poses."""
import warnings

import numpy as np
import pytest
from hypothesis import given, strategies as st

import horn


def _planar(seed, n=20):
    """A general scene, and the points and right rays of a scene with its pose whose points lie on z = 4."""
    s = horn.synthetic_scene(seed, n)
    p = horn.synthetic_scene(seed, n, b=s.b, R=s.R, plane=[0.0, 0.0, 1.0, 4.0])
    return s, p.points, p.r


@given(st.integers(0, 10_000))
def test_the_rank_is_eight_in_general_position_and_six_for_a_plane(seed):
    s, P, r = _planar(seed)
    assert int(horn.eight_point_rank(s.l, s.r)[0]) == 8
    assert int(horn.eight_point_rank(P, r)[0]) == 6


def test_a_planar_null_space_is_the_skew_matrices_times_the_homography():
    """For points on a plane, l ~ H r, so l^T [e]x H r = 0 for every e: three dimensions."""
    s, P, r = _planar(3)
    n, d = np.array([0.0, 0.0, 1.0]), 4.0             # the plane n . P = d in left coordinates
    H = s.R + np.outer(s.b, n @ s.R) / (d - n @ s.b)   # P = H (P - b) rotated back: l ~ H r
    assert np.allclose(np.cross(P, r @ H.T), 0, atol=1e-9)
    A = horn.eight_point_system(P, r)
    for e in np.eye(3):
        assert np.abs(A @ (horn.skew(e) @ H).ravel()).max() < 1e-12


def test_eight_point_refuses_a_plane_and_names_the_member():
    s, P, r = _planar(4)
    with pytest.raises(ValueError, match=r"rank 6 < 8 \(first at stack index \(1,\)\)"):
        horn.eight_point(np.stack([s.l, P]), np.stack([s.r, r]))


def test_eight_point_refuses_a_pure_rotation_seen_exactly():
    s = horn.synthetic_scene(5, 20)
    with pytest.raises(ValueError, match="rank 6 < 8"):
        horn.eight_point(s.l, s.l @ s.R)


def test_a_pure_rotation_makes_E_zero_which_every_decomposition_refuses_without_a_warning():
    E = horn.essential(np.zeros(3), horn.random_rotation(0))
    assert (E == 0).all()
    for f in (horn.decompose, horn.four_solutions, horn.baseline_from_essential, horn.baseline_outer, horn.svd_decompose):
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            with pytest.raises(ValueError, match="zero matrix"):
                f(E)


def test_a_critical_surface_gives_two_poses_for_the_same_rays():
    s = horn.synthetic_scene(6, 30)
    b2, R2 = s.b + [0.2, -0.1, 0.1], horn.rodrigues([1, 2, 3], 0.1) @ s.R
    P = horn.critical_surface_points(s.b, s.R, b2, R2, s.l)
    l, r = P, (P - s.b) @ s.R
    for b, R in ((s.b, s.R), (b2, R2)):
        scale = np.linalg.norm(l, axis=1) * np.linalg.norm(r, axis=1) * np.linalg.norm(b)
        assert np.abs(horn.coplanarity_residual(l, r, b, R) / scale).max() < 1e-12
    rank, S = horn.eight_point_rank(l, r)
    assert int(rank) == 7
    A = horn.eight_point_system(l, r)
    for E in (s.E, horn.essential(b2, R2)):
        assert np.abs(A @ (E / np.linalg.norm(E)).ravel()).max() < 1e-12
    with pytest.raises(ValueError, match="rank 7 < 8"):
        horn.eight_point(l, r)


def test_critical_surface_points_contain_both_camera_centres_in_the_quadric():
    s = horn.synthetic_scene(7, 5)
    b2, R2 = [0.5, 0.5, 0.0], np.eye(3)
    M = horn.essential(b2, R2) @ s.R.T
    for P in (np.zeros(3), s.b):                       # P^T M (P - b1) = 0 at both centres
        assert abs(P @ M @ (P - s.b)) < 1e-15


def test_a_direction_tangent_at_the_centre_is_refused():
    b1, R1, b2, R2 = np.array([1.0, 0, 0]), np.eye(3), np.array([0.0, 1.0, 0]), np.eye(3)
    M = horn.essential(b2, R2) @ R1.T                  # [b2]x: d^T M d = 0 for every d
    with pytest.raises(ValueError, match="only at the camera centre"):
        horn.critical_surface_points(b1, R1, b2, R2, [[0.1, 0.2, 1.0]])
    assert np.allclose(np.einsum("i,ij,j", [0.1, 0.2, 1.0], M, [0.1, 0.2, 1.0]), 0)


def test_parallax_is_zero_for_a_rotation_and_on_the_baseline_and_grows_with_the_baseline():
    s = horn.synthetic_scene(8, 50)
    assert np.abs(horn.parallax(s.l, s.l @ s.R, s.R)).max() < 1e-12       # pure rotation
    assert horn.parallax(s.b, -s.R.T @ s.b, s.R) < 1e-12                   # a pair along the baseline
    small = horn.synthetic_scene(8, 50, b=1e-3 * s.b / np.linalg.norm(s.b))
    big = horn.synthetic_scene(8, 50, b=s.b / np.linalg.norm(s.b))
    p_small, p_big = horn.parallax(small.l, small.r, small.R), horn.parallax(big.l, big.r, big.R)
    assert ((0 <= p_small) & (p_small <= 1)).all() and np.median(p_big) > 100 * np.median(p_small)


def test_a_point_on_the_baseline_has_no_depth_and_depths_names_it():
    b, R = np.array([1.0, 0.0, 0.0]), horn.rodrigues([1, 0, 0], 0.3)   # R keeps the baseline's direction
    s = horn.synthetic_scene(9, 6, b=b, R=R)
    l, r = s.l.copy(), s.r.copy()
    l[4], r[4] = [2.0, 0.0, 0.0], [-3.0, 0.0, 0.0]          # exactly along the baseline, behind the right camera
    assert horn.parallax(l[4], r[4], R) == 0
    with pytest.raises(ValueError, match=r"\(4,\)"):
        horn.depths(l, r, b, R)


def test_bad_arguments_are_value_errors():
    s = horn.synthetic_scene(10, 10)
    with pytest.raises(ValueError, match="rtol"):
        horn.eight_point_rank(s.l, s.r, rtol=-1)
    with pytest.raises(ValueError, match="shape"):
        horn.eight_point_system(s.l, s.r[:5])
    with pytest.raises(ValueError, match="R1"):
        horn.critical_surface_points(s.b, 2 * s.R, s.b, s.R, s.l)


@pytest.mark.parametrize("length", [1.0, 1e12, 1e-11, 1e-300, 1e300])
def test_critical_surface_points_do_not_depend_on_the_lengths_of_the_directions_or_of_b2(length):
    b1, R1, b2, R2 = np.array([1.0, 0, 0]), np.eye(3), np.array([1.0, 0.1, 0]), horn.rodrigues([0, 1, 0], 0.1)
    d = np.array([[0.1, 0.2, 1.0], [-0.3, 0.1, 1.0]])
    P = horn.critical_surface_points(b1, R1, b2, R2, d)
    assert np.allclose(horn.critical_surface_points(b1, R1, b2, R2, length * d), P, rtol=1e-14, atol=0)
    assert np.allclose(horn.critical_surface_points(b1, R1, length * b2, R2, d), P, rtol=1e-14, atol=0)


@pytest.mark.parametrize("length", [4e8, 1e-8, 1e150])
def test_critical_surface_points_scale_with_the_first_baseline(length):
    b1, R1, b2, R2 = np.array([1.0, 0, 0]), np.eye(3), np.array([1.0, 0.1, 0]), horn.rodrigues([0, 1, 0], 0.1)
    d = np.array([[0.1, 0.2, 1.0]])
    P = horn.critical_surface_points(b1, R1, b2, R2, d)
    assert np.allclose(horn.critical_surface_points(length * b1, R1, b2, R2, d), length * P, rtol=1e-14, atol=0)


def test_a_direction_that_touches_the_surface_at_the_centre_and_a_zero_b1_are_refused():
    b1, R1, b2, R2 = np.array([1.0, 0, 0]), np.eye(3), np.array([1.0, 0.1, 0]), horn.rodrigues([0, 1, 0], 0.1)
    M = horn.essential(b2 / np.linalg.norm(b2), R2) @ R1.T
    touching = np.cross(M @ b1, [0.3, 0.2, 1.0])              # d^T M b1 = 0
    with pytest.raises(ValueError, match="only at the camera centre"):
        horn.critical_surface_points(b1, R1, b2, R2, touching[None])
    with pytest.raises(ValueError, match="b1 is zero"):
        horn.critical_surface_points(np.zeros(3), R1, b2, R2, [[0.1, 0.2, 1.0]])


@given(st.integers(0, 10_000))
def test_rotation_only_agrees_with_scipys_align_vectors_and_recovers_an_exact_rotation(seed):
    from scipy.spatial.transform import Rotation
    rng = np.random.default_rng(seed)
    R = horn.random_rotation(rng)
    r = rng.normal(size=(12, 3))
    fit = horn.rotation_only(r @ R.T * rng.uniform(0.5, 2.0, (12, 1)), r)       # l = R r, any lengths
    assert np.allclose(fit.R, R, atol=1e-10) and fit.parallax.max() < 1e-10
    l = r @ R.T + rng.normal(0, 1e-3, (12, 3))
    unit = lambda x: x / np.linalg.norm(x, axis=-1, keepdims=True)
    theirs = Rotation.align_vectors(unit(l), unit(r))[0].as_matrix()
    assert np.allclose(horn.rotation_only(l, r).R, theirs, atol=1e-9)


def test_rotation_only_shows_an_unobservable_baseline_as_parallax_of_the_noise():
    """With a baseline of length 1e-6 and 1 px of noise at f = 1000 the rotation fits to the noise; of length 1 it
    does not."""
    K = np.array([[1000.0, 0.0, 320.0], [0.0, 1000.0, 240.0], [0.0, 0.0, 1.0]])
    rng = np.random.default_rng(3)
    medians = {}
    for length in (1e-6, 1.0):
        s = horn.synthetic_scene(rng, 50, b=[length, 0.0, 0.0])
        l, r = (horn.rays_from_pixels(horn.pixels_from_rays(x, K) + rng.normal(0, 1.0, (50, 2)), K) for x in (s.l, s.r))
        fit = horn.rotation_only(l, r)
        medians[length] = np.median(fit.parallax) * 1000.0          # in pixels
        if length < 1e-3:
            assert np.degrees(horn.rotation_error(fit.R, s.R)) < 0.05
    assert 0.5 < medians[1e-6] < 3 and medians[1.0] > 30


def test_rotation_only_refuses_rays_that_do_not_fix_the_rotation():
    l = r = np.tile([[0.0, 0.0, 1.0]], (5, 1))
    with pytest.raises(ValueError, match="do not fix the rotation"):
        horn.rotation_only(l, r)
    with pytest.raises(ValueError, match="at least 2 ray pairs"):
        horn.rotation_only(l[:1], r[:1])


@given(st.integers(0, 10_000))
def test_poses_from_homography_are_the_four_of_opencvs_decomposeHomographyMat(seed):
    cv2 = pytest.importorskip("cv2")
    rng = np.random.default_rng(seed)
    R, n, t = horn.random_rotation(rng), rng.normal(size=3), rng.normal(size=3) * 0.5
    n /= np.linalg.norm(n)
    H = R + np.outer(t, n)
    if np.linalg.det(H) < 0.05:                                 # both centres on the plane's visible side
        return
    ours = horn.poses_from_homography(rng.uniform(0.1, 10.0) * H)   # any positive or negative scale
    ours_neg = horn.poses_from_homography(-H)
    _, Rs, ts, ns = cv2.decomposeHomographyMat(H, np.eye(3))
    assert len(Rs) == 4
    for k in range(4):
        for got in (ours, ours_neg):
            gap = min(np.abs(got.R[k] - Rc).max() + np.abs(got.t[k] - tc.ravel()).max() + np.abs(got.n[k] - nc.ravel()).max()
                      for Rc, tc, nc in zip(Rs, ts, ns))
            assert gap < 1e-7
    assert any(np.allclose(Rk, R) and np.allclose(tk, t) and np.allclose(nk, n) for Rk, tk, nk in zip(*ours))
    assert (ours.n[:2, 2] >= 0).all() and ours.n[0, 0] >= ours.n[1, 0]


def test_poses_from_homography_of_a_planar_scene_has_the_true_pose_among_the_most_in_front():
    s, P, r = _planar(6)
    n, d = np.array([0.0, 0.0, 1.0]), 4.0                    # the plane z = 4 in left coordinates
    n_r, d_r = s.R.T @ n, d - n @ s.b                         # in right coordinates
    H = s.R + np.outer(s.b, n_r) / d_r
    poses = horn.poses_from_homography(H)
    front = horn.in_front(P, r, poses.t[:, None, :], poses.R[:, None])
    best = np.flatnonzero(front.sum(axis=-1) == front.sum(axis=-1).max())
    assert any(np.allclose(poses.R[k], s.R) and np.allclose(poses.t[k], s.b / d_r) for k in best)


def test_poses_from_homography_refuses_a_rotation_and_a_singular_matrix():
    with pytest.raises(ValueError, match="rotation up to scale.*rotation_only"):
        horn.poses_from_homography(3.0 * horn.random_rotation(0))
    with pytest.raises(ValueError, match="singular or nearly so"):
        horn.poses_from_homography(np.diag([1.0, 1.0, 0.0]))
    with pytest.raises(ValueError, match="H is zero"):
        horn.poses_from_homography(np.zeros((3, 3)))


@given(st.integers(0, 10_000))
def test_homography_from_rays_is_opencvs_homography_on_the_rays_of_a_plane(seed):
    cv2 = pytest.importorskip("cv2")
    rng = np.random.default_rng(seed)
    s = horn.synthetic_scene(rng, 12, plane=np.append(rng.uniform(-0.5, 0.5, 2), [1.0, 5.0]))   # points on a plane
    H = horn.homography_from_rays(s.l, s.r)
    ref = cv2.findHomography(s.r[:, :2], s.l[:, :2], 0)[0]    # l ~ H r, in rays with unit z
    assert np.allclose(H / H[2, 2], ref / ref[2, 2], atol=1e-6)
    assert abs(np.linalg.norm(H) - 1) < 1e-12 and np.linalg.det(H) > 0


def test_homography_from_rays_minimises_the_cross_products_of_noisy_rays():
    rng = np.random.default_rng(4)
    l, r = rng.normal(size=(30, 3)), rng.normal(size=(30, 3))
    H = horn.homography_from_rays(l, r)
    lu, ru = (x / np.linalg.norm(x, axis=-1, keepdims=True) for x in (l, r))
    cost = lambda G: np.sum(np.cross(lu, ru @ G.T) ** 2) / np.sum(G * G)
    trials = H + 0.05 * rng.normal(size=(2000, 3, 3))
    assert all(cost(H) <= cost(G) * (1 + 1e-12) for G in trials)


def test_homography_from_rays_refuses_too_few_or_undetermining_pairs():
    x = np.array([[0.0, 0.0, 1.0], [1.0, 0.0, 1.0], [0.0, 1.0, 1.0]])
    with pytest.raises(ValueError, match="at least 4 ray pairs"):
        horn.homography_from_rays(x, x)
    same = np.array([[0.0, 0.0, 1.0]] * 6)
    with pytest.raises(ValueError, match="do not fix a homography"):
        horn.homography_from_rays(same, same)


def test_synthetic_scene_puts_its_points_on_a_plane_and_near_it_with_a_relief():
    plane = np.array([0.3, -0.2, 1.0, 5.0])
    s = horn.synthetic_scene(1, 50, plane=plane)
    assert np.abs(s.points @ plane[:3] - 5.0).max() < 1e-12 and (s.points[:, 2] > 0).all()
    assert int(horn.eight_point_rank(s.l, s.r)[0]) == 6
    deep = horn.synthetic_scene(1, 50, plane=plane, relief=0.2)
    off = deep.points @ plane[:3] / 5.0 - 1.0
    assert np.abs(off).max() <= 0.2 and np.abs(off).max() > 0.1
    assert np.abs(horn.coplanarity_residual(deep.l, deep.r, deep.b, deep.R)).max() < 1e-12
    for bad in ([0.0, 0.0, 0.0, 5.0], [1.0, 0.0, 0.0, 0.0]):
        with pytest.raises(ValueError, match="plane must be"):
            horn.synthetic_scene(1, 5, plane=bad)
    with pytest.raises(ValueError, match="a relief needs a plane"):
        horn.synthetic_scene(1, 5, relief=0.1)
    with pytest.raises(ValueError, match="both must see the plane from the same side"):
        horn.synthetic_scene(1, 5, b=[1.0, 0.0, 0.0], plane=[1.0, 0.0, 0.05, 0.5])    # between the centres
    with pytest.raises(ValueError, match="on the plane; choose"):
        horn.synthetic_scene(1, 5, plane=[0.0, 0.0, 1.0, -5.0])                         # behind the cameras


def _plane_pose(rng):
    """A random pose and plane n . x = 1 (right coordinates) whose homography has det H > 0.05."""
    while True:
        R, b, n = horn.random_rotation(rng), rng.normal(size=3), rng.normal(size=3) * 0.5
        if 1 + n @ R.T @ b > 0.05:
            return R, b, n


@given(st.integers(0, 10_000))
def test_second_planar_pose_is_the_other_pose_of_poses_from_homography(seed):
    """Of the four candidates, one pair has the given rotation and one the second pose's, with t n^T = b2 n2^T."""
    R, b, n = _plane_pose(np.random.default_rng(seed))
    R2, b2, n2 = horn.second_planar_pose(R, b, n)
    H = R + np.outer(b, n)
    assert np.allclose(R2 + np.outer(b2, n2), H, atol=1e-12 * np.abs(H).max())
    assert np.allclose(R2 @ R2.T, np.eye(3), atol=1e-9) and np.linalg.det(R2) > 0
    poses = horn.poses_from_homography(H)
    scale = np.linalg.svd(H, compute_uv=False)[1]                  # poses_from_homography's H is H / scale
    products = poses.t[:, :, None] * poses.n[:, None, :]
    for Rk, bk, nk in ((R, b, n), (R2, b2, n2)):
        assert any(np.allclose(poses.R[k], Rk, atol=1e-7)
                   and np.allclose(products[k] * scale, np.outer(bk, nk), atol=1e-7) for k in range(4))


@given(st.integers(0, 10_000))
def test_second_planar_pose_is_an_involution_and_depends_on_b_and_n_through_b_n_transposed(seed):
    rng = np.random.default_rng(seed)
    R, b, n = _plane_pose(rng)
    R2, b2, n2 = horn.second_planar_pose(R, b, n)
    R3, b3, n3 = horn.second_planar_pose(R2, b2, n2)
    assert np.allclose(R3, R, atol=1e-9) and np.allclose(b3, b, atol=1e-9 * np.abs(b).max())
    assert np.allclose(n3, n, atol=1e-9 * np.abs(n).max())
    c = 2.0 ** rng.integers(-300, 300) * rng.uniform(0.5, 1.0)     # (b / c, c n) has the same H, and n2 = w
    R4, b4, n4 = horn.second_planar_pose(R, b / c, c * n)           # turns into w / c
    assert np.allclose(R4, R2, atol=1e-12) and np.allclose(b4 / c, b2, rtol=0, atol=1e-12 * np.abs(b2).max())
    assert np.allclose(n4 * c, n2, rtol=0, atol=1e-12 * np.abs(n2).max())


def test_second_planar_pose_is_the_first_only_for_a_baseline_along_the_normal():
    R, n = horn.rodrigues([1.0, 2.0, 3.0], 0.4), np.array([0.1, -0.2, 0.3])
    R2, b2, n2 = horn.second_planar_pose(R, 0.7 * R @ n, n)       # b along R n
    assert np.allclose(R2, R, atol=1e-12) and np.allclose(np.outer(b2, n2), 0.7 * np.outer(R @ n, n), atol=1e-12)
    R2, _, _ = horn.second_planar_pose(R, R @ n + [0.1, 0.0, 0.0], n)
    assert horn.rotation_error(R2, R) > 1e-3


def test_second_planar_pose_of_a_stack_is_that_of_each_member_and_broadcasts():
    rng = np.random.default_rng(7)
    R, b, n = (np.stack(x) for x in zip(*(_plane_pose(rng) for _ in range(6))))
    stacked = horn.second_planar_pose(R.reshape(2, 3, 3, 3), b.reshape(2, 3, 3), n.reshape(2, 3, 3))
    for k in range(6):
        alone = horn.second_planar_pose(R[k], b[k], n[k])
        for got, one in zip(stacked, alone):
            assert np.array_equal(got.reshape((6,) + one.shape)[k], one)
    shared = horn.second_planar_pose(R[0], b, n[0] * 0.1)           # one rotation and normal, six baselines
    assert shared[0].shape == (6, 3, 3) and shared[1].shape == shared[2].shape == (6, 3)
    assert np.array_equal(shared[0][4], horn.second_planar_pose(R[0], b[4], n[0] * 0.1)[0])


def test_second_planar_pose_refuses_bad_input_and_names_the_member():
    R, b, n = horn.rodrigues([0, 1, 0], 0.25), np.array([0.5, 0.0, 0.1]), np.array([0.0, 0.1, 0.25])
    with pytest.raises(ValueError, match="R is not orthonormal"):
        horn.second_planar_pose(2 * R, b, n)
    with pytest.raises(ValueError, match="R has determinant -1"):
        horn.second_planar_pose(-R, b, n)
    with pytest.raises(ValueError, match="b contains NaN"):
        horn.second_planar_pose(R, [np.nan, 0, 0], n)
    with pytest.raises(ValueError, match=r"n must have shape \(\.\.\., 3\)"):
        horn.second_planar_pose(R, b, n[:2])
    with pytest.raises(ValueError, match="do not broadcast"):
        horn.second_planar_pose(R, np.stack([b, b]), np.stack([n, n, n]))
    with pytest.raises(ValueError, match=r"w = .* is zero \(first at stack index \(1,\)\)"):
        horn.second_planar_pose(R, np.stack([b, np.zeros(3)]), n)              # no baseline
    with pytest.raises(ValueError, match=r"b n\^T is too large \(first at stack index \(1,\)\)"):
        horn.second_planar_pose(R, np.stack([b, 1e200 * b]), 1e-99 * n)    # the plane 1e-99 from the right centre
    u = R.T @ b
    through = -u / (u @ u)                                                      # n . (-u) = 1: the left centre
    with pytest.raises(ValueError, match=r"det H = 1 \+ n \. R\^T b is zero \(first at stack index \(0,\)\)"):
        horn.second_planar_pose(R, b, np.stack([through, n]))
    with pytest.raises(ValueError, match=r"n is zero \(first at stack index \(1,\)\): n \. x = 1 is no plane"):
        horn.second_planar_pose(R, b, np.stack([n, np.zeros(3)]))
    mirror = -2 * n / (n @ n)                                       # u = -2 n / |n|^2: the centres mirror each other
    with pytest.raises(ValueError, match=r"w = .* is zero \(first at stack index \(1,\)\).*mirror"):
        horn.second_planar_pose(R, np.stack([b, R @ mirror]), n)
