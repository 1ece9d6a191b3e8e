"""horn.least_squares: the least-squares relative orientation and two-view bundle adjustment, checked against a
generic optimiser."""
import numpy as np
import pytest
from hypothesis import given, settings, strategies as st
from scipy.optimize import least_squares

import horn

K = np.array([[1000.0, 0.0, 320.0], [0.0, 1000.0, 240.0], [0.0, 0.0, 1.0]])


def _noisy(seed, n=40, sigma_px=1.0):
    rng = np.random.default_rng(seed)
    s = horn.synthetic_scene(rng, n)
    l = horn.rays_from_pixels(horn.pixels_from_rays(s.l, K) + rng.normal(0, sigma_px, (n, 2)), K)
    r = horn.rays_from_pixels(horn.pixels_from_rays(s.r, K) + rng.normal(0, sigma_px, (n, 2)), K)
    return s, l, r


def _unit(x):
    return x / np.linalg.norm(x, axis=-1, keepdims=True)


def _angle(R, R_true):
    return np.arccos(np.clip((np.trace(R @ R_true.T) - 1) / 2, -1, 1))


@pytest.mark.parametrize("seed", range(4))
def test_exact_rays_give_the_pose_and_zero_residuals(seed):
    s = horn.synthetic_scene(seed, 15)
    fit = horn.relative_orientation(s.l, s.r)
    assert np.allclose(fit.b, _unit(s.b), atol=1e-12) and np.allclose(fit.R, s.R, atol=1e-12)
    assert np.abs(fit.residuals).max() < 1e-12


@pytest.mark.parametrize("weights", horn.least_squares.WEIGHTS)
@pytest.mark.parametrize("seed", range(3))
def test_agrees_with_scipy_least_squares_on_the_same_cost(seed, weights):
    """scipy's Levenberg-Marquardt from the same closed-form start, on t / sqrt(D) (or t), D a function of the pose."""
    s, l, r = _noisy(seed)
    # both to their rounding floor: with the default ftol = 1e-10 the fit may stop up to sqrt(ftol (n - 5)),
    # 6e-5, standard errors (about 1e-3 here) from the minimum, above the 1e-8 asserted
    fit = horn.relative_orientation(l, r, weights=weights, ftol=1e-15, gtol=1e-15, xtol=1e-15)
    lu, ru = _unit(l), _unit(r)
    b0, R0 = horn.relative_pose(l, r)
    u1 = _unit(np.cross(b0, [1.0, 0.0, 0.0]))
    u2 = np.cross(b0, u1)

    def pose(x):
        angle = np.linalg.norm(x[2:])
        R = horn.rodrigues(x[2:], angle) @ R0 if angle > 0 else R0
        return _unit(b0 + x[0] * u1 + x[1] * u2), R

    def residuals(x):
        b, R = pose(x)
        t = horn.coplanarity_terms(lu, ru, b, R)[0]
        return t * np.sqrt(horn.horn_weights(lu, ru, b, R)) if weights == "angles" else t

    res = least_squares(residuals, np.full(5, 1e-12), method="lm", xtol=1e-15, ftol=1e-15, gtol=1e-15)
    b, R = pose(res.x)
    assert np.abs(b - fit.b).max() < 1e-8 and np.abs(R - fit.R).max() < 1e-8
    assert np.isclose(np.sum(fit.residuals**2), 2 * res.cost, rtol=1e-10)


def test_the_derivatives_of_the_variance_are_those_of_D():
    s, l, r = _noisy(11, 10)
    lu, ru, b, R = _unit(l), _unit(r), _unit(s.b), s.R
    D, gb, gw = horn.variance_terms(lu, ru, b, R)
    assert np.allclose(1 / D, horn.horn_weights(lu, ru, b, R))
    h, db, omega = 1e-6, np.array([0.3, -0.2, 0.5]), np.array([0.1, 0.4, -0.3])
    Db = horn.variance_terms(lu, ru, b + h * db, R)[0]
    Dw = horn.variance_terms(lu, ru, b, horn.rodrigues(omega, h * np.linalg.norm(omega)) @ R)[0]
    assert np.allclose((Db - D) / h, gb @ db, atol=1e-5)
    assert np.allclose((Dw - D) / h, gw @ omega, atol=1e-5)


def test_converges_where_reweighting_with_frozen_weights_cycles():
    """A forward-moving short baseline: the fixed-weight scheme circles; the exact cost settles."""
    rng = np.random.default_rng(14)
    for _ in range(40):
        direction = rng.standard_normal(3)
        sc = horn.synthetic_scene(rng, 50, b=0.03 * direction / np.linalg.norm(direction))
        l, r = (horn.rays_from_pixels(horn.pixels_from_rays(x, K) + rng.normal(0, 1.0, (50, 2)), K) for x in (sc.l, sc.r))
        b0 = sc.b / np.linalg.norm(sc.b)
        assert horn.relative_orientation(l, r, b0=b0, R0=sc.R).iterations < 200


def test_converges_in_a_handful_of_iterations_from_the_closed_form_start():
    its = [int(horn.relative_orientation(*_noisy(seed, 50, 1.0)[1:]).iterations) for seed in range(30)]
    assert max(its) <= 12 and np.median(its) <= 8, its


def test_the_constraints_hold_exactly_at_the_end():
    fit = horn.relative_orientation(*_noisy(5, 40, 2.0)[1:])
    assert abs(np.linalg.norm(fit.b) - 1) < 4e-16
    assert np.abs(fit.R @ fit.R.T - np.eye(3)).max() < 1e-14 and np.isclose(np.linalg.det(fit.R), 1)


def test_the_derivatives_are_those_of_the_residual():
    s, l, r = _noisy(6, 10)
    b, R = _unit(s.b), s.R
    t, c, d = horn.coplanarity_terms(l, r, b, R)
    h, db, omega = 1e-6, np.array([0.3, -0.2, 0.5]), np.array([0.1, 0.4, -0.3])
    tb = horn.coplanarity_terms(l, r, b + h * db, R)[0]
    tw = horn.coplanarity_terms(l, r, b, horn.rodrigues(omega, h * np.linalg.norm(omega)) @ R)[0]
    assert np.allclose((tb - t) / h, c @ db, atol=1e-8)
    assert np.allclose((tw - t) / h, d @ omega, atol=1e-6)


