"""Chapter *How many solutions* (section 2.5): depths along the rays and positive solutions.

For each ray pair, eq 1 says ``alpha l = b + beta r'`` with ``r' = R r``.  A
solution is *positive* when every ``alpha`` and every ``beta`` is positive: the
scene point lies in front of both cameras.  With exact data from a real
configuration at least one of the four combinations of :func:`horn.four_solutions`
is positive.
"""
from typing import NamedTuple

import numpy as np

from . import _elementwise as ew
from . import _validate as v
from .solutions import MaskedSolutions, _four_solutions


class Depths(NamedTuple):
    """Distances along the rays, in units of the ray vectors' lengths (eq 1)."""

    alpha: np.ndarray
    """Along the left ray ``l``."""
    beta: np.ndarray
    """Along the rotated right ray ``r' = R r``."""


def _terms(l, r, b, R):
    """Eq 1 on scaled vectors: ``l``, ``R r``, ``b`` and ``n = l x R r`` each scaled by a power of two; the
    exponents of ``l`` and ``r`` and that of ``b`` less that of ``n``, so that ``alpha`` is the ratio below
    times 2^(eb - el); then ``|n|^2`` and the numerators of alpha and beta (whose signs are those of alpha
    and beta).  Scaling ``n`` keeps ``|n|^2`` from underflowing: a pair with a parallax of 1e-200 is not
    taken for one with none."""
    (ln, el), (rn, er), (bn, eb) = v.scaled(l, (-1,)), v.scaled(r, (-1,)), v.scaled(b, (-1,))
    rn = ew.matvec(R, rn)
    n, en = v.scaled(ew.cross(ln, rn), (-1,))
    return el[..., 0], er[..., 0], eb[..., 0] - en[..., 0], ew.dot(n, n), ew.dot(ew.cross(bn, rn), n), \
        ew.dot(ew.cross(bn, ln), n)


def _in_front(l, r, b, R):
    """:func:`in_front` of validated float64 ``l``, ``r``, ``b`` (..., 3), ``R`` (..., 3, 3) whose stacks broadcast."""
    _, _, _, nn, a, c = _terms(l, r, b, R)
    return (nn > 0) & (a > 0) & (c > 0)


def depths(l, r, b, R):
    """``alpha`` and ``beta`` of eq 1, ``alpha l = b + beta R r``, for each ray pair.

    Where the rays do not meet, the least-squares values, which minimize ``|alpha l - b - beta R r|``:
    ``alpha = (b x r') . (l x r') / |l x r'|^2``, ``beta = (b x l) . (l x r') / |l x r'|^2`` with ``r' = R r``
    (chapter 04: :ref:`rays-that-meet`).

    Parameters
    ----------
    l, r : array_like, shape (..., 3)
        Left rays in left camera coordinates, right rays in right camera coordinates.
    b : array_like, shape (..., 3)
    R : array_like, shape (..., 3, 3)
        A rotation.  Leading dimensions broadcast: ``n`` rays ``(n, 3)`` with one pose.

    Returns
    -------
    Depths
        ``alpha`` and ``beta``, each of the broadcast shape (...).

    Raises
    ------
    ValueError
        For a zero ray, or a pair of rays parallel under the pose (zero parallax: a point on the baseline, whose
        depths are not fixed), naming the first; :func:`count_positive` counts those as not in front instead.

    Examples
    --------
    >>> P = np.array([0.5, 0.2, 4.0]); b = np.array([1.0, 0, 0])
    >>> np.allclose(depths(P / P[2], (P - b) / P[2], b, np.eye(3)), (4.0, 4.0))
    True
    """
    l = v.vectors(l, "l", nonzero="a zero ray has no direction")
    r = v.vectors(r, "r", nonzero="a zero ray has no direction")
    b, R = v.vectors(b, "b"), v.matrices(R, "R")
    return _depths(l, r, b, R)


def _depths(l, r, b, R):
    """:func:`depths` of validated float64 rays, ``b`` and ``R``; raises itself for zero parallax or overflow."""
    el, er, eb, nn, a, c = _terms(l, r, b, R)
    v.require(nn == 0, "a left ray and its rotated right ray are parallel (zero parallax){at}, "
                       "so their depths are not fixed")
    with np.errstate(all="ignore"):
        alpha = v.unscaled(a / nn, eb - el, "alpha", ())
        beta = v.unscaled(c / nn, eb - er, "beta", ())
    return Depths(alpha, beta)


