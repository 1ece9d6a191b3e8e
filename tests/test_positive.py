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