def test_the_weights_are_the_inverse_variance_of_the_residual_for_ray_errors():
    """1/w is the squared gradient of t in the two directions perpendicular to each ray."""
    s, l, r = _noisy(7, 6)
    lu, ru, b = _unit(l), _unit(r), _unit(s.b)
    w = horn.horn_weights(lu, ru, b, s.R)
    var = np.zeros(6)
    for k in range(6):
        for ray, which in ((lu[k], 0), (ru[k], 1)):
            e1 = _unit(np.cross(ray, [0.3, 0.5, 0.7]))
            for e in (e1, np.cross(ray, e1)):
                h = 1e-7
                pair = [lu[k].copy(), ru[k].copy()]
                pair[which] = pair[which] + h * e
                t1 = horn.coplanarity_terms(pair[0][None], pair[1][None], b, s.R)[0][0]
                t0 = horn.coplanarity_terms(lu[k][None], ru[k][None], b, s.R)[0][0]
                var[k] += ((t1 - t0) / h) ** 2
    assert np.allclose(1 / w, var, rtol=1e-5)


def test_least_squares_is_more_accurate_than_the_eight_point_pipeline():
    lsq, eight = [], []
    for seed in range(40):
        s, l, r = _noisy(seed, 30, 2.0)
        lsq.append(_angle(horn.relative_orientation(l, r).R, s.R))
        eight.append(_angle(horn.relative_pose(l, r)[1], s.R))
    assert np.median(lsq) < 0.8 * np.median(eight)


@pytest.mark.parametrize("started", [False, True])
def test_a_stack_gives_exactly_what_each_member_gives(started):
    """Bit for bit, every field, with and without a start: each member is computed by the operations it
    would get alone."""
    data = [_noisy(seed, 20)[1:] for seed in range(8)]
    l, r = np.stack([d[0] for d in data]), np.stack([d[1] for d in data])
    start = horn.relative_pose(l, r) if started else (None, None)
    shape = lambda x: None if x is None else x.reshape((2, 4) + x.shape[1:])
    fit = horn.relative_orientation(shape(l), shape(r), shape(start[0]), shape(start[1]))
    assert fit.b.shape == (2, 4, 3) and fit.residuals.shape == (2, 4, 20) and fit.iterations.shape == (2, 4)
    for k, (lk, rk) in enumerate(data):
        one = horn.relative_orientation(lk, rk, *(None if x is None else x[k] for x in start))
        for name in horn.Orientation._fields:
            assert np.array_equal(getattr(one, name), getattr(fit, name)[np.unravel_index(k, (2, 4))]), name


def test_a_given_start_is_used_and_kept_on_its_side():
    s, l, r = _noisy(8, 30)
    fit = horn.relative_orientation(l, r, b0=-s.b, R0=s.R)
    assert fit.b @ s.b < 0            # the cost cannot tell b from -b; the start decides
    assert np.allclose(fit.R, horn.relative_orientation(l, r).R, atol=1e-9)


@pytest.mark.parametrize("kwargs, what", [
    (dict(weights="sampson"), "weights must be one of"),
    (dict(max_iter=0), "max_iter"),
    (dict(xtol=0.0), "xtol"),
    (dict(b0=[1.0, 0.0, 0.0]), "both b0 and R0"),
    (dict(b0=[0.0, 0.0, 0.0], R0=np.eye(3)), "zero baseline"),
    (dict(b0=[1.0, 0.0, 0.0], R0=2 * np.eye(3)), "R0"),
    (dict(max_iter=1, xtol=1e-300), "did not converge"),
])
def test_bad_arguments_are_value_errors(kwargs, what):
    _, l, r = _noisy(9, 20)
    with pytest.raises(ValueError, match=what):
        horn.relative_orientation(l, r, **kwargs)


def test_too_few_pairs_and_a_pair_on_the_baseline_are_refused():
    s = horn.synthetic_scene(1, 10)
    with pytest.raises(ValueError, match="at least 5"):
        horn.relative_orientation(s.l[:4], s.r[:4], b0=s.b, R0=s.R)
    l, r = s.l.copy(), s.r.copy()
    l[3], r[3] = s.b, -s.R.T @ s.b                     # a pair along the baseline, on the far side of both
    with pytest.raises(ValueError, match="along the baseline"):
        horn.relative_orientation(l, r, b0=s.b, R0=s.R)


def test_a_stack_names_the_member_that_does_not_fix_the_pose():
    s = horn.synthetic_scene(2, 10)
    l = np.stack([s.l, np.repeat(s.l[:1], 10, axis=0)])
    r = np.stack([s.r, np.repeat(s.r[:1], 10, axis=0)])
    with pytest.raises(ValueError, match=r"stack index \(1,\)"):
        horn.relative_orientation(l, r, b0=s.b, R0=s.R)


def test_inputs_are_not_modified():
    _, l, r = _noisy(10, 20)
    l0, r0 = l.copy(), r.copy()
    horn.relative_orientation(l, r)
    assert (l == l0).all() and (r == r0).all()


def _nudged(seed, n):
    """The scene of seed ``seed`` with ``n`` points, its image-plane rays moved by 1e-3 (1 px at f = 1000)."""
    s = horn.synthetic_scene(seed, n)
    g = np.random.default_rng(seed)
    l, r = s.l.copy(), s.r.copy()
    l[:, :2] += 1e-3 * g.standard_normal((n, 2))
    r[:, :2] += 1e-3 * g.standard_normal((n, 2))
    return s, l, r


def test_every_one_of_1000_noisy_scenes_of_8_to_50_pairs_gets_a_fit_without_a_start():
    """Half of them eight-point scenes, where the start ties or the fit converges slowly."""
    sizes = {}
    for seed in range(1000):
        sizes.setdefault(8 if seed < 500 else 9 + seed % 42, []).append(seed)
    for n, seeds in sizes.items():
        data = [_nudged(seed, n)[1:] for seed in seeds]
        fit = horn.relative_orientation(np.stack([d[0] for d in data]), np.stack([d[1] for d in data]))
        assert fit.b.shape == (len(seeds), 3) and (fit.in_front >= 1).all()
        assert abs(np.linalg.norm(fit.b, axis=-1) - 1).max() < 1e-15