def in_front(l, r, b, R):
    """Which ray pairs a pose puts in front of both cameras (``alpha > 0`` and ``beta`` > 0, eq 1).

    Parameters
    ----------
    l, r : array_like, shape (..., 3)
        Rays: left in left coordinates, right in right ones.
    b : array_like, shape (..., 3)
    R : array_like, shape (..., 3, 3)
        All leading dimensions broadcast: ``n`` rays ``(n, 3)`` go with one pose.

    Returns
    -------
    front : bool or ndarray of bool, shape (...)
        A pair with zero parallax (a point on the baseline, or rays parallel under ``R``) counts
        as not in front.

    Raises
    ------
    ValueError
        For a wrong shape, NaN or inf, a zero ray, or stack shapes that do not broadcast.

    Examples
    --------
    >>> scene = synthetic_scene(np.random.default_rng(0), 4)
    >>> in_front(scene.l, scene.r, scene.b, scene.R)
    array([ True,  True,  True,  True])
    >>> in_front(scene.l, scene.r, -scene.b, scene.R)
    array([False, False, False, False])
    """
    l = v.vectors(l, "l", nonzero="a zero ray has no direction")
    r = v.vectors(r, "r", nonzero="a zero ray has no direction")
    b, R = v.vectors(b, "b"), v.matrices(R, "R")
    v.stacks(("l", l.shape[:-1]), ("r", r.shape[:-1]), ("b", b.shape[:-1]), ("R", R.shape[:-2]))
    return _in_front(l, r, b, R)


def is_positive(l, r, b, R):
    """Whether every ray pair lies in front of both cameras (all ``alpha``, ``beta`` > 0).

    Parameters
    ----------
    l, r : array_like, shape (..., n, 3)
        ``n`` ray pairs (left rays in left coordinates, right rays in right ones).
    b : array_like, shape (..., 3)
    R : array_like, shape (..., 3, 3)

    Returns
    -------
    positive : bool or ndarray of bool, shape (...)
        A pair with zero parallax counts as not in front.

    Raises
    ------
    ValueError
        For a wrong shape, NaN or inf, or a zero ray.

    Examples
    --------
    >>> scene = synthetic_scene(np.random.default_rng(0), 8)
    >>> bool(is_positive(scene.l, scene.r, scene.b, scene.R))
    True
    >>> bool(is_positive(scene.l, scene.r, -scene.b, scene.R))
    False
    """
    l, r = v.ray_sets(l, "l"), v.ray_sets(r, "r")
    b, R = v.vectors(b, "b"), v.matrices(R, "R")
    return _is_positive(l, r, b, R)


def _is_positive(l, r, b, R):
    """:func:`is_positive` of validated float64 ray sets (..., n, 3), ``b`` (..., 3) and ``R`` (..., 3, 3)."""
    return _in_front(l, r, b[..., None, :], R[..., None, :, :]).all(axis=-1)


def _door(E, l, r, tol):
    """The checks of :func:`count_positive` and :func:`positive_solution`, in order: ``l``, ``r``, ``tol``, ``E``."""
    l, r = v.ray_sets(l, "l"), v.ray_sets(r, "r")
    tol = v.tolerance(tol)
    return v.matrices(E, finite=False), l, r, tol


def _front_of_four(E, l, r, tol, check, invalid):
    """The four solutions and, for each, which ray pairs it puts in front: shape (..., 4, n); inputs validated."""
    sol = _four_solutions(E, tol, check, invalid)
    with np.errstate(invalid="ignore"):            # invalid members are NaN: nothing is in front
        front = _in_front(l[..., None, :, :], r[..., None, :, :], sol.b[..., :, None, :], sol.R[..., :, None, :, :])
    return sol, front


