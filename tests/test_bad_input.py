"""Every public function says what is wrong with bad input, and accepts lists and integers."""
import numpy as np
import pytest

import horn

E_FUNCS = [horn.decompose, horn.solutions, horn.baseline, horn.baseline_outer,
           horn.svd_decompose, horn.essential_residual, horn.is_essential]


@pytest.mark.parametrize("f", E_FUNCS)
@pytest.mark.parametrize("shape", [(3,), (3, 4), (4, 3), (2, 2), (9,), (2, 3, 2)])
def test_wrong_shape(f, shape):
    with pytest.raises(ValueError, match=r"shape \(\.\.\., 3, 3\)"):
        f(np.ones(shape))


@pytest.mark.parametrize("f", E_FUNCS)
@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_nan_and_inf(f, bad):
    E = np.stack([horn.random_essential(0).E] * 3)
    E[2, 1, 1] = bad
    with pytest.raises(ValueError, match=r"NaN or infinite entries \(first at stack index \(2,\)\)"):
        f(E)


@pytest.mark.parametrize("f", E_FUNCS)
def test_zero_matrix(f):
    with pytest.raises(ValueError, match="zero matrix has no baseline and no rotation"):
        f(np.zeros((3, 3)))


@pytest.mark.parametrize("f", [horn.decompose, horn.solutions, horn.baseline, horn.svd_decompose])
def test_not_essential_and_the_way_to_skip_the_check(f):
    M = horn.random_essential(1).E + 1e-3 * np.eye(3)
    with pytest.raises(ValueError, match="not an essential matrix within tol=1e-08.*check=False"):
        f(M)
    out = f(M, check=False)
    assert np.all(np.isfinite(out[0] if isinstance(out, tuple) else out))
    f(M, tol=1e-2)


def test_not_essential_names_the_member():
    E = horn.random_essential(2, size=4).E
    E[3] = np.eye(3)
    with pytest.raises(ValueError, match=r"stack index \(3,\)"):
        horn.decompose(E)


@pytest.mark.parametrize("bad", ["abc", [[1, 2], [3]], 1j * np.eye(3), np.eye(3, dtype=bool), None])
def test_not_numbers(bad):
    with pytest.raises(ValueError):
        horn.decompose(bad)


def test_lists_and_integers_are_accepted():
    E = [[0, 0, 0], [0, 0, -1], [0, 1, 0]]  # b = (1, 0, 0), R = I
    sol = horn.decompose(E)
    assert np.allclose(sol.b[0], [1, 0, 0]) and np.allclose(sol.R[0], np.eye(3))
    assert np.array_equal(horn.decompose(np.array(E, dtype=np.int32)).R, sol.R)
    assert np.array_equal(horn.decompose(np.array(E, dtype=np.float32)).R, sol.R)


def test_empty_stack():
    sol = horn.decompose(np.zeros((0, 3, 3)))
    assert sol.b.shape == (0, 2, 3) and sol.R.shape == (0, 2, 3, 3)


@pytest.mark.parametrize("call", [
    lambda v: horn.skew(v), lambda v: horn.flip(v), lambda v: horn.rodrigues(v, 1.0),
    lambda v: horn.essential(v, np.eye(3)),
])
def test_vector_inputs(call):
    with pytest.raises(ValueError, match=r"shape \(\.\.\., 3\)"):
        call([1.0, 2.0])
    with pytest.raises(ValueError, match="NaN"):
        call([1.0, np.nan, 0.0])


@pytest.mark.parametrize("call", [lambda v: horn.flip(v), lambda v: horn.rodrigues(v, 1.0)])
def test_zero_direction(call):
    with pytest.raises(ValueError, match="zero vector has no direction"):
        call([0, 0, 0])


def test_rodrigues_angle():
    with pytest.raises(ValueError, match="angle"):
        horn.rodrigues([1, 0, 0], np.nan)


def test_scene_needs_overlapping_views():
    with pytest.raises(ValueError, match="too few points"):
        horn.synthetic_scene(0, 10, b=[0, 0, 1], R=horn.rodrigues([0, 1, 0], np.pi))


def test_inputs_are_never_modified():
    E, b, R = horn.random_essential(3, size=4)
    for M in (E, E[0], E[:1]):
        before = M.copy()
        horn.decompose(M), horn.solutions(M), horn.baseline(M), horn.essential_residual(M)
        assert np.array_equal(M, before)
