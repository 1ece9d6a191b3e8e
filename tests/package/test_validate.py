"""horn._validate, the one validation layer: every public function says what is wrong with bad input and which
stack member, accepts lists and integers, never warns and never returns NaN or inf silently."""
import datetime
import warnings

import numpy as np
import pytest
from hypothesis import event, given, strategies as st
from hypothesis.extra.numpy import arrays

import horn

E_FUNCS = [horn.decompose, horn.four_solutions, horn.baseline_from_essential, horn.baseline_outer,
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


@pytest.mark.parametrize("f", [horn.decompose, horn.four_solutions, horn.baseline_from_essential, horn.svd_decompose])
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
        horn.decompose(M), horn.four_solutions(M), horn.baseline_from_essential(M), horn.essential_residual(M)
        assert np.array_equal(M, before)


@pytest.mark.parametrize("angle", [0.5j, "0.5", True, datetime.datetime(2026, 1, 1), None])
def test_rodrigues_refuses_an_angle_that_is_not_a_real_number(angle):
    with pytest.raises(ValueError, match="angle must hold real numbers"):
        horn.rodrigues([1, 0, 0], angle)


TOL_FUNCS = [lambda t: horn.decompose(horn.random_essential(0).E, tol=t),
             lambda t: horn.is_essential(np.eye(3), tol=t),
             lambda t: horn.unskew(horn.skew([1, 2, 3]), tol=t),
             lambda t: horn.essential([1, 0, 0], np.eye(3), tol=t),
             lambda t: horn.baseline_outer(horn.random_essential(0).E, tol=t)]


@pytest.mark.parametrize("f", TOL_FUNCS)
@pytest.mark.parametrize("tol", [None, "1e-8", -1e-8, np.nan, True, 1j])
def test_a_bad_tolerance_is_a_value_error(f, tol):
    with pytest.raises(ValueError, match="tol must be"):
        f(tol)


@pytest.mark.parametrize("kwargs, what", [
    ({"depth": (0, 0)}, "depth"), ({"depth": (-5, -1)}, "depth"), ({"depth": (3, 2)}, "depth"),
    ({"depth": 4.0}, "depth"), ({"n": 2.5}, "n must be"), ({"n": 0}, "n must be"), ({"n": True}, "n must be"),
    ({"fov": 0}, "fov"), ({"R": 1e200 * np.diag([1.0, 2.0, 3.0])}, "not orthonormal")])
def test_synthetic_scene_checks_its_arguments(kwargs, what):
    with pytest.raises(ValueError, match=what):
        horn.synthetic_scene(0, **{"n": 5, **kwargs})


@pytest.mark.parametrize("size", [1.5, True, (2, 1.5), -1, "3"])
def test_random_rotation_checks_the_size(size):
    with pytest.raises(ValueError, match="size must be"):
        horn.random_rotation(0, size=size)


def test_a_huge_non_rotation_is_refused_not_passed_by_nan():
    M = np.array([[1.0, 2, 0], [0, 1, 0], [0, 0, 1]])
    for R in (1e200 * M, 1e300 * M, np.full((3, 3), np.nan)):
        with pytest.raises(ValueError, match="not orthonormal|NaN"):
            horn.essential([1, 0, 0], R)


def test_unskew_names_the_member():
    B = horn.skew(np.ones((4, 3)))
    B[2, 0, 0] = 1.0
    with pytest.raises(ValueError, match=r"not skew-symmetric.*\(first at stack index \(2,\)\)"):
        horn.unskew(B)
    assert np.array_equal(horn.unskew(horn.skew([3e300, -1e-300, 2.0])), [3e300, -1e-300, 2.0])


@pytest.mark.parametrize("call", [lambda m: horn.decompose(m), lambda m: horn.essential_residual(m),
                                  lambda m: horn.skew(m[0]), lambda m: horn.cofactors(m),
                                  lambda m: horn.count_positive(horn.random_essential(0).E, m, m)])
def test_masked_arrays_are_refused(call):
    m = np.ma.masked_array(horn.random_essential(0).E, mask=np.eye(3, dtype=bool))
    with pytest.raises(ValueError, match="masked array"):
        call(m)


def test_cofactors_and_coplanarity_do_not_overflow_in_between():
    assert np.array_equal(horn.cofactors(np.full((3, 3), 1e200)), np.zeros((3, 3)))
    l, b, r = np.array([0, 0, 1.0]), np.array([1.0, 0, 0]), np.array([0, 1.0, 0])
    assert horn.coplanarity_residual(1e-200 * l, 1e200 * r, 1e200 * b, np.eye(3)) == pytest.approx(1e200, rel=1e-15)
    assert horn.coplanarity_residual(1e260 * l, 1e-200 * r, 1e-200 * b, np.eye(3)) == pytest.approx(1e-140, rel=1e-15, abs=0)
    with pytest.raises(ValueError, match="too large for float64"):
        horn.coplanarity_residual(1e200 * l, 1e200 * r, b, np.eye(3))
    # small components next to big ones in the same vector
    assert horn.coplanarity_residual([1e100, 1e-100, 0], [1.0, 0, 0], [1e100, 0, 1e-100], np.eye(3)) == 1e-200


def test_decompose_of_a_result_too_large_raises_and_names_the_member():
    E = horn.essential([1.0, 0, 0], horn.rodrigues([1, 0, 0], np.pi / 4))     # entries 0.707 |b|
    E = E * (1.7 / np.abs(E).max()) * 1e308
    stack = np.stack([horn.random_essential(0).E, E])
    for f in (horn.decompose, horn.svd_decompose, horn.four_solutions):
        with pytest.raises(ValueError, match="too large for float64"):
            f(E)
        with pytest.raises(ValueError, match=r"too large for float64.*\(1,\)|\(first at stack index \(1,\)\)"):
            f(stack)


@pytest.mark.parametrize("big", [1e102, 1e155, 1e200, 1e300])
def test_nan_in_a_member_with_huge_entries_raises_without_a_warning(big):
    E = np.stack([horn.random_essential(0).E, big * horn.random_essential(1).E])
    E[1, 2, 2] = np.nan
    for f in (horn.decompose, horn.four_solutions, horn.essential_residual, horn.baseline_from_essential):
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            with pytest.raises(ValueError, match=r"NaN or infinite entries \(first at stack index \(1,\)\)"):
                f(E)


MATRIX_FUNCS = [horn.decompose, horn.four_solutions, horn.baseline_from_essential, horn.baseline_outer,
                horn.baseline_from_columns, horn.svd_decompose, horn.essential_residual, horn.is_essential,
                horn.cofactors, horn.column_crosses, horn.det, horn.nearest_essential, horn.nearest_rotation,
                lambda E: horn.decompose(E, check=False), lambda E: horn.decompose(E, invalid="nan"),
                lambda E: horn.baseline_from_essential(E, check=False), lambda E: horn.unskew(E, tol=1e300),
                lambda E: horn.rotation_from_essential(E, horn.baseline_from_essential(E, check=False), check=False),
                lambda E: horn.fundamental_from_essential(E, [[1e3, 0, 320], [0, 1e3, 240], [0, 0, 1]]),
                lambda E: horn.essential_from_fundamental(E, [[1e3, 0, 320], [0, 1e3, 240], [0, 0, 1]]),
                lambda E: horn.rays_from_pixels(E[:, :2], [[1e3, 0, 320], [0, 1e3, 240], [0, 0, 1]]),
                lambda E: horn.pixels_from_rays(E, [[1e3, 0, 320], [0, 1e3, 240], [0, 0, 1]])]

#: Matrices with entries of any magnitude float64 has, zeros, and now and then a NaN or an inf.
wild = arrays(np.float64, (3, 3), elements=st.one_of(
    st.floats(allow_nan=False, allow_infinity=False), st.sampled_from([0.0, np.nan, np.inf, 1e-310, 1.7e308])))


@pytest.mark.parametrize("f", MATRIX_FUNCS)
@given(E=wild)
def test_any_matrix_gives_a_finite_result_or_a_value_error_and_never_a_warning(f, E):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        try:
            out = f(E)
        except ValueError:
            return
    for part in (out if isinstance(out, tuple) else (out,)):
        part = np.asarray(part)
        if part.dtype.kind == "f" and not (isinstance(out, horn.MaskedSolutions) and not out.valid):
            assert np.isfinite(part).all(), f"{f} returned {part}"


@pytest.mark.skipif(np.finfo(np.longdouble).max <= np.finfo(np.float64).max, reason="long double is float64 here")
def test_a_long_double_beyond_float64_is_refused_as_too_large_without_a_warning():
    E = np.stack([horn.random_essential(0).E.astype(np.longdouble)] * 2)
    E[1, 0, 1] = np.longdouble("1e400")
    for call in (horn.decompose, horn.det, horn.column_crosses, lambda m: horn.skew(m[..., 1])):
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            with pytest.raises(ValueError, match=r"too large for float64 \(first at stack index \(1,\)\)"):
                call(E)


def _rotation(q):
    """The rotation of a drawn quaternion, or the identity where it is no rotation."""
    try:
        return horn.rotation_from_quaternion(q)
    except ValueError:
        return np.eye(3)


_K = [[1e3, 0, 320], [0, 1e3, 240], [0, 0, 1]]

#: Every public function, called on drawn input (a matrix E, vectors v and w, ray sets L and M of 8 rays, a
#: quaternion q whose ``_rotation(q)`` is a rotation, and a number x).
_FUZZ = {
    "skew": lambda E, v, w, L, M, q, x: horn.skew(v),
    "unskew": lambda E, v, w, L, M, q, x: horn.unskew(horn.skew(v) if x > 0 else E),
    "essential": lambda E, v, w, L, M, q, x: horn.essential(v, _rotation(q)),
    "coplanarity_residual": lambda E, v, w, L, M, q, x: horn.coplanarity_residual(L, M, v, _rotation(q)),
    "det": lambda E, v, w, L, M, q, x: horn.det(E),
    "essential_residual": lambda E, v, w, L, M, q, x: horn.essential_residual(E),
    "is_essential": lambda E, v, w, L, M, q, x: horn.is_essential(E),
    "baseline_from_essential": lambda E, v, w, L, M, q, x: horn.baseline_from_essential(E, check=False),
    "baseline_outer": lambda E, v, w, L, M, q, x: horn.baseline_outer(E, check=False),
    "baseline_from_columns": lambda E, v, w, L, M, q, x: horn.baseline_from_columns(E, check=False),
    "column_crosses": lambda E, v, w, L, M, q, x: horn.column_crosses(E),
    "cofactors": lambda E, v, w, L, M, q, x: horn.cofactors(E),
    "rotation_from_essential": lambda E, v, w, L, M, q, x: horn.rotation_from_essential(E, v, check=False),
    "decompose": lambda E, v, w, L, M, q, x: horn.decompose(E, check=False),
    "four_solutions": lambda E, v, w, L, M, q, x: horn.four_solutions(E, invalid="nan"),
    "flip": lambda E, v, w, L, M, q, x: horn.flip(v),
    "rodrigues": lambda E, v, w, L, M, q, x: horn.rodrigues(v, x),
    "depths": lambda E, v, w, L, M, q, x: horn.depths(L, M, v, _rotation(q)),
    "in_front": lambda E, v, w, L, M, q, x: horn.in_front(L, M, v, _rotation(q)),
    "is_positive": lambda E, v, w, L, M, q, x: horn.is_positive(L, M, v, _rotation(q)),
    "count_positive": lambda E, v, w, L, M, q, x: horn.count_positive(horn.essential(v, _rotation(q)), L, M),
    "positive_solution": lambda E, v, w, L, M, q, x: horn.positive_solution(E, L, M, strict=False, check=False),
    "svd_decompose": lambda E, v, w, L, M, q, x: horn.svd_decompose(E, check=False),
    "eight_point": lambda E, v, w, L, M, q, x: horn.eight_point(L, M),
    "nearest_essential": lambda E, v, w, L, M, q, x: horn.nearest_essential(E),
    "nearest_rotation": lambda E, v, w, L, M, q, x: horn.nearest_rotation(E),
    "relative_pose": lambda E, v, w, L, M, q, x: horn.relative_pose(L, M),
    "relative_orientation": lambda E, v, w, L, M, q, x: horn.relative_orientation(L, M, max_iter=30),
    "bundle_adjust": lambda E, v, w, L, M, q, x: horn.bundle_adjust(
        L[:, :2], M[:, :2], _K, **({} if x > 0 else dict(b0=v, R0=_rotation(q))), max_iter=20),
    "horn_weights": lambda E, v, w, L, M, q, x: horn.horn_weights(L, M, v, _rotation(q)),
    "pixel_weights": lambda E, v, w, L, M, q, x: horn.pixel_weights(L, M, v, _rotation(q)),
    "baseline_from_rotation": lambda E, v, w, L, M, q, x: horn.baseline_from_rotation(L, M, _rotation(q)),
    "horn_iterate": lambda E, v, w, L, M, q, x: horn.horn_iterate(L, M, v, _rotation(q), max_iter=5),
    "horn_relative_orientation": lambda E, v, w, L, M, q, x: horn.horn_relative_orientation(L, M, max_iter=5),
    "icosahedral_rotations": lambda E, v, w, L, M, q, x: horn.icosahedral_rotations(),
    "coplanarity_terms": lambda E, v, w, L, M, q, x: horn.coplanarity_terms(L, M, v, _rotation(q)),
    "variance_terms": lambda E, v, w, L, M, q, x: horn.variance_terms(L, M, v, _rotation(q)),
    "eight_point_system": lambda E, v, w, L, M, q, x: horn.eight_point_system(L, M),
    "eight_point_rank": lambda E, v, w, L, M, q, x: horn.eight_point_rank(L, M),
    "parallax": lambda E, v, w, L, M, q, x: horn.parallax(L, M, _rotation(q)),
    "critical_surface_points": lambda E, v, w, L, M, q, x: horn.critical_surface_points(v, _rotation(q), w, np.eye(3), L),
    "rotation_only": lambda E, v, w, L, M, q, x: horn.rotation_only(L, M),
    "homography_from_rays": lambda E, v, w, L, M, q, x: horn.homography_from_rays(L, M),
    "second_planar_pose": lambda E, v, w, L, M, q, x: horn.second_planar_pose(_rotation(q), v, w),
    "poses_from_homography": lambda E, v, w, L, M, q, x: horn.poses_from_homography(E),
    "rectified_truth": lambda E, v, w, L, M, q, x: horn.rectified_truth(L[:, :2], E, x, w[0], v[0], invalid="nan"),
    "to_opencv": lambda E, v, w, L, M, q, x: horn.to_opencv(v, _rotation(q)),
    "from_opencv": lambda E, v, w, L, M, q, x: horn.from_opencv(_rotation(q), v),
    "swap_cameras": lambda E, v, w, L, M, q, x: horn.swap_cameras(v, _rotation(q)),
    "rays_from_pixels": lambda E, v, w, L, M, q, x: horn.rays_from_pixels(L[:, :2], _K),
    "pixels_from_rays": lambda E, v, w, L, M, q, x: horn.pixels_from_rays(L, _K),
    "fundamental_from_essential": lambda E, v, w, L, M, q, x: horn.fundamental_from_essential(E, _K),
    "essential_from_fundamental": lambda E, v, w, L, M, q, x: horn.essential_from_fundamental(E, _K),
    "random_rotation": lambda E, v, w, L, M, q, x: horn.random_rotation(int(abs(x)) % 2**32 if np.isfinite(x) else 0, size=2),
    "random_essential": lambda E, v, w, L, M, q, x: horn.random_essential(int(abs(x)) % 2**32 if np.isfinite(x) else 0, size=2),
    "synthetic_scene": lambda E, v, w, L, M, q, x: horn.synthetic_scene(0, 8, b=v, R=_rotation(q)),
    "rotation_from_quaternion": lambda E, v, w, L, M, q, x: horn.rotation_from_quaternion(q),
    "rotation_error": lambda E, v, w, L, M, q, x: horn.rotation_error(_rotation(q), _rotation(np.roll(q, 1))),
    "baseline_error": lambda E, v, w, L, M, q, x: horn.baseline_error(v, w),
}


def test_the_fuzz_calls_every_public_function():
    import inspect
    public = {name for name in horn.__all__ if inspect.isfunction(getattr(horn, name))}
    assert set(_FUZZ) == public, f"not fuzzed: {sorted(public - set(_FUZZ))}; not public: {sorted(set(_FUZZ) - public)}"


_any = st.one_of(st.floats(allow_nan=False, allow_infinity=False), st.sampled_from([0.0, np.nan, np.inf, 1e-310, 1.7e308]))
_tame = st.floats(-10.0, 10.0, allow_nan=False)
#: Ray sets: of any entries, or a synthetic scene's rays moved by drawn amounts and lengthened by drawn factors.
_rays = st.one_of(arrays(np.float64, (8, 3), elements=_any),
                  st.tuples(st.integers(0, 50), arrays(np.float64, (2, 8, 3), elements=st.floats(-1e-2, 1e-2)),
                            st.sampled_from([1.0, 1e-150, 1e150])).map(
                      lambda a: tuple(x + d for x, d in zip(horn.synthetic_scene(a[0], 8)[1:3], a[1] * a[2]))))


@pytest.mark.parametrize("name", sorted(_FUZZ))
@given(E=wild, v=arrays(np.float64, 3, elements=st.one_of(_any, _tame)), w=arrays(np.float64, 3, elements=_tame),
       rays=_rays, q=arrays(np.float64, 4, elements=st.one_of(_tame, _any)), x=st.one_of(_tame, _any))
def test_every_public_function_gives_a_finite_result_or_a_value_error_never_a_warning_and_keeps_its_input(
        name, E, v, w, rays, q, x):
    L, M = rays if isinstance(rays, tuple) else (rays, rays[::-1].copy())
    args = (E, v, w, L, M, q, x)
    before = [np.array(a, copy=True) for a in args]
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        try:
            out = _FUZZ[name](*args)
        except ValueError:
            out = None
    event("refused" if out is None else "returned")
    for a, b in zip(args, before):
        assert np.array_equal(np.asarray(a), b, equal_nan=True), f"{name} changed its input"
    if out is None:
        return
    valid = getattr(out, "valid", None)
    for part in (out if isinstance(out, tuple) else (out,)):
        part = np.asarray(part)
        if part.dtype.kind == "f":
            if valid is not None and part.shape[:np.ndim(valid)] == np.shape(valid):
                part = part[np.asarray(valid)]
            assert np.isfinite(part).all(), f"{name} returned {part}"


def test_a_message_gives_the_value_of_the_member_it_names():
    """The first bad member is named; the number shown is its own, not the worst of the stack."""
    B = horn.skew([1.0, 2, 3])
    B1, B2 = B.copy(), B.copy()
    B1[0, 1] += 0.03
    B2[0, 0] = 1.5
    with pytest.raises(ValueError, match=r"is 0\.01 of its largest entry \(first at stack index \(0,\)\)"):
        horn.unskew(np.stack([B1, B2]), tol=1e-3)
    E = horn.essential([1.0, 2, 2], horn.rodrigues([0, 0, 1], 0.3))
    one = horn.essential_residual(E + 1e-6)
    with pytest.raises(ValueError, match=f"scale-free residual {max(one.det, one.rank_one):.3g} "
                                         r"\(first at stack index \(1,\)\)"):
        horn.decompose(np.stack([E, E + 1e-6, E + 0.1]))
