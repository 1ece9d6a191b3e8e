"""Chapter *Least-squares relative orientation*: the fit the paper recommends, on the rays themselves.

The note's advice for noisy data (its section 1, after Horn's *Relative orientation*) is not to
decompose a fitted matrix at all, but to choose the unit baseline ``b`` and the rotation ``R``
that minimise the weighted sum of squared coplanarity residuals ``t_k = l_k . (b x R r_k)``
(eqs 2-5) over the ray pairs, each weighted by the inverse of its variance.  This module does that by Levenberg-Marquardt steps that keep both
constraints exactly: the baseline moves in the plane tangent to the unit sphere and is
renormalised, and the rotation is multiplied by the rotation of the unit quaternion
``(1, omega/2) / |(1, omega/2)|``.

It also has Horn's own scheme (:func:`horn_relative_orientation`, :func:`horn_iterate`): the
closed-form baseline for a rotation (:func:`baseline_from_rotation`), then joint steps of the
baseline and the rotation with the weights held at the current pose, from the 60 rotations of
:func:`icosahedral_rotations`; and Sampson's weights for pixel noise (:func:`pixel_weights`).
"""
import itertools
from typing import NamedTuple

import numpy as np

from . import _elementwise as ew
from . import _validate as v
from .how_many_solutions import count_positive, in_front
from .degenerate_configurations import eight_point_rank, homography_from_rays, poses_from_homography
from .noisy_essential import eight_point, nearest_essential, nearest_rotation
from .pixels_to_rays import rays_from_pixels
from .scene import rotation_from_quaternion
from .solutions import four_solutions

#: The values of the ``weights`` argument.
WEIGHTS = ("horn", "none")

#: Below this ``D`` (:func:`variance_terms`) a ray pair with small ``t`` counts as lying along the baseline:
#: for unit vectors it is rounding.
ALONG_BASELINE = 1e-30
#: Below this fraction of ``|b x r'|^2 + |b x l|^2`` a ray pair's ``D`` counts as zero where ``|t|`` is near 1:
#: ``D`` is then a difference of terms near 2, and rounding leaves about 1e-16 of it.
CROSSING = 1e-12
NO_WEIGHT = "its coplanarity residual is zero for every rotation, so it cannot be weighted"
PERPENDICULAR = ("its residual |t| = 1 is as large as it can be and does not change to first order as the rays "
                 "turn, so it has no first-order variance and cannot be weighted; under this pose it is a gross outlier")


def _unweighted(D, t, size):
    """The pairs without a weight: those along the baseline and those with l, r' and b mutually perpendicular."""
    along = ~(D > ALONG_BASELINE) & ~(t * t > 0.5)
    perpendicular = ~(D > CROSSING * size) & (t * t > 0.5)
    return along, perpendicular


class Orientation(NamedTuple):
    """The result of :func:`relative_orientation`."""

    b: np.ndarray
    """Unit baseline, (..., 3), in left camera coordinates."""
    R: np.ndarray
    """Rotation, (..., 3, 3), taking right camera coordinates to left ones."""
    residuals: np.ndarray
    """The weighted residuals ``sqrt(w_k) t_k``, (..., n), whose squares sum to the cost."""
    iterations: np.ndarray
    """Levenberg-Marquardt iterations of the fit kept, counting the start and each step taken that did not end the fit, (...)."""
    start: np.ndarray
    """The start the fit kept, (...).  0-3 is one of the four solutions of the eight-point estimate (in the
    order of :func:`horn.four_solutions`), or 0 for Horn's method's pose where the system has rank below 8
    and the homography gives none; 4 or 5 is one of the two poses of the rays' homography (near-planar
    scenes); -1 is a start given as ``b0``, ``R0``."""
    in_front: np.ndarray
    """How many ray pairs the fitted pose puts in front of both cameras (:func:`horn.in_front`), (...)."""


def _coplanarity(l, r, b, R):
    """``t``, ``c = r' x l``, ``d = r' x (l x b)`` and ``r' = R r`` for validated arrays, broadcast together.
    (``d`` is computed as ``(r' . b) l - (r' . l) b``, the same vector, with one cross product fewer.)"""
    b = b[..., None, :]
    rp = ew.matvec(R[..., None, :, :], r)
    t, c = ew.dot(l, ew.cross(b, rp)), ew.cross(rp, l)
    d = ew.dot(rp, b)[..., None] * l - ew.dot(rp, l)[..., None] * b
    shape = np.broadcast_shapes(t.shape + (3,), c.shape, d.shape)
    return t, np.broadcast_to(c, shape), d, rp


def _pose_stacks(l, r, b, R):
    """The stack shape of ray sets and poses, or a ValueError that names them."""
    return v.stacks(("l", l.shape[:-2]), ("r", r.shape[:-2]), ("b", b.shape[:-1]), ("R", R.shape[:-2]))


def coplanarity_terms(l, r, b, R):
    """The residuals ``t = l . (b x r')`` and their derivatives in ``b`` and in a rotation step.

    With ``r' = R r``: ``t`` changes by ``(r' x l) . db`` when ``b`` changes by ``db``, and by
    ``(r' x (l x b)) . omega`` when ``R`` becomes ``(I + [omega]x) R`` to first order.

    Parameters
    ----------
    l, r : array_like, shape (..., n, 3)
        Rays (used as given; :func:`relative_orientation` passes unit rays).
    b : array_like, shape (..., 3)
    R : array_like, shape (..., 3, 3)
        The stack shapes of the rays and of the pose broadcast.

    Returns
    -------
    t : ndarray, shape (..., n)
    c : ndarray, shape (..., n, 3)
        ``dt/db = r' x l``.
    d : ndarray, shape (..., n, 3)
        ``dt/domega = r' x (l x b)``.  All three have the broadcast stack shape.

    Examples
    --------
    >>> s = synthetic_scene(0, 8)
    >>> t, c, d = coplanarity_terms(s.l, s.r, s.b, s.R)
    >>> bool(np.abs(t).max() < 1e-12), c.shape, d.shape
    (True, (8, 3), (8, 3))
    """
    l, r = v.real_array(l, "l", (3,)), v.real_array(r, "r", (3,))
    b, R = v.vectors(b, "b"), v.matrices(R, "R")
    _pose_stacks(l, r, b, R)
    with np.errstate(over="ignore", invalid="ignore"):
        out = _coplanarity(l, r, b, R)[:3]
    return _finite(out, "the coplanarity terms")


def _finite(parts, name):
    """``parts`` if every entry is finite; else a ValueError: products of long rays or baselines overflowed."""
    bad = ~np.isfinite(parts[0]) | np.logical_or.reduce([~np.isfinite(p).all(axis=-1) for p in parts[1:]])
    v.require(bad, f"{name} are too large for float64{{at}}: scale the rays and the baseline to unit length")
    return parts


def horn_weights(l, r, b, R):
    """Weights ``w_k = 1 / var(t_k)`` for equal angular errors in both rays (unit rays, unit ``b``).

    To first order a small error ``dl`` perpendicular to the unit ray ``l`` changes ``t`` by
    ``dl . (b x r')``, and one in ``r'`` by ``dr' . (l x b)``.  With errors of variance
    ``sigma^2`` in each direction perpendicular to its ray, ``var(t) = sigma^2 D`` with
    ``D = |b x r'|^2 + |b x l|^2 - 2 t^2``; the weights are ``1 / D`` (``sigma`` cancels in the fit).
    ``sqrt(w) t`` is then an angle, of the size of the ray errors.

    Parameters
    ----------
    l, r : array_like, shape (..., n, 3)
        Unit rays.
    b : array_like, shape (..., 3)
        Unit baseline.
    R : array_like, shape (..., 3, 3)

    Returns
    -------
    w : ndarray, shape (..., n)

    Notes
    -----
    For unit rays ``D = |b x r' - t l|^2 + |l x b - t r'|^2``, so ``D = 0`` exactly when both rays lie
    along the baseline (``t = 0``), or when ``l``, ``r'`` and ``b`` are mutually perpendicular
    (``|t| = 1``).  In both cases ``t`` is stationary as the rays turn and its first-order variance is
    zero.  The weight is a first-order formula, valid where the ray errors are small against the
    angles that ``D`` measures; near the second configuration it grows without bound while ``|t|``
    is near its largest, so a pair near it is a gross outlier, which least squares does not guard
    against.

    Raises
    ------
    ValueError
        For a ray pair along the baseline (``D`` at most ``1e-30``, which is rounding: rays 1e-15 from it): its residual
        is zero whatever ``R`` is, so it says nothing about the orientation.  For a pair with ``l``,
        ``r'`` and ``b`` mutually perpendicular (``D`` at most ``1e-12`` of ``|b x r'|^2 + |b x l|^2``,
        where it is a difference of terms near 2): its residual is as large as it can be and has no
        first-order variance.  Each message says which.

    Examples
    --------
    >>> l = r = np.array([[0.0, 0.0, 1.0]])
    >>> horn_weights(l, r, [1.0, 0.0, 0.0], np.eye(3))    # D = 1 + 1 - 0
    array([0.5])
    """
    l, r = v.real_array(l, "l", (3,)), v.real_array(r, "r", (3,))
    b, R = v.vectors(b, "b"), v.matrices(R, "R")
    _pose_stacks(l, r, b, R)
    with np.errstate(over="ignore", invalid="ignore"):
        t, c, d, rp = _coplanarity(l, r, b, R)
        D, size = _variance(l, rp, b[..., None, :], t, c, d, gradients=False)
    _finite((D, size[..., None]), "the variance terms")
    along, perpendicular = _unweighted(D, t, size)
    v.require(along, _FAILURES[1])
    v.require(perpendicular, _FAILURES[5])
    return 1 / D


def _member(i, lead):
    """`` (first at stack index (i, j))`` for flat index ``i`` of a stack of shape ``lead``, or ''."""
    return f" (first at stack index {tuple(int(k) for k in np.unravel_index(i, lead))})" if lead else ""


def _tangent(b):
    """Two unit vectors that with the unit ``b`` make a right-handed orthonormal basis."""
    axis = (np.arange(3) == np.argmin(np.abs(b), axis=-1)[..., None]).astype(float)
    u1 = v.unit(ew.cross(b, axis))
    return u1, ew.cross(b, u1)