def test_a_tied_start_is_fitted_from_each_candidate_and_the_result_says_which_it_kept():
    """Seed 52: two of the four solutions of the eight-point estimate put 4 of 8 pairs in front."""
    s, l, r = _nudged(52, 8)
    E = horn.nearest_essential(horn.eight_point(l, r))
    counts = horn.count_positive(E, l, r)
    assert sorted(counts) == [0, 0, 4, 4]
    with pytest.raises(ValueError, match="more than one solution"):
        horn.relative_pose(l, r)
    fit = horn.relative_orientation(l, r)
    assert counts[fit.start] == 4 and fit.in_front == 8
    truth = horn.relative_orientation(l, r, b0=s.b, R0=s.R)
    assert truth.start == -1
    assert np.abs(fit.R - truth.R).max() < 1e-8 and np.abs(fit.b - truth.b).max() < 1e-8


def test_a_slowly_converging_scene_converges_to_scipys_minimum():
    """Seed 327: 691 iterations under the old step test; scipy's Levenberg-Marquardt agrees on the minimum."""
    s, l, r = _nudged(327, 8)
    fit = horn.relative_orientation(l, r)
    truth = horn.relative_orientation(l, r, b0=s.b, R0=s.R)
    assert fit.iterations < 40 and truth.iterations < 40
    lu, ru = _unit(l), _unit(r)

    def residuals(x):
        b = _unit(x[:3])
        R = horn.rodrigues(x[3:], np.linalg.norm(x[3:])) @ fit.R if np.linalg.norm(x[3:]) > 0 else fit.R
        return horn.coplanarity_terms(lu, ru, b, R)[0] * np.sqrt(horn.horn_weights(lu, ru, b, R))

    res = least_squares(residuals, np.r_[fit.b, 1e-12, 0, 0], method="lm", xtol=1e-15, ftol=1e-15, gtol=1e-15)
    assert np.isclose(np.sum(fit.residuals**2), 2 * res.cost, rtol=1e-9)
    assert np.isclose(np.sum(truth.residuals**2), 2 * res.cost, rtol=1e-9)
    assert np.abs(_unit(res.x[:3]) - fit.b).max() < 1e-6


def test_several_starts_for_one_set_of_rays_broadcast():
    s, l, r = _noisy(12, 20)
    starts = np.stack([s.b, -s.b])
    fit = horn.relative_orientation(l, r, b0=starts, R0=s.R)
    assert fit.b.shape == (2, 3) and fit.residuals.shape == (2, 20) and (fit.start == -1).all()
    for k in range(2):
        one = horn.relative_orientation(l, r, b0=starts[k], R0=s.R)
        assert np.array_equal(one.b, fit.b[k]) and np.array_equal(one.R, fit.R[k])
    with pytest.raises(ValueError, match=r"stack shapes of the rays \(3,\), b0 \(2,\)"):
        horn.relative_orientation(np.stack([l] * 3), np.stack([r] * 3), b0=starts, R0=s.R)


def test_coplanarity_terms_broadcast_every_output_over_poses_and_rays():
    """Four baselines with one rotation: ``c = r' x l`` does not depend on ``b``, yet has the stack shape."""
    s = horn.synthetic_scene(13, 6)
    b, R = np.stack([s.b] * 4), s.R
    t, c, d = horn.coplanarity_terms(s.l, s.r, b, R)
    assert t.shape == (4, 6) and c.shape == (4, 6, 3) and d.shape == (4, 6, 3)
    D, gb, gw = horn.variance_terms(s.l, s.r, b, R)
    assert D.shape == (4, 6) and gb.shape == (4, 6, 3) and gw.shape == (4, 6, 3)


def test_a_start_rotation_within_tolerance_still_gives_a_rotation_to_rounding():
    s, l, r = _noisy(15, 20)
    fit = horn.relative_orientation(l, r, b0=s.b, R0=s.R * (1 + 4.9e-9))     # accepted: within 1e-8
    assert np.abs(fit.R @ fit.R.T - np.eye(3)).max() < 1e-14 and abs(np.linalg.det(fit.R) - 1) < 1e-14


def test_a_pair_with_l_r_and_b_mutually_perpendicular_is_refused_as_what_it_is():
    """l = e1, r = e2, b = e3: D = 1 + 1 - 2 = 0 with t = -1, the largest residual, not a point on the baseline."""
    l, r, b = np.array([[1.0, 0, 0]]), np.array([[0, 1.0, 0]]), np.array([0, 0, 1.0])
    assert abs(horn.coplanarity_terms(l, r, b, np.eye(3))[0][0]) == 1.0
    assert horn.variance_terms(l, r, b, np.eye(3))[0][0] == 0.0
    with pytest.raises(ValueError, match="mutually perpendicular.*gross outlier"):
        horn.horn_weights(l, r, b, np.eye(3))
    s = horn.synthetic_scene(16, 10)
    lu, ru = _unit(s.l), _unit(s.r)
    b_unit = _unit(s.b)
    u = _unit(np.cross(b_unit, [0.3, 0.5, 0.7]))
    lu[4], ru[4] = u, s.R.T @ np.cross(b_unit, u)            # perpendicular to each other and to b
    with pytest.raises(ValueError, match="mutually perpendicular"):
        horn.relative_orientation(lu, ru, b0=b_unit, R0=s.R)


def test_a_pair_close_to_the_baseline_but_above_rounding_is_weighted():
    """Rays 1e-11 from the baseline have D of about 2e-22: small, but far above the rounding of unit vectors."""
    b = np.array([0, 0, 1.0])
    l, r = _unit(np.array([[1e-11, 0, 1.0]])), _unit(np.array([[0, 1e-11, 1.0]]))
    w = horn.horn_weights(l, r, b, np.eye(3))
    assert np.isclose(w[0], 1 / 2e-22, rtol=1e-4)
    with pytest.raises(ValueError, match="along the baseline"):
        horn.horn_weights(b[None], b[None], b, np.eye(3))


# Horn's own scheme -------------------------------------------------------------------------------

