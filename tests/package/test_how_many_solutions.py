import numpy as np
import pytest
from hypothesis import given, strategies as st

import horn


@given(st.integers(0, 10_000))
def test_exact_scene_has_exactly_one_positive_solution_and_it_is_the_truth(seed):
    s = horn.synthetic_scene(seed, 15)
    counts = horn.count_positive(s.E, s.l, s.r)
    assert (counts == 15).sum() == 1
    b, R = horn.positive_solution(s.E, s.l, s.r)
    assert np.allclose(b, s.b, atol=1e-12) and np.allclose(R, s.R, atol=1e-12)
    # The sign and scale of E do not matter: -E and 3E give the same positive solution.
    b2, R2 = horn.positive_solution(-3 * s.E, s.l, s.r)
    assert np.allclose(b2, 3 * s.b, atol=1e-12) and np.allclose(R2, s.R, atol=1e-12)


def test_depths_are_the_scene_depths():
    s = horn.synthetic_scene(1, 30)
    d = horn.depths(s.l, s.r, s.b, s.R)
    Pr = (s.points - s.b) @ s.R  # right coordinates: R^T (P - b)
    assert np.allclose(d.alpha, s.points[:, 2]) and np.allclose(d.beta, Pr[:, 2])
    assert np.allclose(d.alpha[:, None] * s.l, s.b + d.beta[:, None] * s.r @ s.R.T)


def test_depths_are_least_squares_when_rays_miss():
    rng = np.random.default_rng(2)
    l, r = rng.standard_normal((2, 3))
    b, R = rng.standard_normal(3), horn.random_rotation(rng)
    d = horn.depths(l, r, b, R)
    A = np.column_stack([l, -(R @ r)])
    ls = np.linalg.lstsq(A, b, rcond=None)[0]
    assert np.allclose([d.alpha, d.beta], ls)


def test_depths_reject_parallel_rays():
    with pytest.raises(ValueError, match="parallel"):
        horn.depths([0, 0, 1], [0, 0, 2], [1, 0, 0], np.eye(3))


def test_stack_of_scenes():
    scenes = [horn.synthetic_scene(k, 10) for k in range(4)]
    E = np.stack([s.E for s in scenes])
    l = np.stack([s.l for s in scenes])
    r = np.stack([s.r for s in scenes])
    b, R = horn.positive_solution(E, l, r)
    for k, s in enumerate(scenes):
        assert np.allclose(b[k], s.b) and np.allclose(R[k], s.R)
    assert horn.is_positive(l, r, b, R).all()


def test_random_rays_are_often_not_positive_and_strict_says_so():
    rng = np.random.default_rng(3)
    E = horn.random_essential(rng).E
    found = 0
    for _ in range(20):
        l, r = rng.standard_normal((2, 8, 3))
        if horn.count_positive(E, l, r).max() < 8:
            found += 1
            with pytest.raises(ValueError, match="no solution puts all 8"):
                horn.positive_solution(E, l, r)
    assert found > 10


def test_non_strict_picks_the_most_points_in_front():
    s = horn.synthetic_scene(4, 40)
    l = s.l.copy()
    l[0] = -l[0]  # one outlier behind the left camera
    with pytest.raises(ValueError):
        horn.positive_solution(s.E, l, s.r)
    b, R = horn.positive_solution(s.E, l, s.r, strict=False)
    assert np.allclose(b, s.b) and np.allclose(R, s.R)


# Defects found by calling the API as practitioners do.

def _reversed_scene():
    """Eight ray pairs of an exact scene, three of them with the left ray reversed."""
    s = horn.synthetic_scene(5, 8)
    l = s.l.copy()
    l[[1, 4, 6]] *= -1
    return s, l


def test_broadcast_rays_count_every_pair_of_the_broadcast():
    s, l = _reversed_scene()
    one = np.broadcast_to(s.l[:1], s.r.shape)
    assert horn.count_positive(s.E, s.l[:1], s.r).max() < 8          # the premise: not all pairs in front
    for left, right in ((s.l[:1], s.r), (one, s.r), (l, s.r[:1]), (l, np.broadcast_to(s.r[:1], l.shape))):
        with pytest.raises(ValueError, match="no solution puts all 8 ray pairs in front"):
            horn.positive_solution(s.E, left, right)


def _scene_with_a_point_on_the_baseline():
    s = horn.synthetic_scene(6, 10, b=[0.0, 0.0, 1.0], R=np.eye(3))   # forward motion
    P = 3.0 * s.b                                                    # on the baseline, in front of both cameras
    Pr = s.R.T @ (P - s.b)
    l, r = s.l.copy(), s.r.copy()
    l[3], r[3] = P / P[2], Pr / Pr[2]
    return s, l, r


