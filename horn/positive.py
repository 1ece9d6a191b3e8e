"""Chapter *How many solutions* (section 2.5): depths along the rays and positive solutions.

For each ray pair, eq 1 says ``alpha l = b + beta r'`` with ``r' = R r``.  A
solution is *positive* when every ``alpha`` and every ``beta`` is positive: the
scene point lies in front of both cameras.  With exact data from a real
configuration at least one of the four combinations of :func:`horn.solutions`
is positive.
"""
from typing import NamedTuple

import numpy as np

from ._array import DEFAULT_TOL, _where, as_matrices, as_vectors, cross, dot, matvec, max_abs, require_nonzero
from .solutions import solutions


class Depths(NamedTuple):
    """Distances along the rays, in units of the ray vectors' lengths (eq 1)."""

    alpha: np.ndarray
    """Along the left ray ``l``."""
    beta: np.ndarray
    """Along the rotated right ray ``r' = R r``."""


def depths(l, r, b, R):
    """``alpha`` and ``beta`` of eq 1, ``alpha l = b + beta R r``, for each ray pair.

    Where the rays do not meet exactly, these are the least-squares values,
    the ones that minimize ``|alpha l - b - beta R r|``:
    ``alpha = (b x r') . (l x r') / |l x r'|^2`` and
    ``beta = (b x l) . (l x r') / |l x r'|^2``.

    Parameters
    ----------
    l : array_like, shape (..., 3)
        Left rays in left camera coordinates.
    r : array_like, shape (..., 3)
        Right rays in right camera coordinates.
    b : array_like, shape (..., 3)
    R : array_like, shape (..., 3, 3)
        Leading dimensions broadcast: ``n`` rays ``(n, 3)`` with one pose.

    Returns
    -------
    Depths
        ``alpha`` and ``beta``, each of shape (...).

    Raises
    ------
    ValueError
        If a pair of rays is parallel under the pose (no finite depths), or a
        ray is zero.

    Examples
    --------
    >>> P = np.array([0.5, 0.2, 4.0]); b = np.array([1.0, 0, 0])
    >>> d = depths(P / P[2], (P - b) / P[2], b, np.eye(3))
    >>> np.allclose(d, (4.0, 4.0))
    True
    """
    l = as_vectors(l, "l")
    r = as_vectors(r, "r")
    b = as_vectors(b, "b")
    R = as_matrices(R, "R")
    for v, name in ((l, "l"), (r, "r")):
        require_nonzero(v, name, "a zero ray has no direction")
    sl, sr = max_abs(l, (-1,)), max_abs(r, (-1,))
    sb = max_abs(b, (-1,))
    sb = np.where(sb > 0, sb, 1.0)
    ln, rn, bn = l / sl, matvec(R, r / sr), b / sb
    n = cross(ln, rn)
    nn = dot(n, n)
    parallel = nn == 0
    if parallel.any():
        raise ValueError(f"a left ray and its rotated right ray are parallel, so their depths are not finite{_where(parallel)}")
    alpha = dot(cross(bn, rn), n) / nn * (sb / sl)[..., 0]
    beta = dot(cross(bn, ln), n) / nn * (sb / sr)[..., 0]
    return Depths(alpha, beta)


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

    Examples
    --------
    >>> scene = synthetic_scene(np.random.default_rng(0), 8)
    >>> bool(is_positive(scene.l, scene.r, scene.b, scene.R))
    True
    >>> bool(is_positive(scene.l, scene.r, -scene.b, scene.R))
    False
    """
    b = as_vectors(b, "b")
    R = as_matrices(R, "R")
    d = depths(l, r, b[..., None, :], R[..., None, :, :])
    return ((d.alpha > 0) & (d.beta > 0)).all(axis=-1)


def count_positive(E, l, r, tol=DEFAULT_TOL, check=True):
    """For each of the four solutions of ``E``, how many ray pairs it puts in front of both cameras.

    Parameters
    ----------
    E : array_like, shape (..., 3, 3)
    l, r : array_like, shape (..., n, 3)
    tol, check
        As in :func:`horn.decompose`.

    Returns
    -------
    counts : ndarray of int, shape (..., 4)
        In the order of :func:`horn.solutions`.  A solution is the paper's
        *positive* solution when its count is ``n``.

    Examples
    --------
    >>> scene = synthetic_scene(np.random.default_rng(1), 10)
    >>> count_positive(scene.E, scene.l, scene.r)
    array([10,  0,  0,  0])
    """
    return _count(solutions(E, tol, check), l, r)


def _count(sol, l, r):
    """Ray pairs in front of both cameras for each solution of ``sol``."""
    l = as_vectors(l, "l")[..., None, :, :]
    r = as_vectors(r, "r")[..., None, :, :]
    d = depths(l, r, sol.b[..., :, None, :], sol.R[..., :, None, :, :])
    return ((d.alpha > 0) & (d.beta > 0)).sum(axis=-1)


def positive_solution(E, l, r, strict=True, tol=DEFAULT_TOL, check=True):
    """The solution of ``E`` (of the four, :func:`horn.solutions`) that puts the points in front of both cameras.

    Parameters
    ----------
    E : array_like, shape (..., 3, 3)
    l, r : array_like, shape (..., n, 3)
        Corresponding rays, left in left coordinates and right in right ones.
    strict : bool
        True: exactly one of the four must be positive (every ray pair in front),
        as for exact data.  False: take the solution with the most ray pairs in
        front, as for noisy data; that best count must be unique.
    tol, check
        As in :func:`horn.decompose`.

    Returns
    -------
    b : ndarray, shape (..., 3)
    R : ndarray, shape (..., 3, 3)

    Raises
    ------
    ValueError
        When no solution qualifies, or when two solutions tie.

    Examples
    --------
    >>> scene = synthetic_scene(np.random.default_rng(2), 12)
    >>> b, R = positive_solution(scene.E, scene.l, scene.r)
    >>> np.allclose(b, scene.b) and np.allclose(R, scene.R)
    True
    """
    sol = solutions(E, tol, check)
    counts = _count(sol, l, r)
    n = np.shape(l)[-2]
    best = counts.max(axis=-1, keepdims=True)
    ties = (counts == best).sum(axis=-1) > 1
    if strict:
        none = best[..., 0] < n
        if none.any():
            raise ValueError(f"no solution puts all {n} ray pairs in front of both cameras{_where(none)}; "
                             "use strict=False for noisy data")
    elif (best[..., 0] == 0).any():
        raise ValueError(f"no solution puts any ray pair in front of both cameras{_where(best[..., 0] == 0)}")
    if ties.any():
        raise ValueError(f"more than one solution puts the most ray pairs in front of both cameras{_where(ties)}")
    k = np.argmax(counts, axis=-1)[..., None]
    return (np.take_along_axis(sol.b, k[..., None], axis=-2)[..., 0, :],
            np.take_along_axis(sol.R, k[..., None, None], axis=-3)[..., 0, :, :])