def _step(b, R, delta):
    """The pose after a step ``delta = (db1, db2, omega)``: both constraints hold exactly."""
    u1, u2 = _tangent(b)
    b_new = v.unit(b + delta[..., 0, None] * u1 + delta[..., 1, None] * u2)
    q = np.concatenate([np.ones(delta.shape[:-1] + (1,)), 0.5 * delta[..., 2:]], axis=-1)
    return b_new, ew.matmul(rotation_from_quaternion(q), R)


def variance_terms(l, r, b, R):
    """``D = |b x r'|^2 + |b x l|^2 - 2 t^2`` (``var(t) / sigma^2``, :func:`horn_weights`) and its derivatives.

    With ``r' = R r``: ``D`` changes by ``gb . db`` when ``b`` changes by ``db`` and by ``gw . omega``
    when ``R`` becomes ``(I + [omega]x) R`` to first order, with
    ``gb = 2 (r' x (b x r') + l x (b x l)) - 4 t (r' x l)`` and
    ``gw = 2 r' x ((b x r') x b) - 4 t (r' x (l x b))``.

    Parameters
    ----------
    l, r : array_like, shape (..., n, 3)
        Unit rays.
    b : array_like, shape (..., 3)
        Unit baseline.
    R : array_like, shape (..., 3, 3)

    Returns
    -------
    D : ndarray, shape (..., n)
    gb, gw : ndarray, shape (..., n, 3)

    Examples
    --------
    >>> D, gb, gw = variance_terms([[0.0, 0.0, 1.0]], [[0.0, 0.0, 1.0]], [1.0, 0.0, 0.0], np.eye(3))
    >>> D, gb + 0.0          # lengthening b along itself raises D = 2 |b|^2 at the rate 4
    (array([2.]), array([[4., 0., 0.]]))
    """
    l, r = v.real_array(l, "l", (3,)), v.real_array(r, "r", (3,))
    b, R = v.vectors(b, "b"), v.matrices(R, "R")
    _pose_stacks(l, r, b, R)
    with np.errstate(over="ignore", invalid="ignore"):
        t, c, d, rp = _coplanarity(l, r, b, R)
        D, _, gb, gw = _variance(l, rp, b[..., None, :], t, c, d)
    return _finite((D, gb, gw), "the variance terms")


def _variance(l, rp, b, t, c, d, gradients=True):
    """``D``, ``|b x r'|^2 + |b x l|^2`` (the terms of ``D`` before ``-2 t^2``) and, with ``gradients``, ``gb`` and ``gw`` of
    :func:`variance_terms`, from the terms of :func:`_coplanarity`.  The gradients are written with dot
    products, ``r' x (b x r') = (r' . r') b - (r' . b) r'`` and ``r' x ((b x r') x b) = (r' . b)(b x r')``."""
    bxr, bxl = ew.cross(b, rp), ew.cross(b, l)
    size = ew.dot(bxr, bxr) + ew.dot(bxl, bxl)
    D = size - 2 * t * t
    if not gradients:
        return D, size
    rb, lb = ew.dot(rp, b)[..., None], ew.dot(l, b)[..., None]
    gb = 2 * ((ew.dot(rp, rp) + ew.dot(l, l))[..., None] * b - rb * rp - lb * l) - 4 * t[..., None] * c
    gw = 2 * rb * bxr - 4 * t[..., None] * d
    return D, size, gb, gw


def _terms(l, r, b, R, weights, jacobian=True):
    """The residuals ``t / sqrt(D)`` (or ``t``) and their Jacobian in ``(db1, db2, omega)``, for (m, n, 3) rays.

    ``t`` and its derivatives are computed once, and ``D`` and its derivatives from them.
    Returns ``(rho, J, code, floor)``: ``code`` is 0 for a member whose pairs all have a weight, else the key of
    :data:`_FAILURES` that says why one has none (:func:`_unweighted`); its residuals are then not used.
    ``floor`` is the rounding level of the member's cost (:func:`_rounding`): each ``t`` is a sum of
    products of unit vectors, so its rounding is a few ``eps``, and ``rho = t / sqrt(D)`` carries that
    over ``sqrt(D)`` and the relative rounding of ``D``, ``eps (|b x r'|^2 + |b x l|^2) / D``, half of it.
    """
    t, c, d, rp = _coplanarity(l, r, b, R)
    J = None
    if jacobian:
        u1, u2 = (u[..., None, :] for u in _tangent(b))
        tangent = lambda g: np.stack([ew.dot(g, u1), ew.dot(g, u2)], -1)
        J = np.concatenate([tangent(c), d], axis=-1)
    if weights == "none":
        return t, J, np.zeros(t.shape[:-1], dtype=int), _rounding(t, 1.0)
    if jacobian:
        D, size, gb, gw = _variance(l, rp, b[..., None, :], t, c, d)
    else:
        D, size = _variance(l, rp, b[..., None, :], t, c, d, gradients=False)
    along, perpendicular = _unweighted(D, t, size)
    code = np.where(perpendicular.any(axis=-1), 5, np.where(along.any(axis=-1), 1, 0))
    D = np.where(along | perpendicular, 1.0, D)
    rho = t / np.sqrt(D)
    if jacobian:   # d(t / sqrt D) = dt / sqrt D - (t / 2) D^(-3/2) dD
        JD = np.concatenate([tangent(gb), gw], axis=-1)
        J = J / np.sqrt(D)[..., None] - (rho / (2 * D))[..., None] * JD
    return rho, J, code, _rounding(rho, 1 / np.sqrt(D) + np.abs(rho) * size / (2 * D))


#: The units of rounding each residual is allowed, relative to the terms it is computed from, in
#: the rounding level of a cost (:func:`_rounding`): a residual is a handful of products and sums.
ROUNDING = 4


def _rounding(residuals, terms):
    """The rounding level of the cost ``sum residuals^2`` of each member, (m,) for (m, ...) residuals:
    ``2 ROUNDING eps sqrt(sum (|residual| terms)^2)``, ``terms`` (broadcasting against ``residuals``)
    the size of what each residual is computed from, so that its rounding is about ``ROUNDING eps
    terms``.  The roundings of the residuals have random signs, so they add as a root sum of
    squares, not as a sum (which is hundreds of times larger than what a float64 cost differs from
    a long double one, measured on 50-point problems).  Two costs closer than this differ by their
    rounding: :func:`_judge` counts a fit whose decrease and predicted decrease are both within it
    as converged."""
    axes = tuple(range(1, np.ndim(residuals)))
    return 2 * ROUNDING * np.finfo(float).eps * np.sqrt(np.sum((np.abs(residuals) * terms) ** 2, axis=axes))


#: Why a fit of one start failed, by the status code :func:`_fit` gives it (0 is success).
_FAILURES = {
    1: "a ray pair lies along the baseline{at}: " + NO_WEIGHT,
    5: "a ray pair has l, r' and b mutually perpendicular{at}: " + PERPENDICULAR,
    6: "a ray pair has D_pix = 0{at}: the epipolar line of each of its rays in the other image is the line at "
       "infinity or undefined, so it has no pixel weight",
    2: "the ray pairs do not fix the orientation{at}: some change of the pose leaves every residual "
       "unchanged to first order",
    3: "no step lowers the cost{at}: the ray pairs may not fix the orientation",
    4: "relative_orientation did not converge in {max_iter} iterations{at}",
}


def _more_damping(members, lam, nu):
    """Nielsen's growth of the damping after a refusal, in place: ``lam`` by ``nu``, which doubles."""
    lam[members] *= nu[members]
    nu[members] *= 2.0


def _judge(a, actual, predicted, cost, floor, size, lam, nu, status, active, ftol, xtol):
    """The Levenberg-Marquardt rule of :func:`_fit` and :func:`_adjust` for the trial steps of members ``a``:
    which to take (the mask returned), the damping's change (``lam`` and ``nu``, in place) and which members
    have settled or are stuck (``status`` and ``active``, in place).  ``actual`` is the decrease of the
    cost (``-inf`` where the trial pose has no cost), ``predicted`` the decrease the linear model
    predicts, ``floor`` the rounding level of the cost (:func:`_rounding`) and ``size`` the step's
    largest component.

    A member has settled when the step is at most ``xtol``, or when the decrease and the predicted
    decrease are both at most ``max(ftol cost, floor)`` in size, whether or not the step lowered the
    cost (as MINPACK's ftol test, which takes ``|actual|``): a step that raises the cost by no more
    than that, where the model predicted no more, leaves nothing to gain that the cost could show,
    and the pose stays where it was.  Within ``floor`` two costs differ only by their rounding, so a
    fit that has reached it ends as converged on every machine, however its last digits fall.  A
    member is stuck (status 3) when the damping passes 1e16 and no step has lowered the cost or
    settled."""
    q = actual / np.where(predicted > 0, predicted, np.inf)
    lower = actual >= 0
    level = np.maximum(ftol * cost, floor)
    settled = (np.abs(actual) <= level) & (predicted <= level) | (size <= xtol)
    take = lower & ((q > 1e-4) | settled)
    t = a[take]
    lam[t] *= np.maximum(1 / 3, 1 - (2 * np.minimum(q[take], 1.0) - 1) ** 3)
    nu[t] = 2.0
    _more_damping(a[~take], lam, nu)
    status[a[settled]] = 0
    active[a[settled]] = False
    stuck = ~take & ~settled & (lam[a] > 1e16)
    status[a[stuck]] = 3
    active[a[stuck]] = False
    return take