def _planar(seed, n=50, sigma_px=1.0):
    """A scene whose points lie on one plane in front of both cameras, with pixel noise."""
    rng = np.random.default_rng(seed)
    plane = np.append(rng.uniform(-0.8, 0.8, 2), [1.0, 5.0])  # the plane normal . P = 5: left depths 2.8 to 25
    s = horn.synthetic_scene(rng, n, plane=plane)
    l = horn.rays_from_pixels(horn.pixels_from_rays(s.l, K) + rng.normal(0, sigma_px, (n, 2)), K)
    r = horn.rays_from_pixels(horn.pixels_from_rays(s.r, K) + rng.normal(0, sigma_px, (n, 2)), K)
    return s, l, r


def test_icosahedral_rotations_are_a_group_of_60_that_covers_every_rotation_within_44_5_degrees():
    Rs = horn.icosahedral_rotations()
    assert Rs.shape == (60, 3, 3) and np.allclose(Rs[0], np.eye(3))
    assert np.allclose(Rs @ np.swapaxes(Rs, -1, -2), np.eye(3)) and np.allclose(np.linalg.det(Rs), 1)
    apart = horn.rotation_error(Rs[:, None], Rs[None])[np.triu_indices(60, 1)]
    assert np.degrees(apart.min()) > 71.99                      # 60 distinct rotations, 72 degrees apart at least
    products = (Rs[:, None] @ Rs[None]).reshape(-1, 3, 3)       # closed under products: a group
    assert np.degrees(horn.rotation_error(products[:, None], Rs[None]).min(axis=1)).max() < 1e-6
    X = horn.random_rotation(0, 20000)
    assert np.degrees(horn.rotation_error(X[:, None], Rs[None]).min(axis=1)).max() < 44.48


@pytest.mark.parametrize("seed", range(3))
def test_baseline_from_rotation_is_the_least_cost_unit_baseline(seed):
    s, l, r = _noisy(seed)
    w = np.random.default_rng(seed).uniform(0.5, 2.0, len(l))
    b, cost = horn.baseline_from_rotation(l, r, s.R, weights=w)
    lu, ru = _unit(l), _unit(r)
    S = lambda b: np.sum(w * horn.coplanarity_residual(lu, ru, b[..., None, :], s.R) ** 2, axis=-1)
    trial = _unit(np.random.default_rng(seed).normal(size=(20000, 3)))
    assert np.isclose(S(b), cost, rtol=1e-10) and cost <= S(trial).min() and np.isclose(np.linalg.norm(b), 1)
    assert horn.in_front(l, r, b, s.R).sum() >= horn.in_front(l, r, -b, s.R).sum()
    exact = horn.synthetic_scene(seed, 20)
    assert np.allclose(horn.baseline_from_rotation(exact.l, exact.r, exact.R)[0], _unit(exact.b), atol=1e-10)


@pytest.mark.parametrize("seed", range(3))
def test_pixel_weights_give_opencvs_sampson_distance(seed):
    """t^2 w_pix f^2 is cv2.sampsonDistance of the pixels under F = K^-T E K^-1, for unit rays."""
    cv2 = pytest.importorskip("cv2")
    rng = np.random.default_rng(seed)
    s = horn.synthetic_scene(rng, 20, fov=2.0)
    p_l = horn.pixels_from_rays(s.l, K) + rng.normal(0, 2.0, (20, 2))
    p_r = horn.pixels_from_rays(s.r, K) + rng.normal(0, 2.0, (20, 2))
    l, r = _unit(horn.rays_from_pixels(p_l, K)), _unit(horn.rays_from_pixels(p_r, K))
    b = _unit(s.b)
    t = horn.coplanarity_residual(l, r, b, s.R)
    ours = t ** 2 * horn.pixel_weights(l, r, b, s.R) * 1000.0 ** 2
    F = horn.fundamental_from_essential(horn.essential(b, s.R), K)
    theirs = [cv2.sampsonDistance(np.append(pr, 1.0), np.append(pl, 1.0), F) for pl, pr in zip(p_l, p_r)]
    assert np.allclose(ours, theirs, rtol=1e-9, atol=0)


def test_pixel_weights_are_the_same_at_the_four_poses_of_equal_cost():
    s, l, r = _noisy(5)
    l, r, b = _unit(l), _unit(r), _unit(s.b)
    FR = (2 * np.outer(b, b) - np.eye(3)) @ s.R
    w = horn.pixel_weights(l, r, b, s.R)
    for bb, RR in ((-b, s.R), (b, FR), (-b, FR)):
        assert np.allclose(horn.pixel_weights(l, r, bb, RR), w, rtol=1e-12)


def test_pixel_weights_refuse_rays_that_no_pixel_gives():
    l = r = np.array([[0.0, 0.0, 1.0], [1.0, 0.0, 0.0]])
    with pytest.raises(ValueError, match=r"z > 0.*ray of l has z <= 0"):
        horn.pixel_weights(l, r, [0.0, 1.0, 0.0], np.eye(3))
    with pytest.raises(ValueError, match="ray of l has z <= 0"):
        horn.horn_relative_orientation(np.tile(l, (3, 1)), np.tile(r, (3, 1)), weights="pixels")


@pytest.mark.parametrize("weights", ["angles", "pixels"])
def test_horn_iterate_settles_where_the_frozen_weight_gradient_vanishes(weights):
    """At rest sum w t grad t = 0 with w of that pose; the gradient of sum t^2/D is not zero there."""
    s, l, r = _noisy(7)
    it = horn.horn_iterate(l, r, s.b, s.R, weights=weights)
    assert it.settled and it.iterations < 100
    lu, ru = _unit(l), _unit(r)
    t, c, d = horn.coplanarity_terms(lu, ru, it.b, it.R)
    w = (horn.horn_weights if weights == "angles" else horn.pixel_weights)(lu, ru, it.b, it.R)
    u = np.linalg.svd(np.eye(3) - np.outer(it.b, it.b))[0][:, :2]     # the tangent plane of b
    grad = lambda g: np.concatenate([u.T @ (g @ c), g @ d])
    frozen = grad(w * t)
    assert np.abs(frozen).max() < 1e-9 * np.abs(grad(w * np.abs(t))).max()
    if weights == "angles":
        D, gb, gw = horn.variance_terms(lu, ru, it.b, it.R)
        exact = frozen - np.concatenate([u.T @ ((t ** 2 / (2 * D ** 2)) @ gb), (t ** 2 / (2 * D ** 2)) @ gw])
        assert np.abs(exact).max() > 1e-3 * np.abs(grad(w * np.abs(t))).max()


