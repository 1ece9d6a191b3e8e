"""Chapter *The relationship between the solutions* (eqs 25-29, section 2.4).

The baseline ``-b`` pairs with ``(b . b) R_- = Cofactors(E)^T + B E`` (eq 25),
and ``R_- = F R_+`` (eq 29) with ``F`` the half-turn about ``b`` (eq 28)::

    (b . b) F = 2 b b^T - (b . b) I

``-E`` decomposes as ``(-b, R_+)`` and ``(+b, R_-)``, so a set of ray pairs,
which fixes ``E`` only up to scale and sign, allows four combinations.
"""
import math
from typing import NamedTuple

import numpy as np

from . import _kernel
from ._array import DEFAULT_TOL, as_matrices, as_vectors, dot, max_abs, outer, require_nonzero
from .constraints import require_finite_nonzero, require_small
from .coplanarity import _skew


#: Matrices per pass of the batched kernel: small enough for the working arrays to stay in cache.
CHUNK = 65536


class Solutions(NamedTuple):
    """Baselines and rotations, solution ``k`` being ``(b[..., k, :], R[..., k, :, :])``."""

    b: np.ndarray
    """Baselines, shape (..., k, 3)."""
    R: np.ndarray
    """Rotations, shape (..., k, 3, 3)."""


def decompose(E, tol=DEFAULT_TOL, check=True):
    """The two decompositions ``E = B R`` of an essential matrix (eqs 12, 24, 25).

    Parameters
    ----------
    E : array_like, shape (..., 3, 3)
        Essential matrix or stack of them.  Lists and integer arrays are
        accepted; every member is treated on its own.
    tol : float
        Accepted scale-free residual of ``E`` as an essential matrix (see
        :func:`horn.essential_residual`).
    check : bool
        Set False to skip that test; shape, NaN/inf and the zero matrix are
        always checked.

    Returns
    -------
    Solutions
        ``b`` of shape (..., 2, 3) and ``R`` of shape (..., 2, 3, 3).
        Solution 0 is ``(b, R_+)`` with ``b`` the baseline of :func:`horn.baseline`
        (its component of largest magnitude positive); solution 1 is
        ``(-b, R_-)`` with ``R_- = F R_+`` (eq 29).

    Raises
    ------
    ValueError
        Wrong shape, NaN or inf, the zero matrix, or (with ``check``) a matrix
        that is not essential within ``tol``.

    Examples
    --------
    >>> b = np.array([0.5, -1.0, 0.2]); R = rodrigues([0.3, 1, -0.2], 0.8)
    >>> sol = decompose(essential(b, R))
    >>> sol.b.shape, sol.R.shape
    ((2, 3), (2, 3, 3))
    >>> np.allclose(sol.b[1], b) and np.allclose(sol.R[1], R)
    True
    >>> np.allclose(sol.R[0], flip(b) @ R)
    True
    """
    E = as_matrices(E, check_finite=False)
    if E.ndim == 2:
        return _decompose_one(E, tol, check)
    lead = E.shape[:-2]
    flat = E.reshape(-1, 9)
    n = len(flat)
    b_rows, R_rows = np.empty((6, n)), np.empty((18, n))
    scale, det, cubic = np.empty(n), np.empty(n), np.empty(n)
    with np.errstate(invalid="ignore", divide="ignore"):   # bad members are reported below
        for start in range(0, n, CHUNK):                    # chunks that stay in the processor's cache
            part = slice(start, start + CHUNK)
            x, s, _ = _kernel.scaled_rows(flat[part])
            g = _kernel.gram(x)
            if check:
                det[part], cubic[part] = _kernel.residuals(x, g)
            bn, Rp, Rm = _kernel.decompose(x, g)
            bs = [c * s for c in bn]
            b_rows[:, part] = bs + [-c for c in bs]
            R_rows[:, part] = Rp + Rm
            scale[part] = s
    require_finite_nonzero(scale.reshape(lead))
    if check:
        require_small(det.reshape(lead), cubic.reshape(lead), tol)
    # Written row-wise (contiguous) and returned as a transposed view, without a copy.
    return Solutions(b=b_rows.T.reshape(lead + (2, 3)), R=R_rows.T.reshape(lead + (2, 3, 3)))