def _fit(l, r, b, R, weights, max_iter, ftol, gtol, xtol):
    """Levenberg-Marquardt from each start, on flat (m, n, 3) rays and (m, 3), (m, 3, 3) starts.

    The damping ``lam`` multiplies the diagonal of ``J^T J`` (Marquardt's scaling).  After a step
    that lowers the cost it shrinks by the factor ``max(1/3, 1 - (2 q - 1)^3)``, ``q`` the ratio of
    the actual to the predicted decrease, and after one that does not it grows by ``nu``, which
    doubles at each refusal in a row (Nielsen's schedule: it neither crawls nor oscillates).  A
    member has converged when the cosine between the residuals and every column of ``J`` is at
    most ``gtol`` (the gradient test of MINPACK), when a step changes the cost by a relative
    amount of at most ``ftol`` (or by no more than its rounding), up or down, and predicted no
    more (:func:`_judge`), or when a step is at most ``xtol``.

    Each trial pose's residuals and Jacobian are computed together, so that a step taken needs no
    second evaluation.  Returns ``(b, R, iterations, status)``, status 0 for a fit that converged,
    else a key of :data:`_FAILURES`.  Iterations count the poses whose Jacobian was used: the start
    and each step taken that did not end the fit.
    """
    b, R = b.copy(), R.copy()
    m = b.shape[0]
    lam, nu = np.full(m, 1e-3), np.full(m, 2.0)
    iterations = np.ones(m, dtype=int)
    status = np.full(m, 4)
    rho, J, code, floor = _terms(l, r, b, R, weights)
    status[code != 0] = code[code != 0]
    active = code == 0
    while active.any():
        a = np.flatnonzero(active)
        Ja, rh = J[a], rho[a]
        H = np.matmul(np.swapaxes(Ja, -1, -2), Ja)
        g = np.matmul(np.swapaxes(Ja, -1, -2), rh[..., None])[..., 0]
        diag = np.diagonal(H, axis1=-2, axis2=-1)
        cost = np.sum(rh * rh, axis=-1)
        flat = ~(diag.min(axis=-1) > 0)
        scale = 1 / np.sqrt(np.where(flat[..., None], 1.0, diag))
        flat |= ~(np.linalg.eigvalsh(scale[..., :, None] * H * scale[..., None, :])[..., 0] > 1e-10)
        cosine = np.abs(g * scale).max(axis=-1) / np.sqrt(np.where(cost > 0, cost, 1.0))
        done = ~flat & ((cost == 0) | (cosine <= gtol))
        status[a[flat]], status[a[done]] = 2, 0
        active[a[flat | done]] = False
        keep = ~(flat | done)
        a, H, g, diag, cost = a[keep], H[keep], g[keep], diag[keep], cost[keep]
        if not a.size:
            continue
        A = H + lam[a, None, None] * (diag[..., :, None] * np.eye(5))
        delta = -np.linalg.solve(A, g[..., None])[..., 0]
        predicted = -(2 * np.sum(g * delta, axis=-1) + np.sum(delta * np.matmul(H, delta[..., None])[..., 0], axis=-1))
        bn, Rn = _step(b[a], R[a], delta)
        # the trial pose's residuals and Jacobian together: where the step is taken, the Jacobian is ready
        rho_n, J_n, code_n, floor_n = _terms(l[a], r[a], bn, Rn, weights)
        actual = cost - np.where(code_n == 0, np.sum(rho_n * rho_n, axis=-1), np.inf)
        take = _judge(a, actual, predicted, cost, np.maximum(floor[a], floor_n), np.abs(delta).max(axis=-1),
                      lam, nu, status, active, ftol, xtol)
        t = a[take]
        b[t], R[t], rho[t], J[t], floor[t] = bn[take], Rn[take], rho_n[take], J_n[take], floor_n[take]
        moved = t[active[t]]
        iterations[moved] += 1
        active[moved[iterations[moved] > max_iter]] = False
    return b, R, iterations, status


def _most_in_front(l, r, b, R):
    """Of the four poses with the same cost, ``(b, R)``, ``(-b, R)``, ``(b, F R)`` and ``(-b, F R)`` with
    ``F = 2 b b^T - I`` (eq 28's twist: ``B F = -B``, so ``t`` only changes sign and ``D`` not at
    all), the one that puts the most ray pairs in front of both cameras; ties go to the first."""
    FR = 2 * ew.outer(b, ew.matvec(ew.transpose(R), b)) - R
    bs = np.stack([b, -b, b, -b], axis=1)
    Rs = np.stack([R, R, FR, FR], axis=1)
    k = np.argmax(in_front(l[:, None], r[:, None], bs[:, :, None, :], Rs[:, :, None, :, :]).sum(axis=-1), axis=-1)
    return np.take_along_axis(bs, k[:, None, None], 1)[:, 0], np.take_along_axis(Rs, k[:, None, None, None], 1)[:, 0]


def _starts(l, r):
    """The starts from the closed forms, in six slots.  Slots 0-3: of the four solutions of the
    projected eight-point estimate, each that puts the most ray pairs in front (more than one when
    they tie).  Slots 4 and 5: where the system is close to rank 6 (its seventh singular value at
    most ``NEAR_PLANAR`` times its ninth, or rank 6 or less: a plane, or nearly), the two poses of
    the rays' homography (:func:`horn.homography_from_rays`, :func:`horn.poses_from_homography`).
    Where the system has rank below 8 and the homography gives no poses (a critical surface, say),
    slot 0 holds Horn's method's pose instead (:func:`horn_relative_orientation`, which needs no
    start).  Returns the starts ``b`` (..., 6, 3), ``R`` (..., 6, 3, 3) and the mask (..., 6) of
    the ones to fit; raises, naming the member, where there is none."""
    rank, S = eight_point_rank(l, r)
    low = rank < 8
    b = np.zeros(l.shape[:-2] + (6, 3))
    R = np.broadcast_to(np.eye(3), l.shape[:-2] + (6, 3, 3)).copy()
    tried = np.zeros(l.shape[:-2] + (6,), dtype=bool)
    full = ~low
    if full.any():
        E = nearest_essential(eight_point(l[full], r[full]))
        sol = four_solutions(E)
        counts = count_positive(E, l[full], r[full])
        best = counts.max(axis=-1, keepdims=True)
        none = np.zeros(low.shape, dtype=bool)
        none[full] = best[..., 0] == 0
        v.require(none, "no solution of the eight-point estimate puts any ray pair in front of both "
                        "cameras{at}; give a start b0, R0, or use horn_relative_orientation, which needs none")
        b[full, :4], R[full, :4], tried[full, :4] = sol.b, sol.R, counts == best
    ninth = S[..., 8] if S.shape[-1] > 8 else np.zeros(S.shape[:-1])   # eight pairs: the ninth value is 0
    _fill(tried, b, R, (S[..., 6] <= NEAR_PLANAR * ninth) | (rank <= 6), slice(4, 6), _homography_poses, l, r)
    _fill(tried, b, R, low & ~tried.any(axis=-1), slice(0, 1), _horn_pose, l, r)
    v.require(~tried.any(axis=-1), "the eight-point system has rank below 8, the rays' homography gives no pose "
              "and Horn's method settled from none of its starts{at}: if the rays show no baseline (a pure "
              "rotation), horn.rotation_only fits the rotation; otherwise give a start b0, R0")
    return b, R, tried


def _homography_poses(l, r):
    """The two poses of the rays' homography: unit baselines (m, 2, 3) and rotations (m, 2, 3, 3)."""
    p = poses_from_homography(homography_from_rays(l, r))
    return v.unit(p.t[..., :2, :]), p.R[..., :2, :, :]


def _horn_pose(l, r):
    """Horn's method's pose, as one start: (m, 1, 3) and (m, 1, 3, 3)."""
    fit = horn_relative_orientation(l, r)
    return fit.b[:, None], fit.R[:, None]


def _fill(tried, b, R, where, slots, starts, l, r):
    """Put the starts ``starts(l, r)`` of the members ``where`` into ``slots``, in place.  A member
    for which ``starts`` raises (its rays give no such start) gets none: the members are tried
    together, and one by one only if that raises."""
    if not where.any():
        return
    lw, rw = l[where], r[where]
    try:
        bs, Rs = starts(lw, rw)
        ok = np.ones(len(lw), dtype=bool)
    except ValueError:
        k = slots.stop - slots.start
        bs, Rs, ok = np.zeros((len(lw), k, 3)), np.zeros((len(lw), k, 3, 3)), np.zeros(len(lw), dtype=bool)
        for i in range(len(lw)):
            try:
                bs[i], Rs[i] = (x[0] for x in starts(lw[i:i + 1], rw[i:i + 1]))
                ok[i] = True
            except ValueError:
                pass
    use = np.zeros(where.shape, dtype=bool)
    use[where] = ok
    b[use, slots], R[use, slots], tried[use, slots] = bs[ok], Rs[ok], True


#: Where the eight-point system counts as close to rank 6, and :func:`relative_orientation` also starts from
#: the rays' homography: its seventh singular value at most this many times its ninth.
NEAR_PLANAR = 10.0


