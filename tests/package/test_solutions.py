import numpy as np
import pytest
from hypothesis import given

import horn
from conftest import baselines, match, rotations, scales


@given(baselines, rotations)
def test_decompose_round_trips(b, R):
    """Both solutions rebuild E, and one of them is the pose E was made from."""
    sol = horn.decompose(horn.essential(b, R))
    assert match(sol, b, R) < 1e-12
    for sb, sR in zip(*sol):
        assert np.abs(sR @ sR.T - np.eye(3)).max() < 1e-12 and np.linalg.det(sR) > 0
        assert np.allclose(horn.essential(sb, sR), horn.essential(b, R), atol=1e-13)


@given(baselines, rotations, scales)
def test_decompose_at_extreme_scales(b, R, k):
    E = horn.essential(b, R) * k
    sol = horn.decompose(E)
    assert match(horn.Solutions(sol.b / k, sol.R), b, R) < 1e-12


def test_decompose_when_the_determinant_is_exactly_zero():
    E, b, R = horn.random_essential(11, size=2000)
    exact = horn.det(E) == 0.0
    assert exact.sum() > 300  # about a quarter of them
    sol = horn.decompose(E[exact])
    for k in range(int(exact.sum())):
        assert match(horn.Solutions(sol.b[k], sol.R[k]), b[exact][k], R[exact][k]) < 1e-12


def test_a_stack_is_exactly_a_loop_and_does_not_mix_members():
    E, _, _ = horn.random_essential(12, size=(3, 5))
    E = E * np.logspace(-120, 120, 15).reshape(3, 5, 1, 1)
    sol = horn.decompose(E)
    for i in range(3):
        for j in range(5):
            one = horn.decompose(E[i, j])
            assert np.array_equal(sol.b[i, j], one.b) and np.array_equal(sol.R[i, j], one.R)


@given(baselines, rotations)
def test_solutions_order_and_minus_E(b, R):
    E = horn.essential(b, R)
    sol = horn.four_solutions(E)
    assert sol.b.shape == (4, 3) and sol.R.shape == (4, 3, 3)
    two = horn.decompose(E)
    assert np.array_equal(sol.b[:2], two.b) and np.array_equal(sol.R[:2], two.R)
    assert np.array_equal(sol.b[2], -two.b[0]) and np.array_equal(sol.R[2], two.R[0])
    assert np.array_equal(sol.b[3], -two.b[1]) and np.array_equal(sol.R[3], two.R[1])
    for k, sign in enumerate([1, 1, -1, -1]):
        assert np.allclose(horn.essential(sol.b[k], sol.R[k]), sign * E, atol=1e-13)


@given(baselines, rotations)
def test_the_two_solutions_differ_by_the_half_turn_about_b(b, R):
    sol = horn.decompose(horn.essential(b, R))
    F = horn.flip(b)
    assert np.allclose(sol.R[1], F @ sol.R[0], atol=1e-12) and np.allclose(sol.R[0], F @ sol.R[1], atol=1e-12)
    assert np.abs(sol.R[0] - sol.R[1]).max() > 0.5  # distinct


@pytest.mark.parametrize("name, R", [
    ("identity", np.eye(3)),
    ("half-turn about x", horn.rodrigues([1, 0, 0], np.pi)),
    ("half-turn about a skew axis", horn.rotation_from_quaternion([0.0, 1.0, -2.0, 0.5])),
    ("half-turn about b", horn.flip([0.3, -0.4, 1.2])),
])
@pytest.mark.parametrize("b", [[1.0, 0, 0], [0, -1.0, 0], [0, 0, 3.0], [0.3, -0.4, 1.2]])
def test_degenerate_but_valid_cases(name, R, b):
    assert match(horn.decompose(horn.essential(b, R)), np.asarray(b), R) < 1e-12


@given(baselines)
def test_flip_is_a_half_turn_about_b(b):
    F = horn.flip(b)
    assert np.allclose(F, F.T) and np.allclose(F @ F, np.eye(3), atol=1e-14)
    assert np.isclose(np.linalg.det(F), 1) and np.allclose(F @ b, b, atol=1e-15)
    assert np.allclose(F, horn.rodrigues(b, np.pi), atol=1e-14)


@given(baselines, rotations)
def test_rodrigues_matches_quaternion(axis, R):
    angle = np.linalg.norm(axis) * 3.0
    w = axis / np.linalg.norm(axis)
    q = np.concatenate([[np.cos(angle / 2)], np.sin(angle / 2) * w])
    assert np.allclose(horn.rodrigues(axis, angle), horn.rotation_from_quaternion(q), atol=1e-14)