def count_positive(E, l, r, tol=v.DEFAULT_TOL, check=True):
    """For each of the four solutions of ``E``, how many ray pairs it puts in front of both cameras.

    Parameters
    ----------
    E : array_like, shape (..., 3, 3)
    l, r : array_like, shape (..., n, 3)
        Leading dimensions broadcast with those of ``E``.
    tol, check
        As in :func:`horn.decompose`.

    Returns
    -------
    counts : ndarray of int, shape (..., 4)
        In the order of :func:`horn.four_solutions`.  A solution is the paper's
        *positive* solution when its count is ``n``.  A pair with zero parallax (a point on
        the baseline) counts as not in front, as in OpenCV's ``recoverPose``.

    Raises
    ------
    ValueError
        For bad rays, and as :func:`horn.decompose` for ``E``.

    Examples
    --------
    >>> scene = synthetic_scene(np.random.default_rng(1), 10)
    >>> count_positive(scene.E, scene.l, scene.r)
    array([10,  0,  0,  0])
    """
    E, l, r, tol = _door(E, l, r, tol)
    return _count_positive(E, l, r, tol, check)


def _count_positive(E, l, r, tol=v.DEFAULT_TOL, check=True):
    """:func:`count_positive` of a float64 (..., 3, 3) array, validated ray sets (..., n, 3) and a checked ``tol``."""
    return _front_of_four(E, l, r, tol, check, "raise")[1].sum(axis=-1)


def positive_solution(E, l, r, strict=True, tol=v.DEFAULT_TOL, check=True, invalid="raise"):
    """The solution of ``E``, of the four of :func:`horn.four_solutions`, that puts the points in front of both cameras.

    Parameters
    ----------
    E : array_like, shape (..., 3, 3)
    l, r : array_like, shape (..., n, 3)
        Rays, left in left coordinates, right in right ones; leading dimensions broadcast, also with ``E``'s.
    strict : bool
        True: exactly one of the four must put every ray pair in front, as with exact data.  False: the one
        with the most ray pairs in front, which must be unique, as noisy data needs (:ref:`positive-solutions`).
    tol, check, invalid
        As in :func:`horn.decompose`: with ``invalid="nan"`` a member with no qualifying or with tied solutions,
        or a bad ``E``, gives NaN and ``valid`` False instead of an error.  Bad rays always raise.

    Returns
    -------
    b, R : ndarray
        ``b`` (..., 3) and ``R`` (..., 3, 3); with ``invalid="nan"`` a :class:`horn.MaskedSolutions` ``(b, R, valid)``.

    Raises
    ------
    ValueError
        When no solution qualifies, or when two solutions tie, naming the member.

    Examples
    --------
    >>> scene = synthetic_scene(np.random.default_rng(2), 12)
    >>> b, R = positive_solution(scene.E, scene.l, scene.r)
    >>> np.allclose(b, scene.b) and np.allclose(R, scene.R)
    True
    """
    if not isinstance(strict, (bool, np.bool_)):
        raise ValueError(f"strict must be True or False, got {strict!r}")
    invalid = v.option(invalid, "invalid", v.INVALID)
    E, l, r, tol = _door(E, l, r, tol)
    return _positive_solution(E, l, r, strict, tol, check, invalid)


def _positive_solution(E, l, r, strict=True, tol=v.DEFAULT_TOL, check=True, invalid="raise"):
    """:func:`positive_solution` of a float64 (..., 3, 3) array, validated ray sets and checked options."""
    sol, front = _front_of_four(E, l, r, tol, check, invalid)
    counts = front.sum(axis=-1)
    n = front.shape[-1]
    best = counts.max(axis=-1)
    lead = best.shape
    if strict:
        problems = [(best < n, f"no solution puts all {n} ray pairs in front of both cameras{{at}}; "
                               "use strict=False for noisy data")]
    else:
        problems = [(best == 0, "no solution puts any ray pair in front of both cameras{at}")]
    problems.append(((counts == best[..., None]).sum(axis=-1) > 1,
                     "more than one solution puts the most ray pairs in front of both cameras{at}"))
    if invalid == "nan":
        problems = [(bad & sol.valid, message) for bad, message in problems]
    valid = v.settle(problems, lead, invalid)
    k = np.argmax(counts, axis=-1)[..., None]
    b = np.take_along_axis(np.broadcast_to(sol.b, lead + (4, 3)), k[..., None], axis=-2)[..., 0, :]
    R = np.take_along_axis(np.broadcast_to(sol.R, lead + (4, 3, 3)), k[..., None, None], axis=-3)[..., 0, :, :]
    if valid is None:
        return b, R
    valid = valid & np.broadcast_to(sol.valid, lead)
    b[~valid] = np.nan
    R[~valid] = np.nan
    return MaskedSolutions(b, R, valid)