def test_a_pair_with_zero_parallax_counts_as_not_in_front():
    s, l, r = _scene_with_a_point_on_the_baseline()
    assert np.array_equal(horn.count_positive(s.E, l, r), [9, 0, 0, 0])
    assert not horn.is_positive(l, r, s.b, s.R)
    b, R = horn.positive_solution(s.E, l, r, strict=False)
    assert np.allclose(b, s.b) and np.allclose(R, s.R)
    with pytest.raises(ValueError, match="no solution puts all 10"):
        horn.positive_solution(s.E, l, r)
    with pytest.raises(ValueError, match=r"zero parallax\) \(first at stack index \(3,\)\)"):
        horn.depths(l, r, s.b, s.R)


def test_a_zero_ray_is_named_by_its_own_index():
    s = horn.synthetic_scene(7, 10)
    l = s.l.copy()
    l[6] = 0
    for call in (lambda: horn.count_positive(s.E, l, s.r), lambda: horn.positive_solution(s.E, l, s.r),
                 lambda: horn.is_positive(l, s.r, s.b, s.R), lambda: horn.depths(l, s.r, s.b, s.R)):
        with pytest.raises(ValueError, match=r"l is zero \(first at stack index \(6,\)\)"):
            call()


def test_single_rays_are_not_a_set_of_ray_pairs():
    with pytest.raises(ValueError, match=r"l must have shape \(\.\.\., n, 3\)"):
        horn.count_positive(horn.skew([1, 0, 0]), [0, 0, 1], [0, 0, 1])
    with pytest.raises(ValueError, match=r"n >= 1"):
        horn.positive_solution(horn.skew([1, 0, 0]), np.zeros((0, 3)), np.zeros((0, 3)))


def test_counting_needs_only_signs_so_scale_does_not_matter():
    s = horn.synthetic_scene(1, 10)
    for E, l, r in ((s.E * 1e-200, s.l * 1e200, s.r), (s.E * 1e200, s.l * 1e-200, s.r * 1e150)):
        assert np.array_equal(horn.count_positive(E, l, r), [10, 0, 0, 0])
    d = horn.depths(s.l * 1e-150, s.r * 1e150, s.b * 1e100, s.R)
    assert np.allclose(d.alpha, s.points[:, 2] * 1e250) and np.allclose(d.beta * 1e50, (s.R.T @ (s.points - s.b).T)[2])


def test_positive_solution_per_member():
    scenes = [horn.synthetic_scene(k, 10) for k in range(5)]
    E = np.stack([s.E for s in scenes])
    l = np.stack([s.l for s in scenes])
    r = np.stack([s.r for s in scenes])
    l[1, 2] *= -1                                   # member 1: one pair behind, so no strict solution
    E[3] = np.eye(3)                                # member 3: not essential
    got = horn.positive_solution(E, l, r, invalid="nan")
    assert got.valid.tolist() == [True, False, True, False, True]
    assert np.isnan(got.b[[1, 3]]).all() and np.isnan(got.R[[1, 3]]).all()
    keep = got.valid
    b, R = horn.positive_solution(E[keep], l[keep], r[keep])
    assert np.array_equal(got.b[keep], b) and np.array_equal(got.R[keep], R)
    with pytest.raises(ValueError, match=r"\(first at stack index \(1,\)\)"):
        horn.positive_solution(E[:3], l[:3], r[:3])


@pytest.mark.parametrize("parallax", [1e-160, 1e-170, 1e-250])
def test_a_pair_with_tiny_parallax_is_in_front_with_its_depths(parallax):
    """The squared length of l x r' would underflow below a parallax of 1e-162; the depths 1 / parallax are in range."""
    l, r, b = [0.0, 0.0, 1.0], [parallax, 0.0, 1.0], [-1.0, 0.0, 0.0]
    assert horn.in_front(l, r, b, np.eye(3)) and horn.is_positive([l], [r], b, np.eye(3))
    d = horn.depths(l, r, b, np.eye(3))
    assert d.alpha == pytest.approx(1 / parallax, rel=1e-15) and d.beta == pytest.approx(1 / parallax, rel=1e-15)


def test_in_front_names_the_arguments_whose_stacks_do_not_broadcast():
    s = horn.synthetic_scene(0, 5)
    with pytest.raises(ValueError, match=r"stack shapes of l \(5,\), r \(5,\), b \(2,\), R \(\) do not broadcast"):
        horn.in_front(s.l, s.r, np.stack([s.b] * 2), s.R)