def relative_orientation(l, r, b0=None, R0=None, weights="horn", max_iter=200, ftol=1e-10, gtol=1e-10, xtol=1e-10):
    """The least-squares baseline and rotation from ray pairs (Horn's *Relative orientation*).

    Minimises ``sum_k w_k t_k^2`` with ``t_k = l_k . (b x R r_k)`` (eqs 2-5) over unit ``b`` and
    rotations ``R``, for unit rays.  The weights ``w_k = 1 / D_k`` depend on the pose, and they
    are differentiated with it: the cost minimised is exactly ``sum_k t_k^2 / D_k``, the
    residuals being ``t_k / sqrt(D_k)``.  (Holding the weights at the current pose for each
    step, as Horn's paper does, is :func:`horn_relative_orientation`; it comes to rest at another
    pose, and chapter 13 measures how far from this one.)  Each Levenberg-Marquardt iteration solves for a step in the two tangent
    directions of ``b`` and a small rotation ``omega``, and applies it so that ``|b| = 1`` and
    ``R`` stays a rotation exactly (:func:`coplanarity_terms` and :func:`variance_terms` give the
    derivatives).

    Without a start, the fit starts from the closed-form pipeline of :func:`horn.relative_pose`:
    the eight-point estimate, projected onto the essential matrices, and of its four solutions
    (eqs 13 and 24, :func:`horn.four_solutions`) the one that puts the most ray pairs in front of
    both cameras.  Where the system has rank 6 or less, or is close to it (:func:`horn.eight_point_rank`:
    its seventh singular value at most ``NEAR_PLANAR = 10`` times its ninth, as for a plane, exactly or
    nearly, or a very short baseline), it starts also, or on an exact plane only, from the two poses of
    the rays' homography (:func:`horn.homography_from_rays`, :func:`horn.poses_from_homography`;
    ``start`` 4 and 5), since there the eight-point estimate is mostly noise.  Where the system has
    rank below 8 and none of these starts exists (a critical surface, rank 7, or a homography with
    no pose), it starts from :func:`horn_relative_orientation`, which needs no start (``start`` is
    then 0); where that fails too (a pure rotation seen exactly), it raises and says to fit the
    rotation alone (:func:`horn.rotation_only`).  When several tie for the most, as they can with few noisy pairs, the fit is
    run from each.  The cost is the same at four poses, ``(+-b, R)`` and ``(+-b, F R)`` with
    ``F = 2 b b^T - I`` (the twist of eq 28), so each fit ends at the one of the four that puts the
    most pairs in front.  The four solutions of the start are such a four, so the fits from tied
    starts nearly always end at the same pose; fitting from each guards against the rare start that
    falls into another basin.  The fit kept is the one with the most pairs in front, then the lowest
    cost, costs within a relative 1e-9 of each other counting as equal, then the first start (0-3 in the order
    of :func:`horn.four_solutions`, then 4 and 5).  ``start`` and ``in_front`` in the result say which start it kept
    and how many pairs it puts in front.  The minimum found is a local one: with few noisy pairs it can put
    some points behind a camera, and a start from the truth can reach a lower cost.  On a planar scene the cost
    has two nearly equal minima, the two poses of the plane; where both put the pairs in front, the
    one kept is the one of lower cost, which noise (or, on exact rays, rounding) decides, and only
    other information can (chapter 14 measures it; :func:`poses_from_homography` gives both).

    Parameters
    ----------
    l, r : array_like, shape (..., n, 3)
        ``n >= 5`` ray pairs (``n >= 8`` without a start): left in left coordinates, right in right ones.
    b0, R0 : array_like, optional
        A start, shapes (..., 3) and (..., 3, 3); both or neither.  ``R0`` must be a rotation within
        1e-8; the fit starts from the rotation nearest to it, so that its result is one to rounding.  The stack shapes of the rays
        and of the start broadcast, so that several starts can be fitted to one set of rays.
        The start's sign matters: a fit from a given start stays on its side of the four poses of
        equal cost.
    weights : str
        ``"horn"`` (the default): :func:`horn_weights`, the inverse variances of the residuals
        for equal angular errors in the rays; ``"none"``: every residual alike.
    max_iter : int
        Iterations (the start and each step taken that did not end the fit) allowed before a member that has not converged raises.
    ftol : float
        Converged when a step changes the cost by at most this fraction of it, up or down, and the
        linear model predicted no more (MINPACK's test; a step that raised the cost is not taken).
        Below the cost's rounding level the fraction is that level instead: the rounding of each
        residual, ``4 eps`` over ``sqrt(D_k)``, added into the cost as a root sum of squares.  So a fit that has reached
        the rounding floor, where no step can show a lower cost, ends as converged on every machine;
        a test of the package fits 1000 scenes with every BLAS/LAPACK result moved by 1-3 ulps,
        and none raises.
    gtol : float
        Converged when the cosine of the angle between the residual vector and every column of
        the Jacobian is at most this: the cost is stationary to that precision.
    xtol : float
        Converged when the largest component of a step is at most this, in radians.

    Returns
    -------
    Orientation
        ``(b, R, residuals, iterations, start, in_front)``.

    Raises
    ------
    ValueError
        For bad rays (as :func:`horn.eight_point`), fewer than 5 ray pairs (8 without a start), a zero start baseline
        or a start rotation that is not a rotation, a pair along the baseline
        (:func:`horn_weights`), a system that does not fix the pose, or a member that does not
        converge; naming the member.

    Examples
    --------
    >>> s = synthetic_scene(4, 30)
    >>> fit = relative_orientation(s.l, s.r)
    >>> bool(np.allclose(fit.b, s.b / np.linalg.norm(s.b)) and np.allclose(fit.R, s.R))
    True
    >>> bool(np.abs(fit.residuals).max() < 1e-12), int(fit.in_front)
    (True, 30)
    """
    l, r = v.ray_pairs(l, r, 5, "a relative orientation has 5 degrees of freedom and needs at least 5 ray pairs")
    n = l.shape[-2]
    weights = v.option(weights, "weights", WEIGHTS)
    max_iter = v.integer(max_iter, "max_iter", low=1)
    ftol, gtol, xtol = (v.real_number(x, name, low=0.0, low_open=True)
                        for x, name in ((ftol, "ftol"), (gtol, "gtol"), (xtol, "xtol")))
    if (b0 is None) != (R0 is None):
        raise ValueError("give both b0 and R0, or neither")
    l, r = v.unit(l), v.unit(r)
    if b0 is None:
        if n < 8:
            raise ValueError(f"without a start, relative_orientation needs at least 8 ray pairs, got {n}: its starts "
                             f"come from the eight-point estimate; give a start b0, R0 (5 to 7 pairs can have "
                             f"several exact poses, up to 10 for 5 pairs, and a fit ends at one of them)")
        lead = l.shape[:-2]
        b, R, tried = _starts(l, r)
    else:
        b0 = v.unit(v.vectors(b0, "b0", nonzero="a zero baseline has no direction"))
        R0 = nearest_rotation(v.rotations(R0, "R0"))      # a rotation within 1e-8 becomes one to rounding
        lead = v.stacks(("the rays", l.shape[:-2]), ("b0", b0.shape[:-1]), ("R0", R0.shape[:-2]))
        b, R = np.broadcast_to(b0, lead + (3,))[..., None, :], np.broadcast_to(R0, lead + (3, 3))[..., None, :, :]
        tried = np.ones(lead + (1,), dtype=bool)
    k = tried.shape[-1]
    b, R, tried = (np.broadcast_to(x, lead + (k,) + x.shape[len(lead) + 1:]) for x in (b, R, tried))
    l, r = (np.broadcast_to(x[..., None, :, :], lead + (k, n, 3)) for x in (l, r))
    member, which = np.nonzero(tried.reshape(-1, k))
    flat = lambda x: x.reshape((-1, k) + x.shape[len(lead) + 1:])[member, which]
    bf, Rf, its, status = _fit(flat(l), flat(r), flat(b), flat(R), weights, max_iter, ftol, gtol, xtol)
    lf, rf = flat(l), flat(r)
    if b0 is None:
        bf, Rf = _most_in_front(lf, rf, bf, Rf)
    rho = _terms(lf, rf, bf, Rf, weights, jacobian=False)[0]
    front = in_front(lf, rf, bf[:, None, :], Rf[:, None, :, :]).sum(axis=-1)
    # Per member, the best fit: converged, the most pairs in front, then the lowest cost, then the first.
    cost = np.sum(rho * rho, axis=-1)
    ok = (status == 0)
    most = np.full(member.max() + 1 if member.size else 0, -1)
    np.maximum.at(most, member[ok], front[ok])
    lowest = np.full(most.shape, np.inf)
    top = ok & (front == most[member])
    np.minimum.at(lowest, member[top], cost[top])
    higher = ~(cost <= lowest[member] * (1 + 1e-9))        # costs within 1e-9 of each other count as equal
    rank = np.lexsort((which, higher, -front, ~ok, member))
    first = rank[np.r_[True, member[rank][1:] != member[rank][:-1]]]
    failed = status[first] != 0
    if failed.any():
        code = int(status[first][failed][0])
        bad = np.zeros(int(np.prod(lead)), dtype=bool)
        bad[member[first][failed]] = True
        raise ValueError(_FAILURES[code].format(at=v.at(bad.reshape(lead)), max_iter=max_iter))
    pick = lambda x: x[first].reshape(lead + x.shape[1:])
    start = np.where(b0 is None, which[first], -1).reshape(lead)
    return Orientation(pick(bf), pick(Rf), pick(rho), pick(its), start, pick(front))


# Horn's own scheme -------------------------------------------------------------------------------

#: The values of the ``weights`` argument of :func:`horn_relative_orientation`.
HORN_WEIGHTS = ("angles", "pixels", "none")


def icosahedral_rotations():
    """The 60 rotations of the icosahedron, a fixed set spread evenly over all rotations.

    They are the rotations of the 120 unit quaternions of the 600-cell, ``q`` and ``-q`` giving the
    same rotation: the eight ``(+-1, 0, 0, 0)`` and their permutations, the sixteen
    ``(+-1, +-1, +-1, +-1) / 2``, and the 96 even permutations of ``(+-phi, +-1, +-1/phi, 0) / 2`` with
    ``phi`` the golden ratio.  Every rotation is within 44.5 degrees of one of them (:func:`horn.rotation_error`).

    Returns
    -------
    ndarray, shape (60, 3, 3)
        In a fixed order, the identity first.

    Examples
    --------
    >>> Rs = icosahedral_rotations()
    >>> Rs.shape, bool(np.allclose(Rs[0], np.eye(3)))
    ((60, 3, 3), True)
    """
    phi = (1 + 5 ** 0.5) / 2
    signs = lambda k: np.array(list(itertools.product((1.0, -1.0), repeat=k)))
    even = [p for p in itertools.permutations(range(4))
            if sum(p[i] > p[j] for i in range(4) for j in range(i + 1, 4)) % 2 == 0]
    q = [np.eye(4)[k] * s for k in range(4) for s in (1.0, -1.0)]
    q += list(signs(4) / 2)
    for s in signs(3):
        u = np.array([phi, 1.0, 1 / phi, 0.0]) * np.append(s, 1.0) / 2
        for p in even:
            w = np.zeros(4)
            w[list(p)] = u
            q.append(w)
    q = np.array(q)
    lead = q[np.arange(len(q)), np.argmax(np.abs(q) > 0, axis=1)]
    q = q[lead > 0]
    return rotation_from_quaternion(q)


def _pixel_variance(l, rp, b, R):
    """``D_pix = l_z^2 |P (b x r')|^2 + r_z^2 |P R^T (l x b)|^2`` with ``P = diag(1, 1, 0)``, for unit rays."""
    bxr = ew.cross(b, rp)
    e = ew.matvec(ew.transpose(R)[..., None, :, :], ew.cross(l, b))
    r_z = ew.matvec(ew.transpose(R)[..., None, :, :], rp)[..., 2]
    return (l[..., 2] ** 2 * (bxr[..., 0] ** 2 + bxr[..., 1] ** 2)
            + r_z ** 2 * (e[..., 0] ** 2 + e[..., 1] ** 2))


def _in_image(l, r):
    """A ValueError unless every ray has ``z > 0``: only those come from pixels."""
    for x, name in ((l, "l"), (r, "r")):
        v.require(~(x[..., 2] > 0).all(axis=-1), f"pixel weights need rays in front of the image plane (z > 0), "
                                                  f"and a ray of {name} has z <= 0{{at}}")