def test_horn_iterate_says_when_it_has_not_settled():
    s, l, r = _noisy(8)
    it = horn.horn_iterate(l, r, s.b + [0.3, 0.0, 0.0], s.R, max_iter=1)
    assert it.iterations == 1 and not it.settled
    with pytest.raises(ValueError, match="settled from none of the 60 starts"):
        horn.horn_relative_orientation(l, r, max_iter=1)


def _cost(fit):
    return np.sum(fit.residuals ** 2, axis=-1)


@pytest.mark.parametrize("make", [_noisy, _planar], ids=["general", "planar"])
def test_horn_relative_orientation_finds_the_lowest_cost_from_no_guess(make):
    """100 scenes of each kind, 1 px, the right camera's axes turned by a random rotation Q (so that the
    true rotation R Q is anywhere): never worse than Horn's iteration started from the true pose.  On a plane
    the iteration can creep along a flat valley: in one of these planar scenes (seed 62) the start that reaches
    the lowest cost takes 129 iterations, and within the default 100 the fit keeps another minimum of higher
    cost, so the planar scenes are given 300."""
    scenes = [make(seed, 50) for seed in range(100)]
    max_iter = 300 if make is _planar else 100
    Q = horn.random_rotation(0, 100)
    l = np.stack([x[1] for x in scenes])
    r = np.einsum("kji,knj->kni", Q, np.stack([x[2] for x in scenes]))          # Q^T r
    R_true = np.stack([x[0].R for x in scenes]) @ Q
    fit = horn.horn_relative_orientation(l, r, max_iter=max_iter)
    truth = horn.horn_relative_orientation(l, r, R0=R_true, max_iter=max_iter)
    assert (_cost(fit) <= _cost(truth) * (1 + 1e-6)).all()
    assert ((fit.start >= 0) & (fit.start < 60)).all() and (fit.iterations <= max_iter).all()
    # of the four poses of equal cost, the one with the most pairs in front
    b, R = fit.b, fit.R
    FR = (2 * b[:, :, None] * b[:, None, :] - np.eye(3)) @ R
    for bb, RR in ((-b, R), (b, FR), (-b, FR)):
        assert (horn.in_front(l, r, bb[:, None], RR[:, None]).sum(axis=-1) <= fit.in_front).all()
    if make is _noisy:
        assert np.degrees(horn.rotation_error(fit.R, R_true)).max() < 2
        assert (fit.in_front >= 45).all()


def test_horn_relative_orientation_refuses_a_start_and_starts_together():
    s, l, r = _noisy(9)
    with pytest.raises(ValueError, match="R0 or starts, not both"):
        horn.horn_relative_orientation(l, r, R0=s.R, starts=horn.icosahedral_rotations())
    with pytest.raises(ValueError, match=r"starts must have shape \(k, 3, 3\)"):
        horn.horn_relative_orientation(l, r, starts=np.eye(3))


def test_pixel_weights_say_when_both_epipolar_lines_are_at_infinity():
    """l = (0.6, 0, 0.8), r = z, b = x, R a quarter-turn about x: D_pix = 0 while t = 0.8."""
    R = horn.rodrigues([1.0, 0.0, 0.0], -np.pi / 2)
    l, r = np.array([[0.6, 0.0, 0.8]]), np.array([[0.0, 0.0, 1.0]])
    assert np.isclose(horn.coplanarity_residual(l, r, [1.0, 0.0, 0.0], R)[0], 0.8)
    with pytest.raises(ValueError, match="D_pix = 0.*line at infinity or undefined"):
        horn.pixel_weights(l, r, [1.0, 0.0, 0.0], R)


def test_relative_orientation_fits_a_planar_scene_seen_exactly_from_the_homographys_poses():
    """eight_point refuses a planar scene seen exactly (rank 6); the fit starts from the homography's poses."""
    s = horn.synthetic_scene(11, 30)
    P = s.l * 4.0                                             # every point moved along its left ray onto z = 4
    Pr = (P - s.b) @ s.R
    l, r = np.stack([s.l, P]), np.stack([s.r, Pr])            # one general member, one planar
    with pytest.raises(ValueError, match="rank 6 < 8"):
        horn.eight_point(l, r)
    fit = horn.relative_orientation(l, r)
    assert np.abs(fit.residuals).max() < 1e-9 and (fit.in_front == 30).all() and int(fit.start[1]) in (4, 5)
    assert np.allclose(fit.b[0], _unit(s.b), atol=1e-9) and np.allclose(fit.R[0], s.R, atol=1e-9)
    poses = horn.poses_from_homography(horn.homography_from_rays(P, Pr))      # the plane's two poses
    assert any(np.allclose(fit.R[1], poses.R[k], atol=1e-9) for k in (0, 1))


def test_relative_orientation_starts_a_critical_surface_from_horns_method():
    """On a critical surface (rank 7) the homography gives no start; Horn's method does."""
    rng = np.random.default_rng(14)
    s = horn.synthetic_scene(rng, 200)
    b2 = s.b + 0.3 * rng.standard_normal(3)                        # a second pose near the first
    R2 = horn.rodrigues(rng.standard_normal(3), 0.2 * rng.random()) @ s.R
    P = horn.critical_surface_points(s.b, s.R, b2, R2, s.l)
    Pr = (P - s.b) @ s.R
    keep = np.flatnonzero((P[:, 2] > 0) & (Pr[:, 2] > 0))[:40]
    assert len(keep) == 40
    l, r = P[keep], Pr[keep]
    assert int(horn.eight_point_rank(l, r)[0]) == 7
    fit = horn.relative_orientation(l, r)
    assert int(fit.start) == 0 and np.abs(fit.residuals).max() < 1e-9


def test_relative_orientation_of_a_pure_rotation_seen_exactly_says_to_fit_the_rotation_alone():
    s = horn.synthetic_scene(3, 30, b=np.zeros(3) + 1e-300)
    with pytest.raises(ValueError, match="horn.rotation_only fits the rotation"):
        horn.relative_orientation(s.l, s.l @ s.R)