def _decompose_one(E, tol, check):
    """:func:`decompose` of a single matrix, on Python floats: the same operations, less overhead."""
    flat = E.ravel().tolist()
    s = max(map(abs, flat))
    require_finite_nonzero(np.float64(s) if all(map(math.isfinite, flat)) else np.float64(np.nan))
    x = [v / s for v in flat]
    g = _kernel.gram(x)
    if check:
        require_small(*_kernel.residuals(x, g, _kernel.SCALAR), tol)
    bn, Rp, Rm = _kernel.decompose(x, g, _kernel.SCALAR)
    bs = [c * s for c in bn]
    return Solutions(b=np.array(bs + [-c for c in bs]).reshape(2, 3), R=np.array(Rp + Rm).reshape(2, 3, 3))


def solutions(E, tol=DEFAULT_TOL, check=True):
    """The four combinations of baseline and rotation allowed by ``E`` and ``-E`` (section 2.4).

    Parameters
    ----------
    E, tol, check
        As in :func:`decompose`.

    Returns
    -------
    Solutions
        ``b`` of shape (..., 4, 3) and ``R`` of shape (..., 4, 3, 3), in the
        order ``(b, R_+)``, ``(-b, R_-)``, ``(-b, R_+)``, ``(b, R_-)``.
        The first two are :func:`decompose` of ``E``; the last two decompose
        ``-E``.

    Examples
    --------
    >>> E = essential([1.0, 0, 0], rodrigues([0, 1, 0], 0.2))
    >>> sol = solutions(E)
    >>> [bool(np.allclose(essential(b, R), E)) for b, R in zip(*sol)]
    [True, True, False, False]
    >>> [bool(np.allclose(essential(b, R), -E)) for b, R in zip(*sol)]
    [False, False, True, True]
    """
    b, R = decompose(E, tol, check)
    return Solutions(b=np.concatenate([b, -b], axis=-2), R=np.concatenate([R, R], axis=-3))


def flip(b):
    """The rotation ``F`` through pi about ``b``: ``F = 2 b b^T / (b . b) - I`` (eq 28).

    Parameters
    ----------
    b : array_like, shape (..., 3)
        Non-zero; only its direction matters.

    Returns
    -------
    F : ndarray, shape (..., 3, 3)
        Symmetric, orthonormal, ``det F = +1``, ``F b = b``, ``F F = I``.

    Examples
    --------
    >>> flip([0, 0, 5])
    array([[-1.,  0.,  0.],
           [ 0., -1.,  0.],
           [ 0.,  0.,  1.]])
    """
    b = as_vectors(b, "b")
    require_nonzero(b, "b", "a zero vector has no direction")
    bn = b / max_abs(b, (-1,))
    return 2.0 * outer(bn, bn) / dot(bn, bn)[..., None, None] - np.eye(3)


def rodrigues(axis, angle):
    """The rotation through ``angle`` about ``axis`` (Rodrigues' formula, used for eq 28).

    ``R = cos(t) I + sin(t) W + (1 - cos(t)) w w^T`` with ``w`` the unit axis and
    ``W`` its skew-symmetric matrix; positive angles turn counter-clockwise
    when the axis points toward the viewer.

    Parameters
    ----------
    axis : array_like, shape (..., 3)
        Non-zero; it is normalized.
    angle : array_like, shape (...)
        In radians.  Leading dimensions of ``axis`` and ``angle`` broadcast.

    Returns
    -------
    R : ndarray, shape (..., 3, 3)

    Examples
    --------
    >>> rodrigues([0, 0, 1], np.pi / 2).round(12)
    array([[ 0., -1.,  0.],
           [ 1.,  0.,  0.],
           [ 0.,  0.,  1.]])
    """
    axis = as_vectors(axis, "axis")
    require_nonzero(axis, "axis", "a zero vector has no direction")
    try:
        t = np.asarray(angle, dtype=np.float64)
    except (TypeError, ValueError) as err:
        raise ValueError(f"angle must be real numbers: {err}") from None
    if not np.isfinite(t).all():
        raise ValueError("angle contains NaN or infinite entries")
    a = axis / max_abs(axis, (-1,))
    w = a / np.sqrt(dot(a, a))[..., None]
    c = np.cos(t)[..., None, None]
    s = np.sin(t)[..., None, None]
    return c * np.eye(3) + s * _skew(w) + (1.0 - c) * outer(w, w)