def pixel_weights(l, r, b, R):
    """Sampson's weights: ``w_k t_k^2`` is the squared residual of the rays with unit z over its variance.

    For equal, independent errors in the pixels of both images.  A pixel error ``dp`` moves the ray
    with unit z, ``l / l_z``, by ``K^-1 dp``: within the image plane, by ``dp / f`` for equal focal
    lengths ``f`` and zero skew.  To first order the residual of those rays,
    ``l^T E r / (l_z r_z)`` with ``E = B R`` (eq 5), then has the variance ``(sigma / f)^2`` times
    ``|P E r|^2 / r_z^2 + |P E^T l|^2 / l_z^2``, ``P = diag(1, 1, 0)``, and its square divided by that
    variance is Sampson's first-order squared distance to the epipolar constraint over
    ``sigma^2``.  For unit rays the same ratio is ``t^2 / D_pix`` with ``t = l . (b x R r)`` and

    ``D_pix = l_z^2 |P (b x R r)|^2 + r_z^2 |P R^T (l x b)|^2``,

    so the weights are ``1 / D_pix``, and ``sqrt(w) t`` times ``f`` is Sampson's distance in pixels.
    (``1 / D_pix`` is not the inverse variance of the unit rays' ``t`` itself, except where ``t = 0``:
    the lengths of the unit rays change with the pixels too.)

    Parameters
    ----------
    l, r : array_like, shape (..., n, 3)
        Unit rays in front of their cameras (``z > 0``), each in its own camera's coordinates.
    b : array_like, shape (..., 3)
        Unit baseline.
    R : array_like, shape (..., 3, 3)

    Returns
    -------
    w : ndarray, shape (..., n)

    Raises
    ------
    ValueError
        For a ray with ``z <= 0``, which no pixel gives, or a pair with ``D_pix = 0`` (at most 1e-30):
        the epipolar line of each of its rays in the other image is the line at infinity or undefined.

    Examples
    --------
    >>> l = r = np.array([[0.0, 0.0, 1.0]])
    >>> pixel_weights(l, r, [1.0, 0.0, 0.0], np.eye(3))    # D_pix = 1 + 1: the same as horn_weights here
    array([0.5])
    """
    l, r = v.real_array(l, "l", (3,)), v.real_array(r, "r", (3,))
    b, R = v.vectors(b, "b"), v.matrices(R, "R")
    _pose_stacks(l, r, b, R)
    _in_image(l, r)
    with np.errstate(over="ignore", invalid="ignore"):
        rp = ew.matvec(R[..., None, :, :], r)
        D = _pixel_variance(l, rp, b[..., None, :], R)
    _finite((D,), "the variance terms")
    v.require(~(D > ALONG_BASELINE), _FAILURES[6])
    return 1 / D


def baseline_from_rotation(l, r, R, weights=None):
    """The unit baseline that minimises ``sum_k w_k t_k^2`` for a given rotation, in closed form.

    ``t_k = l_k . (b x R r_k) = b . c_k`` with ``c_k = R r_k x l_k``, so with the weights held fixed
    the cost is ``b^T Z b`` with ``Z = sum_k w_k c_k c_k^T``, and over unit ``b`` it is least at the unit
    eigenvector of ``Z``'s smallest eigenvalue, which is the cost there (Horn's *Relative orientation*).  Its sign is
    not fixed by the cost; the one returned puts more pairs in front of both cameras
    (:func:`horn.in_front`), and on a tie has its largest component positive.

    Parameters
    ----------
    l, r : array_like, shape (..., n, 3)
        Ray pairs, ``n >= 2``.
    R : array_like, shape (..., 3, 3)
        Rotation.
    weights : array_like, shape (..., n), optional
        Non-negative weights held fixed; default all 1.

    Returns
    -------
    b : ndarray, shape (..., 3)
    cost : ndarray, shape (...)
        The smallest eigenvalue, ``sum_k w_k t_k^2`` at ``b``.

    Raises
    ------
    ValueError
        For bad rays or rotations, negative weights, or a ``Z`` whose two smallest eigenvalues are
        at most 1e-12 times its largest, where the baseline is not determined.

    Examples
    --------
    >>> s = synthetic_scene(4, 20)
    >>> b, cost = baseline_from_rotation(s.l, s.r, s.R)
    >>> bool(np.allclose(b, s.b)), bool(cost < 1e-20)
    (True, True)
    """
    l, r = v.ray_sets(l, "l"), v.ray_sets(r, "r")
    R = v.rotations(R, "R")
    lead = v.stacks(("l", l.shape[:-2]), ("r", r.shape[:-2]), ("R", R.shape[:-2]))
    n = np.broadcast_shapes(l.shape[-2:], r.shape[-2:])[0]
    if weights is None:
        w = np.ones(n)
    else:
        w = v.real_array(weights, "weights", ())
        v.require(w < 0, "weights must not be negative{at}")
    l, r = v.unit(l), v.unit(r)
    c = ew.cross(ew.matvec(R[..., None, :, :], r), l)
    C = np.einsum("...k,...ki,...kj->...ij", w, c, c)
    values, vectors = np.linalg.eigh(C)
    v.require(~(values[..., 1] > 1e-12 * values[..., 2]), "the baseline is not determined by these rays for "
                                                           "this rotation{at}: two eigenvalues of Z are zero")
    b = vectors[..., 0]
    k = np.argmax(np.abs(b), axis=-1)[..., None]
    b = b * np.sign(np.take_along_axis(b, k, -1))
    ahead = in_front(l, r, b[..., None, :], R[..., None, :, :]).sum(axis=-1)
    behind = in_front(l, r, -b[..., None, :], R[..., None, :, :]).sum(axis=-1)
    return np.where((behind > ahead)[..., None], -b, b), values[..., 0]


def _horn_weights(l, rp, b, R, t, c, d, weights):
    """``(w, code)`` at the current pose for Horn's scheme: the weights to hold for a step, and the failure
    code (:data:`_FAILURES`) of each member, 0 where every pair has a weight."""
    if weights == "none":
        return np.ones(t.shape), np.zeros(t.shape[:-1], dtype=int)
    if weights == "angles":
        D, size = _variance(l, rp, b[..., None, :], t, c, d, gradients=False)
        along, perpendicular = _unweighted(D, t, size)
    else:
        D = _pixel_variance(l, rp, b[..., None, :], R)
        none = ~(D > ALONG_BASELINE)
        return 1 / np.where(none, 1.0, D), np.where(none.any(axis=-1), 6, 0)
    code = np.where(perpendicular.any(axis=-1), 5, np.where(along.any(axis=-1), 1, 0))
    return 1 / np.where(along | perpendicular, 1.0, D), code


def _horn_fit(l, r, b, R, weights, max_iter, xtol):
    """Horn's iteration from each start, on flat (m, n, 3) rays and (m, 3), (m, 3, 3) starts.

    Each iteration holds the weights at the current pose and solves Horn's linear system of
    :func:`horn_iterate` for the step ``(db, omega)`` and the multiplier ``mu``.  Then ``b <- (b + db) / |b + db|`` and ``R <- M(1, omega/2) R / (1 + |omega|^2/4)``.
    A member has settled when the largest component of a step is at most ``xtol``.

    Returns ``(b, R, iterations, status)`` as :func:`_fit`: status 0 for settled, else a key of :data:`_FAILURES`.
    """
    b, R = b.copy(), R.copy()
    m = b.shape[0]
    iterations = np.zeros(m, dtype=int)
    status = np.full(m, 4)
    a = np.arange(m)
    while a.size:
        t, c, d, rp = _coplanarity(l[a], r[a], b[a], R[a])
        w, code = _horn_weights(l[a], rp, b[a], R[a], t, c, d, weights)
        iterations[a] += 1
        status[a[code != 0]] = code[code != 0]
        wc, wd = w[..., None] * c, w[..., None] * d
        A = np.zeros((a.size, 7, 7))
        A[:, :3, :3] = np.matmul(np.swapaxes(wc, -1, -2), c)
        A[:, :3, 3:6] = np.matmul(np.swapaxes(wc, -1, -2), d)
        A[:, 3:6, :3] = np.swapaxes(A[:, :3, 3:6], -1, -2)
        A[:, 3:6, 3:6] = np.matmul(np.swapaxes(wd, -1, -2), d)
        A[:, :3, 6] = A[:, 6, :3] = b[a]
        rhs = np.zeros((a.size, 7))
        rhs[:, :3] = -np.sum(t[..., None] * wc, axis=-2)
        rhs[:, 3:6] = -np.sum(t[..., None] * wd, axis=-2)
        diag = np.diagonal(A, axis1=-2, axis2=-1)[..., :6]
        S = np.ones((a.size, 7))
        S[:, :6] = 1 / np.sqrt(np.where(diag > 0, diag, 1.0))     # Jacobi scaling of the six unknowns
        A, rhs = S[:, :, None] * A * S[:, None, :], S * rhs
        singular = (code == 0) & ~(diag.min(axis=-1) > 0)
        singular[~singular] = ~(np.linalg.cond(A[~singular]) < 1e12)
        status[a[singular & (code == 0)]] = 2
        go = (code == 0) & ~singular
        x = np.zeros((a.size, 7))
        x[go] = S[go] * np.linalg.solve(A[go], rhs[go][..., None])[..., 0]
        db, omega = x[:, :3], x[:, 3:6]
        q = np.concatenate([np.ones((a.size, 1)), 0.5 * omega], axis=-1)
        b_new = v.unit(b[a] + db)
        R_new = ew.matmul(rotation_from_quaternion(q), R[a])
        b[a[go]], R[a[go]] = b_new[go], R_new[go]
        settled = go & (np.abs(x[:, :6]).max(axis=-1) <= xtol)
        status[a[settled]] = 0
        a = a[go & ~settled & (iterations[a] < max_iter)]
    return b, R, iterations, status


class HornIteration(NamedTuple):
    """The result of :func:`horn_iterate`."""

    b: np.ndarray
    """Unit baseline where the iteration stopped, (..., 3)."""
    R: np.ndarray
    """Rotation where it stopped, (..., 3, 3)."""
    iterations: np.ndarray
    """Steps taken, (...)."""
    settled: np.ndarray
    """Whether a step of at most ``xtol`` was reached within ``max_iter`` steps, (...)."""