def test_relative_orientation_starts_a_noisy_planar_scene_from_the_homographys_poses():
    """Near rank 6 the eight-point estimate is noise; with the homography's poses among its starts the fit
    reaches the cost of a fit from the truth, and keeps one of the plane's two poses."""
    f = 1000.0
    K = np.array([[f, 0.0, 320.0], [0.0, f, 240.0], [0.0, 0.0, 1.0]])
    from_homography = 0
    for seed in range(20):
        rng = np.random.default_rng(seed)
        s = horn.synthetic_scene(rng, 60, plane=np.append(rng.uniform(-0.8, 0.8, 2), [1.0, 5.0]))
        l, r = (horn.rays_from_pixels(horn.pixels_from_rays(x, K) + rng.normal(0, 1.0, (60, 2)), K) for x in (s.l, s.r))
        fit = horn.relative_orientation(l, r)
        truth = horn.relative_orientation(l, r, b0=s.b, R0=s.R)
        assert np.sum(fit.residuals**2) <= np.sum(truth.residuals**2) * (1 + 1e-6)
        from_homography += int(fit.start) in (4, 5)
        poses = horn.poses_from_homography(horn.homography_from_rays(l, r))
        assert min(horn.rotation_error(fit.R, poses.R[k]) for k in (0, 1)) < np.radians(2)
    assert from_homography >= 10


# Two-view bundle adjustment ---------------------------------------------------------------------

_K_R = np.array([[900.0, 2.0, 300.0], [0.0, 950.0, 250.0], [0.0, 0.0, 1.0]])   # a second camera, with skew


def _pixels(seed, n, sigma_px, K_r=K):
    rng = np.random.default_rng(seed)
    s = horn.synthetic_scene(rng, n)
    p_l = horn.pixels_from_rays(s.l, K) + rng.normal(0, sigma_px, (n, 2))
    p_r = horn.pixels_from_rays(s.r, K_r) + rng.normal(0, sigma_px, (n, 2))
    return s, p_l, p_r


def _reprojection_errors(p_l, p_r, K_r, b, R, X):
    """The reprojection errors written out with matrix products: an implementation of the cost of its own."""
    x_l, x_r = X @ K.T, ((X - b) @ R) @ K_r.T
    return np.concatenate([x_l[:, :2] / x_l[:, 2:] - p_l, x_r[:, :2] / x_r[:, 2:] - p_r], axis=1)


@settings(max_examples=12, deadline=None)
@given(seed=st.integers(0, 10**6), n=st.integers(8, 40), sigma_px=st.sampled_from([0.3, 1.0, 3.0]),
       other=st.booleans())
def test_bundle_adjust_agrees_with_scipy_least_squares_on_the_full_problem(seed, n, sigma_px, other):
    """scipy's Levenberg-Marquardt over the pose and every point, from the same start pose and the same
    midpoints, with the reprojection errors written out again; it must reach the same minimum to 1e-8."""
    K_r = _K_R if other else K
    s, p_l, p_r = _pixels(seed, n, sigma_px, K_r)
    l, r = horn.rays_from_pixels(p_l, K), horn.rays_from_pixels(p_r, K_r)
    b0, R0 = horn.relative_pose(l, r)
    fit = horn.bundle_adjust(p_l, p_r, K, K_r, b0=b0, R0=R0)
    # the midpoints of the rays under the start, written out here too
    rp = r @ R0.T
    A = np.stack([np.stack([np.sum(l * l, 1), -np.sum(l * rp, 1)], 1), np.stack([np.sum(l * rp, 1), -np.sum(rp * rp, 1)], 1)], 1)
    lam, mu = np.linalg.solve(A, np.stack([l @ b0, rp @ b0], 1)[..., None])[..., 0].T
    X0 = (lam[:, None] * l + b0 + mu[:, None] * rp) / 2
    u1 = _unit(np.cross(b0, [1.0, 0.0, 0.0]))
    u2 = np.cross(b0, u1)

    def unpack(x):
        angle = np.linalg.norm(x[2:5])
        R = horn.rodrigues(x[2:5], angle) @ R0 if angle > 0 else R0
        return _unit(b0 + x[0] * u1 + x[1] * u2), R, x[5:].reshape(n, 3)

    res = least_squares(lambda x: _reprojection_errors(p_l, p_r, K_r, *unpack(x)).ravel(),
                        np.concatenate([np.full(5, 1e-12), X0.ravel()]), method="lm", jac="3-point",
                        xtol=1e-15, ftol=1e-15, gtol=1e-15)
    b, R, X = unpack(res.x)
    assert np.abs(b - fit.b).max() < 1e-8 and np.abs(R - fit.R).max() < 1e-8
    assert (np.abs(X - fit.points).max(axis=1) < 1e-8 * np.maximum(1.0, np.abs(X).max(axis=1))).all()
    assert np.allclose(fit.residuals, _reprojection_errors(p_l, p_r, K_r, fit.b, fit.R, fit.points), atol=1e-9)
    assert np.isclose(np.sum(fit.residuals**2), 2 * res.cost, rtol=1e-10)


def test_bundle_adjust_of_exact_pixels_is_the_true_pose_and_points():
    s = horn.synthetic_scene(3, 20)
    p_l, p_r = horn.pixels_from_rays(s.l, K), horn.pixels_from_rays(s.r, _K_R)
    fit = horn.bundle_adjust(p_l, p_r, K, _K_R)
    scale = np.linalg.norm(s.b)
    assert np.allclose(fit.b, s.b / scale, atol=1e-10) and np.allclose(fit.R, s.R, atol=1e-10)
    assert np.allclose(fit.points, s.points / scale, atol=1e-8) and np.abs(fit.residuals).max() < 1e-8


