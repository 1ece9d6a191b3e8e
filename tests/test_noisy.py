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
    assert np.abs(horn.coplanarity(l, s.r, s.b, s.R)).max() > 0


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