def horn_iterate(l, r, b0, R0, weights="angles", max_iter=100, xtol=1e-10):
    """Horn's iteration from one start, with the weights held at the current pose for each step.

    Each step computes the weights at the current pose, holds them, and solves Horn's linear system
    for the baseline step ``db`` (with ``b . db = 0``, by a Lagrange multiplier ``mu``) and the
    rotation step ``omega`` that minimise ``sum_k w_k (t_k + c_k . db + d_k . omega)^2``, with
    ``c_k = r'_k x l_k`` and ``d_k = r'_k x (l_k x b)`` the derivatives of ``t_k``
    (:func:`coplanarity_terms`).  With ``h_k = (c_k, d_k)`` and ``x = (db, omega)``, six numbers each,
    its seven linear equations are::

        sum_k w_k (t_k + h_k . x) h_k + mu (b, 0) = 0
        b . db = 0

    Then ``b <- (b + db) / |b + db|`` and ``R`` is
    turned by the unit quaternion ``(1, omega/2)`` normalised.  The iteration stops where a step's
    largest component is at most ``xtol``; it need not get there (``settled``).

    Parameters
    ----------
    l, r : array_like, shape (..., n, 3)
        ``n >= 5`` ray pairs.
    b0 : array_like, shape (..., 3)
        Start baseline, not zero.
    R0 : array_like, shape (..., 3, 3)
        Start rotation, a rotation within 1e-8.  The stack shapes of the rays and the start broadcast.
    weights : str
        ``"angles"``, ``"pixels"`` or ``"none"``, as :func:`horn_relative_orientation`.
    max_iter : int
        Steps allowed.
    xtol : float
        Settled when the largest component of a step (radians) is at most this.

    Returns
    -------
    HornIteration
        ``(b, R, iterations, settled)``.

    Raises
    ------
    ValueError
        For bad input, or a member where a pair has no weight or the linear system is singular
        (the pairs do not fix the pose), naming the member.  Not settling is not an error: see ``settled``.

    Examples
    --------
    >>> s = synthetic_scene(4, 30)
    >>> it = horn_iterate(s.l, s.r, s.b + [0.05, 0.0, 0.0], s.R)
    >>> bool(it.settled), bool(np.allclose(it.b, s.b / np.linalg.norm(s.b)) and np.allclose(it.R, s.R))
    (True, True)
    """
    l, r, weights, max_iter, xtol = _horn_input(l, r, weights, max_iter, xtol)
    b0 = v.unit(v.vectors(b0, "b0", nonzero="a zero baseline has no direction"))
    R0 = nearest_rotation(v.rotations(R0, "R0"))
    lead = v.stacks(("the rays", l.shape[:-2]), ("b0", b0.shape[:-1]), ("R0", R0.shape[:-2]))
    n = l.shape[-2]
    flat = lambda x, tail: np.broadcast_to(x, lead + tail).reshape((-1,) + tail)
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
        b, R, its, status = _horn_fit(flat(l, (n, 3)), flat(r, (n, 3)), flat(b0, (3,)), flat(R0, (3, 3)),
                                      weights, max_iter, xtol)
    bad = (status != 0) & (status != 4)
    if bad.any():
        code = int(status[bad][0])
        raise ValueError(_FAILURES[code].format(at=v.at(bad.reshape(lead)), max_iter=max_iter))
    shape = lambda x: x.reshape(lead + x.shape[1:])
    return HornIteration(shape(b), shape(R), shape(its), shape(status == 0))


def _horn_input(l, r, weights, max_iter, xtol):
    """The validated unit rays and options of :func:`horn_iterate` and :func:`horn_relative_orientation`."""
    l, r = v.ray_pairs(l, r, 5, "a relative orientation has 5 degrees of freedom and needs at least 5 ray pairs")
    n = l.shape[-2]
    weights = v.option(weights, "weights", HORN_WEIGHTS)
    max_iter = v.integer(max_iter, "max_iter", low=1)
    xtol = v.real_number(xtol, "xtol", low=0.0, low_open=True)
    l, r = v.unit(l), v.unit(r)
    if weights == "pixels":
        _in_image(l, r)
    return l, r, weights, max_iter, xtol


def _weighted_residuals(l, r, b, R, weights):
    """``t / sqrt(D)`` at the pose, for the weights of :func:`horn_relative_orientation`, and the failure code."""
    t, c, d, rp = _coplanarity(l, r, b, R)
    w, code = _horn_weights(l, rp, b, R, t, c, d, weights)
    return t * np.sqrt(w), code


def horn_relative_orientation(l, r, R0=None, starts=None, weights="angles", max_iter=100, xtol=1e-10):
    """Horn's iterative relative orientation, with weights held fixed for each step, from no initial guess.

    The scheme of Horn's *Relative orientation*: for a rotation the best unit baseline is found in
    closed form (:func:`baseline_from_rotation`); then each iteration computes the weights at the
    current pose, holds them, and solves one linear system for a baseline step ``db`` with
    ``b . db = 0`` and a rotation step ``omega`` that minimise ``sum_k w_k (t_k + c_k . db + d_k . omega)^2``
    (``c_k = r'_k x l_k`` and ``d_k = r'_k x (l_k x b)``, the derivatives of ``t_k``, :func:`coplanarity_terms`);
    the baseline is renormalised and the rotation turned by the unit quaternion ``(1, omega/2)`` normalised.
    It stops when the largest component of a step is at most ``xtol``.

    Where it stops, ``sum_k w_k t_k grad t_k = 0`` with the weights of that pose: in general not a
    stationary point of ``sum_k t_k^2 / D_k``, which :func:`relative_orientation` minimises.

    Without ``R0`` the iteration runs from each rotation of ``starts`` (by default the 60 of
    :func:`icosahedral_rotations`, every rotation within 44.5 degrees of one), each with its
    closed-form baseline for equal weights (:func:`baseline_from_rotation`).  Of the starts that
    settle it keeps the lowest cost ``sum_k w_k t_k^2`` (costs within a relative 1e-9 of each other
    count as equal, and then the one with the most pairs in front, then the first start), and of
    that pose's four of equal cost, ``(+-b, R)`` and ``(+-b, F R)`` with ``F`` eq 28's half-turn, the
    one that puts the most pairs in front of both cameras.

    Parameters
    ----------
    l, r : array_like, shape (..., n, 3)
        ``n >= 5`` ray pairs: left in left coordinates, right in right ones.
    R0 : array_like, shape (..., 3, 3), optional
        A start rotation (a rotation within 1e-8); the iteration then runs from it alone, and the
        pose it settles at is returned as it is, without choosing among the four of equal cost.
    starts : array_like, optional
        The ``k >= 1`` start rotations used without ``R0``, shape ``(k, 3, 3)``; default :func:`icosahedral_rotations`.
    weights : str
        ``"angles"`` (the default): :func:`horn_weights`, equal angular errors across unit rays;
        ``"pixels"``: :func:`pixel_weights`, equal errors in the pixels of both images, equal focal
        lengths and zero skew (Sampson's weighting); ``"none"``: every residual alike.
    max_iter : int
        Iterations allowed to each start; a start that has not settled by then is not kept.
    xtol : float
        Settled when the largest component of a step (radians) is at most this.

    Returns
    -------
    Orientation
        ``(b, R, residuals, iterations, start, in_front)``: ``residuals`` are ``sqrt(w_k) t_k``,
        ``iterations`` those of the start kept, ``start`` its index in ``starts`` (-1 for ``R0``).

    Raises
    ------
    ValueError
        For bad rays, fewer than 5 pairs, a bad start or option, or a member where no start
        settled; naming the member.

    Examples
    --------
    >>> s = synthetic_scene(4, 30)
    >>> fit = horn_relative_orientation(s.l, s.r)
    >>> bool(np.allclose(fit.b, s.b / np.linalg.norm(s.b)) and np.allclose(fit.R, s.R))
    True
    >>> int(fit.in_front)
    30
    """
    l, r, weights, max_iter, xtol = _horn_input(l, r, weights, max_iter, xtol)
    n = l.shape[-2]
    if R0 is not None:
        if starts is not None:
            raise ValueError("give R0 or starts, not both")
        R0 = nearest_rotation(v.rotations(R0, "R0"))
        lead = v.stacks(("the rays", l.shape[:-2]), ("R0", R0.shape[:-2]))
        Rs = np.broadcast_to(R0, lead + (3, 3))[..., None, :, :]
    else:
        S = icosahedral_rotations() if starts is None else nearest_rotation(v.rotations(starts, "starts"))
        if S.ndim != 3 or S.shape[0] == 0:
            raise ValueError(f"starts must have shape (k, 3, 3) with k >= 1, got {S.shape}")
        lead = l.shape[:-2]
        Rs = np.broadcast_to(S, lead + S.shape)
    k = Rs.shape[-3]
    l, r = (np.broadcast_to(x[..., None, :, :], lead + (k, n, 3)).reshape(-1, n, 3) for x in (l, r))
    Rf = Rs.reshape(-1, 3, 3)
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
        b_start = baseline_from_rotation(l, r, Rf)[0]
        bf, Rf, its, status = _horn_fit(l, r, b_start, Rf, weights, max_iter, xtol)
        if R0 is None:
            bf, Rf = _most_in_front(l, r, bf, Rf)
        rho, code = _weighted_residuals(l, r, bf, Rf, weights)
    status = np.where((status == 0) & (code != 0), code, status)
    front = in_front(l, r, bf[:, None, :], Rf[:, None, :, :]).sum(axis=-1)
    m = l.shape[0] // k
    ok = (status == 0).reshape(m, k)
    cost = np.where(ok, np.sum(rho * rho, axis=-1).reshape(m, k), np.inf)
    lowest = cost.min(axis=-1, keepdims=True)
    near = ok & (cost <= lowest * (1 + 1e-9))
    score = np.where(near, front.reshape(m, k), -1)
    first = np.argmax(score, axis=-1)                      # the most in front among the lowest; ties to the first
    failed = ~ok.any(axis=-1)
    if failed.any():
        codes = status.reshape(m, k)[np.flatnonzero(failed)[0]]
        other = codes[codes != 4]
        why = (f"; from some, {_FAILURES[int(other[0])].format(at='', max_iter=max_iter)}" if other.size else "")
        raise ValueError(f"Horn's iteration settled from none of the {k} starts in {max_iter} iterations"
                         f"{v.at(failed.reshape(lead))}{why}; allow more iterations (max_iter), fit the "
                         f"exact cost with relative_orientation, or, if the scene may be planar, decompose its "
                         f"homography with poses_from_homography; if the rays may show no baseline (a pure "
                         f"rotation), rotation_only fits the rotation")
    idx = np.arange(m) * k + first
    pick = lambda x: x[idx].reshape(lead + x.shape[1:])
    start = np.where(R0 is None, first, -1).reshape(lead)
    return Orientation(pick(bf), pick(Rf), pick(rho), pick(its), start, pick(front))


