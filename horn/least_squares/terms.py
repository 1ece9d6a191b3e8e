"""The coplanarity terms and the weights that the three estimators share (chapter 13, *The cost and its weights*).

The residual of a ray pair is ``t = l . (b x R r)`` (eqs 2-5); its derivatives in the baseline and in a
small rotation, the variance ``D`` of ``t`` for equal angular errors in the rays (Horn's weights
``1 / D``), and Sampson's ``D_pix`` for equal errors in the pixels.  Also the result type of the
two ray fits, their failure messages, and the choice among the four poses of equal cost.
"""
from typing import NamedTuple

import numpy as np

from .. import _elementwise as ew
from .. import _validate as v
from ..how_many_solutions import _in_front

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
    """The result of :func:`relative_orientation` and of :func:`horn_relative_orientation`."""

    b: np.ndarray
    """Unit baseline, (..., 3), in left camera coordinates."""
    R: np.ndarray
    """Rotation, (..., 3, 3), taking right camera coordinates to left ones."""
    residuals: np.ndarray
    """The weighted residuals ``sqrt(w_k) t_k``, (..., n), whose squares sum to the cost."""
    iterations: np.ndarray
    """Iterations of the fit kept, (...), Levenberg-Marquardt's (the start and each step taken that did not end the fit)
    or Horn's."""
    start: np.ndarray
    """The start the fit kept, (...).  Of :func:`relative_orientation`: 0-3 one of the four solutions of the
    eight-point estimate (in the order of :func:`horn.four_solutions`), or 0 for Horn's method's pose where the
    system has rank below 8 and the homography gives none; 4 or 5 one of the two poses of the rays' homography
    (near-planar scenes).  Of :func:`horn_relative_orientation`: the index of its start rotation.  -1 for a start
    given."""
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
    """Horn's weights ``w_k = 1 / D_k``: the inverse variances of ``t_k`` for equal angular errors in both rays.

    ``D = |b x r'|^2 + |b x l|^2 - 2 t^2``, ``r' = R r``, to first order for unit rays and ``b``; ``sqrt(w) t``
    is an angle, of the size of the ray errors.  Chapter 13 derives it: :ref:`ls-weights`.

    Parameters
    ----------
    l, r : array_like, shape (..., n, 3)
        Unit rays.
    b : array_like, shape (..., 3)
        Unit baseline.
    R : array_like, shape (..., 3, 3)
        Rotation.  The stack shapes of the rays and of the pose broadcast.

    Returns
    -------
    w : ndarray, shape (..., n)

    Raises
    ------
    ValueError
        For bad input, a pair along the baseline (``D`` at most 1e-30), whose residual is zero for every
        rotation, or one with ``l``, ``r'`` and ``b`` mutually perpendicular (``D`` at most 1e-12 of
        ``|b x r'|^2 + |b x l|^2``), which has no first-order variance; the message says which.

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


def _most_in_front(l, r, b, R):
    """Of the four poses with the same cost, ``(b, R)``, ``(-b, R)``, ``(b, F R)`` and ``(-b, F R)`` with
    ``F = 2 b b^T - I`` (eq 28's twist: ``B F = -B``, so ``t`` only changes sign and ``D`` not at
    all), the one that puts the most ray pairs in front of both cameras; ties go to the first."""
    FR = 2 * ew.outer(b, ew.matvec(ew.transpose(R), b)) - R
    bs = np.stack([b, -b, b, -b], axis=1)
    Rs = np.stack([R, R, FR, FR], axis=1)
    k = np.argmax(_in_front(l[:, None], r[:, None], bs[:, :, None, :], Rs[:, :, None, :, :]).sum(axis=-1), axis=-1)
    return np.take_along_axis(bs, k[:, None, None], 1)[:, 0], np.take_along_axis(Rs, k[:, None, None, None], 1)[:, 0]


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
    """Sampson's weights ``w_k = 1 / D_pix,k``, for equal independent errors in the pixels of both images.

    ``D_pix = l_z^2 |P (b x R r)|^2 + r_z^2 |P R^T (l x b)|^2`` with ``P = diag(1, 1, 0)``, for unit rays and
    cameras of equal focal lengths ``f`` and no skew: ``f sqrt(w) t`` is Sampson's first-order distance to
    the epipolar constraint (eq 5), in pixels.  Chapter 13 derives it: :ref:`ls-pixel-weights`.

    Parameters
    ----------
    l, r : array_like, shape (..., n, 3)
        Unit rays in front of their cameras (``z > 0``), each in its own camera's coordinates.
    b : array_like, shape (..., 3)
        Unit baseline.
    R : array_like, shape (..., 3, 3)
        Rotation.  The stack shapes of the rays and of the pose broadcast.

    Returns
    -------
    w : ndarray, shape (..., n)

    Raises
    ------
    ValueError
        For bad input, a ray with ``z <= 0``, which no pixel gives, or a pair with ``D_pix = 0`` (at most
        1e-30), whose epipolar lines are the line at infinity or undefined.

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