def test_bundle_adjust_of_a_stack_gives_exactly_what_each_member_gives():
    data = [_pixels(seed, 25, 1.0)[1:] for seed in range(6)]
    p_l, p_r = (np.stack([d[k] for d in data]).reshape(2, 3, 25, 2) for k in (0, 1))
    fit = horn.bundle_adjust(p_l, p_r, K)
    assert fit.b.shape == (2, 3, 3) and fit.points.shape == (2, 3, 25, 3) and fit.residuals.shape == (2, 3, 25, 4)
    for k, (pl, pr) in enumerate(data):
        one = horn.bundle_adjust(pl, pr, K)
        i = np.unravel_index(k, (2, 3))
        for name in horn.Adjustment._fields:
            assert np.array_equal(getattr(one, name), getattr(fit, name)[i]), name


@settings(max_examples=15, deadline=None)
@given(seed=st.integers(0, 10**6), step=st.floats(1e-6, 1e-3))
def test_bundle_adjust_ends_where_no_nearby_pose_and_points_lower_the_reprojection_error(seed, step):
    s, p_l, p_r = _pixels(seed, 30, 1.0)
    fit = horn.bundle_adjust(p_l, p_r, K)
    cost = np.sum(fit.residuals**2)
    rng = np.random.default_rng(seed)
    for _ in range(5):
        b = _unit(fit.b + step * rng.normal(size=3))
        R = horn.rodrigues(_unit(rng.normal(size=3)), step) @ fit.R
        X = fit.points + step * rng.normal(size=fit.points.shape)
        assert np.sum(_reprojection_errors(p_l, p_r, K, b, R, X) ** 2) >= cost * (1 - 1e-12)


def test_bundle_adjust_is_closer_to_the_truth_than_the_ray_fit_over_many_scenes():
    """Maximum likelihood: over 60 scenes its median errors are at most those of relative_orientation."""
    data = [_pixels(seed, 30, 2.0) for seed in range(60)]
    p_l, p_r = np.stack([d[1] for d in data]), np.stack([d[2] for d in data])
    fit = horn.bundle_adjust(p_l, p_r, K)
    rays = horn.relative_orientation(horn.rays_from_pixels(p_l, K), horn.rays_from_pixels(p_r, K))
    R_true = np.stack([d[0].R for d in data])
    assert np.median(horn.rotation_error(fit.R, R_true)) <= np.median(horn.rotation_error(rays.R, R_true))


@pytest.mark.parametrize("change, what", [
    (lambda a: {**a, "p_r": a["p_r"][:-1]}, "both have shape"),
    (lambda a: {**a, "p_l": a["p_l"][:4], "p_r": a["p_r"][:4]}, "at least 5 pixel pairs"),
    (lambda a: {**a, "K_l": np.eye(3) * [1, 1, 2]}, "K_l must be upper triangular"),
    (lambda a: {**a, "K_r": K * [[-1], [1], [1]]}, "K_r must have positive focal lengths"),
    (lambda a: {**a, "b0": [1.0, 0.0, 0.0]}, "both b0 and R0"),
    (lambda a: {**a, "b0": [0.0, 0.0, 0.0], "R0": np.eye(3)}, "zero baseline"),
    (lambda a: {**a, "max_iter": 1, "xtol": 1e-300, "ftol": 1e-300, "gtol": 1e-300}, "did not converge in 1"),
    (lambda a: {**a, "b0": [0.0, 0.0, 1.0], "R0": np.eye(3), "p_r": a["p_l"]}, "parallel under the start"),
])
def test_bundle_adjust_refuses_bad_arguments_and_says_why(change, what):
    _, p_l, p_r = _pixels(5, 12, 1.0)
    with pytest.raises(ValueError, match=what):
        horn.bundle_adjust(**change(dict(p_l=p_l, p_r=p_r, K_l=K)))


def test_bundle_adjust_names_the_member_that_fails_and_keeps_its_inputs():
    _, p_l, p_r = _pixels(6, 12, 1.0)
    copies = [x.copy() for x in (p_l, p_r, K)]
    b0 = np.array([[0.0, 0.0, 1.0], [1.0, 0.0, 0.0]])
    with pytest.raises(ValueError, match=r"stack index \(0,\)"):
        horn.bundle_adjust(np.stack([p_l, p_l]), np.stack([p_l, p_r]), K, b0=b0, R0=np.eye(3))
    horn.bundle_adjust(p_l, p_r, K)
    assert all(np.array_equal(a, b) for a, b in zip((p_l, p_r, K), copies))


PERTURBED_FITS = r"""
import json, runpy, sys
import numpy as np
runpy.run_path(sys.argv[1])                 # every BLAS/LAPACK result moves by a few ulps from here on
import horn
f = 1000.0
K = np.array([[f, 0.0, 320.0], [0.0, f, 240.0], [0.0, 0.0, 1.0]])
rng = np.random.default_rng(int(sys.argv[2]))
scenes = [horn.synthetic_scene(rng, 50) for _ in range(1000)]
sigma = np.resize([0.5, 1.0, 2.0], 1000)[:, None, None]
p_l = np.stack([horn.pixels_from_rays(s.l, K) for s in scenes]) + sigma * rng.normal(size=(1000, 50, 2))
p_r = np.stack([horn.pixels_from_rays(s.r, K) for s in scenes]) + sigma * rng.normal(size=(1000, 50, 2))
l, r = horn.rays_from_pixels(p_l, K), horn.rays_from_pixels(p_r, K)
b8, R8 = horn.relative_pose(l, r)
fits = {"relative_orientation": lambda: horn.relative_orientation(l, r),
        "bundle_adjust": lambda: horn.bundle_adjust(p_l, p_r, K, b0=b8, R0=R8),
        "horn_iterate": lambda: horn.horn_iterate(l, r, b8, R8),
        "horn_relative_orientation": lambda: horn.horn_relative_orientation(l, r, R0=R8)}
raised = {}
for name, fit in fits.items():
    try:
        fit()
    except ValueError as e:
        raised[name] = str(e)
print(json.dumps(raised))
"""


@pytest.mark.parametrize("shift", [0, 3])
def test_no_fit_of_1000_ordinary_scenes_raises_when_the_linear_algebra_rounds_otherwise(shift):
    """The four fits of 1000 noisy scenes (50 points, 0.5 to 2 px) with every BLAS/LAPACK result moved
    by 1-3 ulps (tools/perturb_blas.py, the perturbed pass's wrapping, its pattern shifted by ``shift``):
    a fit that reaches its rounding floor ends as converged, whatever its last digits."""
    import json
    import subprocess
    import sys
    from pathlib import Path
    tool = Path(__file__).resolve().parents[2] / "tools" / "perturb_blas.py"
    run = subprocess.run([sys.executable, "-c", PERTURBED_FITS, str(tool), str(37 + shift)], capture_output=True,
                         text=True, env={**__import__("os").environ, "HORN_PERTURB_SHIFT": str(shift)})
    assert run.returncode == 0, run.stderr
    assert json.loads(run.stdout) == {}