# Two-view bundle adjustment ----------------------------------------------------------------------

class Adjustment(NamedTuple):
    """The result of :func:`bundle_adjust`."""

    b: np.ndarray
    """Unit baseline, (..., 3), in left camera coordinates."""
    R: np.ndarray
    """Rotation, (..., 3, 3), taking right camera coordinates to left ones."""
    points: np.ndarray
    """The points, (..., n, 3), in left camera coordinates, on the scale of the unit baseline."""
    residuals: np.ndarray
    """The reprojection errors in pixels, (..., n, 4), ``(u, v)`` in the left image and then in the right one."""
    iterations: np.ndarray
    """Levenberg-Marquardt iterations, counting the start and each step taken that did not end the fit, (...)."""


#: Why bundle adjustment of a member failed, by status code (0 is success).
_BA_FAILURES = {
    2: "the normal equations are singular{at}: the pixels do not fix the pose and the points",
    3: "no step lowers the reprojection error{at}: the pixels may not fix the pose and the points",
    4: "bundle_adjust did not converge in {max_iter} iterations{at}",
    5: "a point lies in the plane z = 0 of a camera{at}, where it has no pixel: the start is too far from the pose",
}


def _projection(x, K):
    """Pixels of points ``x`` (..., n, 3) in a camera ``K`` (..., 3, 3), and the derivative (..., n, 2, 3)
    of each pixel in its point: ``(1/z) [[fx, s, -(u - cx)], [0, fy, -(v - cy)]]``."""
    fx, s, cx = K[..., None, 0, 0], K[..., None, 0, 1], K[..., None, 0, 2]
    fy, cy = K[..., None, 1, 1], K[..., None, 1, 2]
    z = x[..., 2]
    du, dv = (fx * x[..., 0] + s * x[..., 1]) / z, fy * x[..., 1] / z
    zero = np.zeros_like(z)
    J = np.stack([np.stack([fx / z + zero, s / z + zero, -du / z], -1),
                  np.stack([zero, fy / z + zero, -dv / z], -1)], -2)
    return np.stack([du + cx, dv + cy], -1), J


def _reprojection(p_l, p_r, K_l, K_r, b, R, X, jacobian=True):
    """Reprojection errors (m, n, 4) and, with ``jacobian``, their derivatives: in the points (m, n, 4, 3)
    and in the pose step ``(db1, db2, omega)`` (m, n, 4, 5; the left rows are zero).  A right point is
    ``x_r = R^T (X - b)``; it changes by ``R^T dX``, by ``-R^T db`` and, when ``R`` becomes
    ``(I + [omega]x) R``, by ``R^T [X - b]x omega`` (chapter 13 derives it)."""
    Rt = ew.transpose(R)[..., None, :, :]
    Xb = X - b[..., None, :]
    x_r = ew.matvec(Rt, Xb)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        q_l, A_l = _projection(X, K_l)
        q_r, A_r = _projection(x_r, K_r)
    e = np.concatenate([q_l - p_l, q_r - p_r], -1)
    bad = ~(X[..., 2] != 0) | ~(x_r[..., 2] != 0) | ~np.isfinite(e).all(-1)
    if not jacobian:
        return e, None, None, bad.any(-1)
    u1, u2 = _tangent(b)
    # d x_r / d(db1, db2, omega) = [-R^T u1, -R^T u2, R^T [X - b]x], (m, n, 3, 5)
    P = np.concatenate([-ew.matvec(Rt[..., 0, :, :], u1)[..., None, :, None] + 0 * Xb[..., None],
                        -ew.matvec(Rt[..., 0, :, :], u2)[..., None, :, None] + 0 * Xb[..., None],
                        np.matmul(Rt, ew.skew(Xb))], -1)
    A_rRt = np.matmul(A_r, Rt)
    JX = np.concatenate([A_l, A_rRt], -2)
    Jp = np.concatenate([np.zeros(A_r.shape[:-1] + (5,)), np.matmul(A_r, P)], -2)
    return e, JX, Jp, bad.any(-1)


def _positive_definite(V):
    """Whether each symmetric 3x3 block of ``V`` (..., 3, 3) is positive definite beyond rounding, by
    Sylvester's criterion on ``V`` scaled to a unit diagonal: its diagonal positive, its leading 2x2
    minor ``1 - a^2`` positive and its determinant above 1e-14 (for a positive definite block the
    scaled determinant is at most the smallest scaled eigenvalue times 9/4).  Elementwise
    arithmetic only, so that the answer does not depend on the machine's LAPACK."""
    d = np.diagonal(V, 0, -2, -1)
    with np.errstate(divide="ignore", invalid="ignore"):
        s = 1 / np.sqrt(d)
        a, b, c = V[..., 0, 1] * s[..., 0] * s[..., 1], V[..., 0, 2] * s[..., 0] * s[..., 2], V[..., 1, 2] * s[..., 1] * s[..., 2]
        det = 1 + 2 * a * b * c - a * a - b * b - c * c
    return (d > 0).all(-1) & (a * a < 1) & (det > 1e-14)


def _normal_step(e, JX, Jp, lam):
    """The damped Gauss-Newton step of the pose and of every point, the points eliminated.

    With ``U = sum Jp^T Jp``, ``W_k = Jp_k^T JX_k``, ``V_k = JX_k^T JX_k`` and the gradients
    ``g_p = sum Jp^T e``, ``g_k = JX_k^T e_k``, each diagonal raised by the factor ``1 + lam``
    (Marquardt), the pose step solves ``(U - sum W_k V_k^-1 W_k^T) dp = -(g_p - sum W_k V_k^-1 g_k)``
    (the Schur complement of the 3x3 blocks ``V_k``), and then ``dX_k = -V_k^-1 (g_k + W_k^T dp)``.
    Returns ``(dp, dX, g_p, g_X, dU, dV, singular, broken)``, ``dU`` and ``dV`` the undamped diagonals,
    ``singular`` where the damped system is not positive definite beyond rounding or not finite,
    ``broken`` where it is not finite."""
    JXt, Jpt = np.swapaxes(JX, -1, -2), np.swapaxes(Jp, -1, -2)
    U = np.matmul(Jpt, Jp).sum(-3)
    W = np.matmul(Jpt, JX)
    V = np.matmul(JXt, JX)
    g_p = np.matmul(Jpt, e[..., None]).sum(-3)[..., 0]
    g_X = np.matmul(JXt, e[..., None])[..., 0]
    dU, dV = np.diagonal(U, 0, -2, -1), np.diagonal(V, 0, -2, -1)
    Ud = U + lam[:, None, None] * (dU[..., :, None] * np.eye(5))
    Vd = V + lam[:, None, None, None] * (dV[..., :, None] * np.eye(3))
    finite = lambda x, axes: np.isfinite(x).all(axis=axes)
    broken = ~(finite(Ud, (-2, -1)) & finite(Vd, (-3, -2, -1)) & finite(W, (-3, -2, -1))
               & finite(g_p, -1) & finite(g_X, (-2, -1)))
    singular = broken.copy()
    singular |= ~_positive_definite(np.where(singular[:, None, None, None], np.eye(3), Vd)).all(-1)
    Vd = np.where(singular[:, None, None, None], np.eye(3), Vd)
    Y = np.linalg.solve(Vd, np.concatenate([np.swapaxes(W, -1, -2), g_X[..., None]], -1))  # V^-1 [W^T, g]
    S = Ud - np.matmul(W, Y[..., :5]).sum(-3)
    rhs = g_p - np.matmul(W, Y[..., 5:]).sum(-3)[..., 0]
    singular |= ~(finite(S, (-2, -1)) & (np.diagonal(S, 0, -2, -1) > 0).all(-1))
    S = np.where(singular[:, None, None], np.eye(5), S)
    scale = 1 / np.sqrt(np.diagonal(S, 0, -2, -1))
    singular |= ~(np.linalg.eigvalsh(scale[..., :, None] * S * scale[..., None, :])[..., 0] > 1e-14)
    S = np.where(singular[:, None, None], np.eye(5), S)
    dp = -np.linalg.solve(S, rhs[..., None])[..., 0]
    dX = -Y[..., 5] - np.matmul(Y[..., :5], dp[:, None, :, None])[..., 0]
    return dp, dX, g_p, g_X, dU, dV, singular, broken


def _triangulate(l, r, b, R):
    """The midpoints of the shortest segments between the left rays and the right rays ``b + mu R r``,
    in left coordinates; NaN where the two rays are parallel."""
    rp = ew.matvec(R[..., None, :, :], r)
    bb = b[..., None, :]
    ll, lr, rr, lb, rb = ew.dot(l, l), ew.dot(l, rp), ew.dot(rp, rp), ew.dot(l, bb), ew.dot(rp, bb)
    with np.errstate(divide="ignore", invalid="ignore"):
        det = lr * lr - ll * rr
        lam, mu = (lr * rb - rr * lb) / det, (ll * rb - lr * lb) / det
    return 0.5 * (lam[..., None] * l + bb + mu[..., None] * rp)