def test_rodrigues_broadcasts():
    R = horn.rodrigues([[1, 0, 0], [0, 1, 0]], [[0.1], [0.2], [0.3]])
    assert R.shape == (3, 2, 3, 3)
    assert np.allclose(R[2, 1], horn.rodrigues([0, 1, 0], 0.3))


def test_random_rotation_is_uniform_enough():
    R = horn.random_rotation(0, size=20000)
    # Haar measure: E[trace] = 0 and E[R] = 0.
    assert abs(np.trace(R, axis1=1, axis2=2).mean()) < 0.05
    assert np.abs(R.mean(axis=0)).max() < 0.02
    assert np.allclose(R @ R.transpose(0, 2, 1), np.eye(3), atol=1e-14)
    assert (np.linalg.det(R) > 0).all()


def test_chunked_stacks_are_exactly_a_loop_and_report_the_right_member(monkeypatch):
    monkeypatch.setattr(horn.solutions, "CHUNK", 7)
    E, _, _ = horn.random_essential(13, size=50)
    sol = horn.decompose(E)
    for k in range(50):
        one = horn.decompose(E[k])
        assert np.array_equal(sol.b[k], one.b) and np.array_equal(sol.R[k], one.R)
    E[23] = np.eye(3)
    with pytest.raises(ValueError, match=r"stack index \(23,\)"):
        horn.decompose(E)
    E[23] = 0
    with pytest.raises(ValueError, match=r"zero matrix.*\(23,\)"):
        horn.decompose(E)


def _hypotheses():
    """A stack as batched RANSAC makes it: mostly essential matrices, and some that are not."""
    E = horn.random_essential(14, size=(4, 5)).E * np.logspace(-100, 100, 20).reshape(4, 5, 1, 1)
    E[0, 1] = np.eye(3)                      # not essential
    E[1, 2] = 0                              # the zero matrix
    E[2, 3, 1, 1] = np.nan                   # a NaN
    E[3, 0] += 1e-6 * np.abs(E[3, 0]).max()  # essential only to 1e-6
    return E


@pytest.mark.parametrize("f", [horn.decompose, horn.four_solutions])
def test_per_member_results_are_the_raising_call_on_the_valid_members(f):
    E = _hypotheses()
    got = f(E, invalid="nan")
    assert isinstance(got, horn.MaskedSolutions) and got.valid.shape == (4, 5)
    assert (~got.valid).sum() == 4 and not got.valid[0, 1] and not got.valid[1, 2] and not got.valid[2, 3]
    assert not got.valid[3, 0] and f(E[3, 0], tol=1e-5).b.shape[-2] in (2, 4)
    assert np.isnan(got.b[~got.valid]).all() and np.isnan(got.R[~got.valid]).all()
    want = f(E[got.valid])
    assert np.array_equal(got.b[got.valid], want.b) and np.array_equal(got.R[got.valid], want.R)
    for i, j in zip(*np.nonzero(got.valid)):                        # and what a single matrix gives
        one = f(E[i, j])
        assert np.array_equal(got.b[i, j], one.b) and np.array_equal(got.R[i, j], one.R)
    with pytest.raises(ValueError, match=r"NaN or infinite entries \(first at stack index \(2, 3\)\)"):
        f(E)
    E[2, 3] = 1.0
    with pytest.raises(ValueError, match=r"zero matrix \(first at stack index \(1, 2\)\)"):
        f(E)
    E[1, 2] = 1.0
    with pytest.raises(ValueError, match=r"not an essential matrix.*\(first at stack index \(0, 1\)\)"):
        f(E)


def test_per_member_of_one_matrix_and_of_an_empty_stack():
    bad = horn.decompose(np.eye(3), invalid="nan")
    assert not bad.valid and np.isnan(bad.b).all()
    good = horn.decompose(horn.random_essential(0).E, invalid="nan")
    assert good.valid and np.array_equal(good.b, horn.decompose(horn.random_essential(0).E).b)
    assert horn.decompose(np.zeros((0, 3, 3)), invalid="nan").valid.shape == (0,)
    with pytest.raises(ValueError, match="invalid must be one of 'raise', 'nan'"):
        horn.decompose(np.eye(3), invalid="mask")


def test_decompose_over_a_chunked_dask_array_equals_the_in_memory_call():
    import dask.array as da
    E = horn.random_essential(15, size=10_000).E
    lazy = da.from_array(E, chunks=(1_000, 3, 3))
    b = lazy.map_blocks(lambda block: horn.decompose(block).b, chunks=(1_000, 2, 3), dtype=float)
    R = lazy.map_blocks(lambda block: horn.decompose(block).R, new_axis=3, chunks=(1_000, 2, 3, 3), dtype=float)
    want = horn.decompose(E)
    assert np.array_equal(b.compute(), want.b) and np.array_equal(R.compute(), want.R)