def test_a_refused_step_at_the_rounding_floor_ends_the_fit_as_converged():
    """MINPACK's test on the size of the decrease: a step that raises the cost by less than its rounding, where the model
    predicted no more, settles (status 0) and is not taken; one that raises it by more is refused and,
    once the damping passes 1e16, is stuck (status 3)."""
    a = np.arange(2)
    cost, floor = np.full(2, 100.0), np.full(2, 1e-11)
    lam, nu, status, active = np.full(2, 1e17), np.full(2, 2.0), np.full(2, 4), np.ones(2, dtype=bool)
    take = horn.least_squares._judge(a, np.array([-5e-12, -1e-6]), np.array([-2e-12, 1e-12]), cost, floor,
                                     np.full(2, 1e-8), lam, nu, status, active, 1e-30, 1e-30)
    assert not take.any() and status.tolist() == [0, 3] and not active.any()


@pytest.mark.parametrize("n", [5, 6, 7])
def test_fewer_than_8_pairs_without_a_start_are_refused_and_fit_from_a_start(n):
    s = horn.synthetic_scene(3, n)
    with pytest.raises(ValueError, match=f"needs at least 8 ray pairs, got {n}: .*give a start b0, R0"):
        horn.relative_orientation(s.l, s.r)
    fit = horn.relative_orientation(s.l, s.r, b0=s.b + [0.02, 0.0, 0.0], R0=s.R)
    assert np.allclose(fit.b, _unit(s.b), atol=1e-9) and np.abs(fit.residuals).max() < 1e-12


def test_bundle_adjust_meets_a_block_that_rounding_leaves_indefinite_with_more_damping(monkeypatch):
    """A point's damped 3x3 block that tests not positive definite (as rounding can leave a far
    point's) makes the step refused, not the fit: with the test failing once, the fit ends where it
    ends without it; failing always, the normal equations are singular once the damping passes 1e16."""
    _, p_l, p_r = _pixels(8, 20, 1.0)
    expected = horn.bundle_adjust(p_l, p_r, K)
    real = horn.least_squares._positive_definite
    calls = []

    def once(V):
        calls.append(1)
        return real(V) & (len(calls) > 1)
    monkeypatch.setattr(horn.least_squares.bundle_adjustment, "_positive_definite", once)
    fit = horn.bundle_adjust(p_l, p_r, K)
    # the two take other paths and stop by the rule ftol = 1e-12: each lies within sqrt(ftol (n - 5)),
    # under 1e-5, standard errors (about 1e-3 here, for 1 px of noise) of the minimum
    assert np.abs(fit.R - expected.R).max() < 2e-8 and np.abs(fit.b - expected.b).max() < 2e-8
    monkeypatch.setattr(horn.least_squares.bundle_adjustment, "_positive_definite", lambda V: np.zeros(V.shape[:-2], dtype=bool))
    with pytest.raises(ValueError, match="normal equations are singular"):
        horn.bundle_adjust(p_l, p_r, K)


def test_positive_definite_blocks_are_told_from_singular_and_indefinite_ones():
    V = np.array([np.eye(3), np.diag([1.0, 1.0, 0.0]), np.diag([1.0, 1.0, -1.0]), [[1, 1, 0], [1, 1, 0], [0, 0, 1.0]],
                  np.diag([1e6, 1e-6, 1.0]), [[1, 2, 2], [2, 1, 2], [2, 2, 1.0]]])   # the last: eigenvalues -1, -1, 5
    assert horn.least_squares._positive_definite(V).tolist() == [True, False, False, False, True, False]


@pytest.mark.parametrize("make", [_noisy, _planar], ids=["general", "planar"])
def test_the_eight_point_starts_alone_keep_the_fit_that_the_rule_keeps_of_their_four_fits(make):
    """``starts="eight-point"`` against the four solutions fitted one by one and chosen by the book's rule, most
    pairs in front and then the lowest cost; on planar scenes the default starts add the homography's poses."""
    homography = 0
    for seed in range(20):
        _, l, r = make(seed, 50)
        fit8 = horn.relative_orientation(l, r, starts="eight-point")
        sol = horn.four_solutions(horn.nearest_essential(horn.eight_point(l, r)))
        each = horn.relative_orientation(l, r, b0=sol.b, R0=sol.R)
        best = min(range(4), key=lambda j: (-each.in_front[j], _cost(each)[j]))
        assert 0 <= fit8.start < 4 and fit8.in_front == each.in_front[best]
        assert abs(_cost(fit8) - _cost(each)[best]) <= 1e-6 * _cost(each)[best]
        assert np.abs(fit8.R - each.R[best]).max() < 1e-6 and np.abs(fit8.b - each.b[best]).max() < 1e-6
        homography += int(horn.relative_orientation(l, r).start >= 4)
    assert (homography > 0) == (make is _planar)


def test_one_weighting_has_one_name():
    """Horn's weights are ``"angles"`` in both ray fits; the old name of the exact-cost fit is refused."""
    _, l, r = _noisy(0)
    assert set(horn.least_squares.WEIGHTS) <= set(horn.least_squares.HORN_WEIGHTS)
    with pytest.raises(ValueError, match="weights must be one of 'angles', 'none', got 'horn'"):
        horn.relative_orientation(l, r, weights="horn")
    with pytest.raises(ValueError, match="starts must be one of 'closed-form', 'eight-point', got 'all'"):
        horn.relative_orientation(l, r, starts="all")
    fit = horn.relative_orientation(l, r, weights="angles")
    assert np.allclose(fit.residuals, horn.coplanarity_terms(*(_unit(x) for x in (l, r)), fit.b, fit.R)[0]
                       * np.sqrt(horn.horn_weights(_unit(l), _unit(r), fit.b, fit.R)), atol=1e-12)