def _adjust(p_l, p_r, K_l, K_r, b, R, X, max_iter, ftol, gtol, xtol):
    """Levenberg-Marquardt on flat (m, n, 2) pixels from the poses (m, 3), (m, 3, 3) and points (m, n, 3),
    with the damping schedule and the stopping tests of :func:`_fit`, but a first damping of 1e-7, not
    1e-3: the Schur complement of the pose is far smaller than the pose's own diagonal, which the
    damping scales, so a larger start would slow the first steps for nothing.  Returns
    ``(b, R, X, iterations, status)``."""
    b, R, X = b.copy(), R.copy(), X.copy()
    m = b.shape[0]
    lam, nu = np.full(m, 1e-7), np.full(m, 2.0)
    iterations = np.zeros(m, dtype=int)
    status = np.full(m, 4)
    active = np.ones(m, dtype=bool)
    e, JX, Jp, bad = _reprojection(p_l, p_r, K_l, K_r, b, R, X)
    status[bad], active[bad] = 5, False
    iterations[:] = 1
    # a reprojection error is a difference of pixels, each the sum of f x / z and the principal point
    centre = np.abs(np.concatenate([K_l[:, :2, 2], K_r[:, :2, 2]], -1))[:, None, :]
    pixels = np.abs(np.concatenate([p_l, p_r], -1)) + centre
    floor = lambda e, a: _rounding(e, pixels[a] + np.abs(e))
    while active.any():
        a = np.flatnonzero(active)
        ea, cost = e[a], np.sum(e[a] ** 2, axis=(-2, -1))
        dp, dX, g_p, g_X, dU, dV, singular, broken = _normal_step(ea, JX[a], Jp[a], lam[a])
        # the gradient test: the cosine between the residuals and every column of J at most gtol
        cosine = np.maximum(np.abs(g_p / np.sqrt(np.where(dU > 0, dU, 1.0))).max(-1),
                            np.abs(g_X / np.sqrt(np.where(dV > 0, dV, 1.0))).max((-2, -1)))
        cosine = cosine / np.sqrt(np.where(cost > 0, cost, 1.0))
        done = ~singular & ((cost == 0) | (cosine <= gtol))
        # damped normal equations that rounding leaves not positive definite (a far point's block, whose
        # smallest eigenvalue is near the damping): more damping, as for a refused step; singular when
        # the damping passes 1e16 and they still are, or at once where they are not finite
        more = a[singular & ~broken]
        _more_damping(more, lam, nu)
        hopeless = np.concatenate([a[broken], more[lam[more] > 1e16]])
        status[hopeless], status[a[done]] = 2, 0
        active[hopeless] = active[a[done]] = False
        keep = ~(singular | done)
        a, dp, dX, cost = a[keep], dp[keep], dX[keep], cost[keep]
        if not a.size:
            continue
        Jd = np.matmul(JX[a], dX[..., None])[..., 0] + np.matmul(Jp[a], dp[:, None, :, None])[..., 0]
        predicted = -(2 * np.sum(e[a] * Jd, axis=(-2, -1)) + np.sum(Jd * Jd, axis=(-2, -1)))
        bn, Rn = _step(b[a], R[a], dp)
        Xn = X[a] + dX
        en, _, _, bad_n = _reprojection(p_l[a], p_r[a], K_l[a], K_r[a], bn, Rn, Xn, jacobian=False)
        actual = cost - np.where(bad_n, np.inf, np.sum(np.where(bad_n[:, None, None], 0.0, en) ** 2, axis=(-2, -1)))
        size = np.maximum(np.abs(dp).max(-1), (np.abs(dX).max(-1) / np.maximum(1.0, np.abs(X[a]).max(-1))).max(-1))
        level = np.maximum(floor(e[a], a), np.where(bad_n, 0.0, floor(np.where(bad_n[:, None, None], 0.0, en), a)))
        take = _judge(a, actual, predicted, cost, level, size, lam, nu, status, active, ftol, xtol)
        t = a[take]
        b[t], R[t], X[t] = bn[take], Rn[take], Xn[take]
        fresh = t[active[t]]
        if fresh.size:
            over = fresh[iterations[fresh] >= max_iter]
            active[over] = False
            fresh = fresh[iterations[fresh] < max_iter]
        if fresh.size:
            e[fresh], JX[fresh], Jp[fresh], bad_f = _reprojection(p_l[fresh], p_r[fresh], K_l[fresh], K_r[fresh],
                                                                  b[fresh], R[fresh], X[fresh])
            iterations[fresh] += 1
            status[fresh[bad_f]], active[fresh[bad_f]] = 5, False
    return b, R, X, iterations, status


def bundle_adjust(p_l, p_r, K_l, K_r=None, b0=None, R0=None, max_iter=100, ftol=1e-12, gtol=1e-10, xtol=1e-12):
    """Two-view bundle adjustment: the pose and the points that minimise the reprojection error in pixels.

    Minimises ``sum_k |pi(K_l X_k) - p_l,k|^2 + |pi(K_r R^T (X_k - b)) - p_r,k|^2`` over the unit
    baseline ``b``, the rotation ``R`` and every point ``X_k`` (in left coordinates, so that for exact
    data ``X_k`` lies along the left ray ``l_k`` and ``R^T (X_k - b)`` along the right ray ``r_k``,
    eqs 1-5), with ``pi(x, y, z) = (x/z, y/z)``.  For Gaussian pixel noise of equal variance in every coordinate
    this is the maximum-likelihood estimate.  Each Levenberg-Marquardt iteration eliminates the
    points exactly: the 3x3 blocks of the points are inverted one by one, the 5x5 Schur complement
    gives the step of the pose (two tangent directions of ``b`` and a small rotation, as in
    :func:`relative_orientation`), and each point's step follows from it (chapter 13 derives these
    normal equations).  The points start at the midpoints of the two rays under the start pose.
    The fit is local: it stays on the side of ``b`` it starts from, and ends at a local minimum.

    Parameters
    ----------
    p_l, p_r : array_like, shape (..., n, 2)
        ``n >= 5`` pixel pairs: ``p_l`` in the left image, ``p_r`` in the right one.
    K_l, K_r : array_like, shape (..., 3, 3)
        The camera matrices (:func:`horn.rays_from_pixels`); ``K_r`` defaults to ``K_l``.  Their
        stack shapes broadcast with the pixels'.
    b0, R0 : array_like, optional
        A start, (..., 3) and (..., 3, 3), both or neither; the scale of ``b0`` does not matter.
        Without one, the start is :func:`relative_orientation` of the pixels' rays.
    max_iter : int
        Iterations (the start and each step taken that did not end the fit) allowed before a member that has not converged raises.
    ftol, gtol, xtol : float
        The stopping tests of :func:`relative_orientation`; a point's step counts relative to the
        size of the point where that is above 1.  The rounding level that stands in for ``ftol``
        where it is larger is that of pixels: ``4 eps`` of each pixel and principal point, for each
        reprojection error, added as a root sum of squares.  Normal equations that rounding leaves not positive definite
        (the 3x3 block of a far point, whose smallest eigenvalue lies near the damping) get more
        damping, as a refused step does; they count as singular only once the damping passes 1e16.

    Returns
    -------
    Adjustment
        ``(b, R, points, residuals, iterations)``.

    Raises
    ------
    ValueError
        For bad pixels or camera matrices, fewer than 5 pairs (8 without a start, as
        :func:`relative_orientation`), a bad start, a ray pair parallel under the start, a point
        that reaches the plane ``z = 0`` of a camera, normal equations that are not finite or stay
        not positive definite however damped, or a member that does not converge; naming the member.

    Examples
    --------
    >>> s = synthetic_scene(4, 30)
    >>> K = np.array([[1000.0, 0, 320], [0, 1000.0, 240], [0, 0, 1]])
    >>> p_l, p_r = pixels_from_rays(s.l, K), pixels_from_rays(s.r, K)
    >>> fit = bundle_adjust(p_l, p_r, K)
    >>> bool(np.allclose(fit.b, s.b / np.linalg.norm(s.b)) and np.allclose(fit.R, s.R))
    True
    >>> bool(np.abs(fit.residuals).max() < 1e-6), fit.points.shape
    (True, (30, 3))
    """
    p_l, p_r = v.real_array(p_l, "p_l", (2,)), v.real_array(p_r, "p_r", (2,))
    if p_l.ndim < 2 or p_l.shape != p_r.shape:
        raise ValueError(f"p_l and p_r must both have shape (..., n, 2), got {p_l.shape} and {p_r.shape}")
    n = p_l.shape[-2]
    if n < 5:
        raise ValueError(f"a relative orientation has 5 degrees of freedom and needs at least 5 pixel pairs, got {n}")
    K_l = v.calibrations(K_l, "K_l")
    K_r = K_l if K_r is None else v.calibrations(K_r, "K_r")
    max_iter = v.integer(max_iter, "max_iter", low=1)
    ftol, gtol, xtol = (v.real_number(x, name, low=0.0, low_open=True)
                        for x, name in ((ftol, "ftol"), (gtol, "gtol"), (xtol, "xtol")))
    if (b0 is None) != (R0 is None):
        raise ValueError("give both b0 and R0, or neither")
    named = [("the pixels", p_l.shape[:-2]), ("K_l", K_l.shape[:-2]), ("K_r", K_r.shape[:-2])]
    lead = v.stacks(*named)
    l = rays_from_pixels(np.broadcast_to(p_l, lead + (n, 2)), K_l[..., None, :, :])
    r = rays_from_pixels(np.broadcast_to(p_r, lead + (n, 2)), K_r[..., None, :, :])
    if b0 is None:
        start = relative_orientation(l, r)
        b0, R0 = start.b, start.R
    else:
        b0 = v.unit(v.vectors(b0, "b0", nonzero="a zero baseline has no direction"))
        R0 = nearest_rotation(v.rotations(R0, "R0"))
        lead = v.stacks(*named, ("b0", b0.shape[:-1]), ("R0", R0.shape[:-2]))
    flat = lambda x, tail: np.broadcast_to(x, lead + tail).reshape((-1,) + tail)
    l, r, b, R = flat(l, (n, 3)), flat(r, (n, 3)), flat(b0, (3,)), flat(R0, (3, 3))
    args = flat(p_l, (n, 2)), flat(p_r, (n, 2)), flat(K_l, (3, 3)), flat(K_r, (3, 3))
    with np.errstate(all="ignore"):        # every result is checked: non-finite members raise below
        X = _triangulate(l, r, b, R)
        v.require(~np.isfinite(X).all(axis=(-2, -1)).reshape(lead),
                  "a ray pair is parallel under the start{at}: it has no point to start from")
        b, R, X, its, status = _adjust(*args, b, R, X, max_iter, ftol, gtol, xtol)
        failed = status != 0
        if failed.any():
            code = int(status[failed][0])
            raise ValueError(_BA_FAILURES[code].format(at=v.at(failed.reshape(lead)), max_iter=max_iter))
        e = _reprojection(*args, b, R, X, jacobian=False)[0]
    v.require(~np.isfinite(X).all(axis=(-2, -1)).reshape(lead) | ~np.isfinite(e).all(axis=(-2, -1)).reshape(lead),
              "a point or a reprojection error is too large for float64{at}: scale the pixels or the cameras")
    shape = lambda x: x.reshape(lead + x.shape[1:])
    return Adjustment(shape(b), shape(R), shape(X), shape(e), shape(its))
