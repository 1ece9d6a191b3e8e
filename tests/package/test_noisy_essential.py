import numpy as np
import pytest
from hypothesis import given, strategies as st

import horn


@given(st.integers(0, 10_000), st.integers(8, 40))
def test_eight_point_is_exact_on_exact_rays(seed, n):
    s = horn.synthetic_scene(seed, n)
    E = horn.eight_point(s.l, s.r)
    target = s.E / np.linalg.norm(s.b)
    assert min(np.abs(E - target).max(), np.abs(E + target).max()) < 1e-8
    assert np.isclose(np.linalg.norm(E), np.sqrt(2))


def test_eight_point_on_noisy_rays_is_not_essential():
    rng = np.random.default_rng(0)
    s = horn.synthetic_scene(rng, 50)
    l = s.l + 1e-3 * rng.standard_normal(s.l.shape)
    E = horn.eight_point(l, s.r)
    assert not horn.is_essential(E)
    assert np.abs(horn.coplanarity_residual(l, s.r, s.b, s.R)).max() > 0


def test_eight_point_stack_is_a_loop():
    scenes = [horn.synthetic_scene(k, 9) for k in range(3)]
    l = np.stack([s.l for s in scenes])
    r = np.stack([s.r for s in scenes])
    E = horn.eight_point(l, r)
    for k in range(3):
        assert np.allclose(E[k], horn.eight_point(l[k], r[k]), atol=1e-12)


def test_eight_point_bad_input():
    s = horn.synthetic_scene(0, 10)
    with pytest.raises(ValueError, match="at least 8"):
        horn.eight_point(s.l[:7], s.r[:7])
    with pytest.raises(ValueError, match="both have shape"):
        horn.eight_point(s.l, s.r[:9])
    l = s.l.copy()
    l[3] = 0
    with pytest.raises(ValueError, match="zero ray"):
        horn.eight_point(l, s.r)
    l[3] = np.nan
    with pytest.raises(ValueError, match="NaN"):
        horn.eight_point(l, s.r)


from conftest import baselines, rotations, scales  # noqa: E402


@given(baselines, rotations, scales)
def test_nearest_essential_keeps_essential_matrices(b, R, k):
    E = k * horn.essential(b, R)
    assert np.allclose(horn.nearest_essential(E) / k, E / k, atol=1e-12)


@given(st.integers(0, 10_000), st.floats(1e-6, 1e-1))
def test_nearest_essential_is_essential_and_nearest(seed, noise):
    rng = np.random.default_rng(seed)
    M = horn.random_essential(rng).E + noise * rng.standard_normal((3, 3))
    N = horn.nearest_essential(M)
    assert horn.is_essential(N)
    others = horn.random_essential(rng, size=200).E
    others = others * (np.sum(others * M, axis=(1, 2)) / np.sum(others**2, axis=(1, 2)))[:, None, None]
    assert np.linalg.norm(M - N) <= np.linalg.norm(M - others, axis=(1, 2)).min() + 1e-12


@given(rotations, st.floats(0, 0.3), st.integers(0, 10_000))
def test_nearest_rotation(R, noise, seed):
    M = R + noise * np.random.default_rng(seed).standard_normal((3, 3))
    Q = horn.nearest_rotation(M)
    assert np.allclose(Q @ Q.T, np.eye(3), atol=1e-12) and np.isclose(np.linalg.det(Q), 1)
    assert np.linalg.norm(M - Q) <= np.linalg.norm(M - R) + 1e-12
    assert np.allclose(horn.nearest_rotation(R), R, atol=1e-12)


def test_nearest_functions_are_batched_and_check_input():
    M = np.random.default_rng(0).standard_normal((4, 2, 3, 3))
    N, Q = horn.nearest_essential(M), horn.nearest_rotation(M)
    for i in range(4):
        for j in range(2):
            assert np.allclose(N[i, j], horn.nearest_essential(M[i, j]))
            assert np.allclose(Q[i, j], horn.nearest_rotation(M[i, j]))
    for f in (horn.nearest_essential, horn.nearest_rotation):
        with pytest.raises(ValueError, match="zero matrix"):
            f(np.zeros((3, 3)))
        with pytest.raises(ValueError, match="NaN"):
            f(np.full((3, 3), np.nan))
        with pytest.raises(ValueError, match="shape"):
            f(np.eye(2))


@given(st.integers(0, 10_000))
def test_relative_pose_recovers_the_scene(seed):
    s = horn.synthetic_scene(seed, 20)
    b, R = horn.relative_pose(s.l, s.r)
    assert np.allclose(b, s.b / np.linalg.norm(s.b), atol=1e-8) and np.allclose(R, s.R, atol=1e-8)


def test_relative_pose_with_noise_and_in_a_stack():
    rng = np.random.default_rng(5)
    scenes = [horn.synthetic_scene(rng, 60) for _ in range(3)]
    l = np.stack([s.l + 1e-4 * np.c_[rng.standard_normal((60, 2)), np.zeros(60)] for s in scenes])
    r = np.stack([s.r for s in scenes])
    b, R = horn.relative_pose(l, r)
    for k, s in enumerate(scenes):
        angle = np.arccos(np.clip((np.trace(R[k] @ s.R.T) - 1) / 2, -1, 1))
        assert angle < 1e-2 and np.dot(b[k], s.b / np.linalg.norm(s.b)) > 0.99
