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

from . import _elementwise as ew
from . import _kernel
from . import _validate as v


#: Matrices per pass of the batched kernel: small enough for the working arrays to stay in cache.
CHUNK = 65536


class Solutions(NamedTuple):
    """Baselines and rotations, solution ``k`` being ``(b[..., k, :], R[..., k, :, :])``."""

    b: np.ndarray
    """Baselines, shape (..., k, 3)."""
    R: np.ndarray
    """Rotations, shape (..., k, 3, 3)."""


class MaskedSolutions(NamedTuple):
    """Per-member results (``invalid="nan"``): NaN wherever ``valid`` is False."""

    b: np.ndarray
    """Baselines, as in :class:`Solutions`."""
    R: np.ndarray
    """Rotations, as in :class:`Solutions`."""
    valid: np.ndarray
    """True for the members that the raising call would have accepted; one entry per member."""


def decompose(E, tol=v.DEFAULT_TOL, check=True, invalid="raise"):
    """The two decompositions ``E = B R`` of an essential matrix (eqs 12, 24, 25).

    Parameters
    ----------
    E : array_like, shape (..., 3, 3)
        One matrix or a stack, each member on its own; lists and integer arrays are accepted.
    tol, check : float, bool
        ``tol`` bounds ``det`` and ``rank_one`` of :func:`horn.essential_residual`; ``check=False`` skips that test.
    invalid : {"raise", "nan"}
        ``"raise"``: a bad member makes the call raise, naming it.  ``"nan"``: a result for every member and a
        mask ``valid``, NaN where invalid, the rest bit for bit the raising call's (:ref:`solutions-batches`).

    Returns
    -------
    Solutions or MaskedSolutions
        ``b`` (..., 2, 3), ``R`` (..., 2, 3, 3): solution 0 is ``(b, R_+)``, ``b`` with the sign rule of
        :func:`horn.baseline_from_essential`; solution 1 is ``(-b, R_-)`` with ``R_- = F R_+`` (eq 29).

    Raises
    ------
    ValueError
        Wrong shape, NaN or inf, the zero matrix, not essential within ``tol`` (only with ``check``), or a
        baseline beyond float64; with ``invalid="nan"`` only for a wrong shape or a bad argument.

    Examples
    --------
    >>> b = np.array([0.5, -1.0, 0.2]); R = rodrigues([0.3, 1, -0.2], 0.8)
    >>> sol = decompose([essential(b, R), np.eye(3)], invalid="nan")
    >>> sol.valid, np.allclose(sol.b[0, 1], b), np.allclose(sol.R[0, 1], R), np.allclose(sol.R[0, 0], flip(b) @ R)
    (array([ True, False]), True, True, True)
    """
    invalid = invalid if invalid == "raise" else v.option(invalid, "invalid", v.INVALID)
    tol = v.tolerance(tol)
    return _decompose(v.matrices(E, finite=False), tol, check, invalid)


def _decompose(E, tol=v.DEFAULT_TOL, check=True, invalid="raise"):
    """:func:`decompose` of a float64 (..., 3, 3) array, checked ``tol`` and ``invalid``; it finds the bad members."""
    if E.ndim == 2 and invalid == "raise":
        return _decompose_one(E, tol, check)
    lead = E.shape[:-2]
    flat = E.reshape(-1, 3, 3)
    n = len(flat)
    rows, scale, det, rank_one = np.empty((24, n)), np.empty(n), np.empty(n), np.empty(n)
    with np.errstate(all="ignore"):                         # bad members are reported below
        for start in range(0, n, CHUNK):                    # chunks that stay in the processor's cache
            part = slice(start, start + CHUNK)
            x, scale[part], e, _ = v.scaled_rows(flat[part])
            b, Rp, Rm, res = _kernel.decompose(x, check=check)
            for k in range(3):
                rows[k, part] = np.ldexp(b[k], e)
                rows[3 + k, part] = -rows[k, part]
            rows[6:15, part] = Rp
            rows[15:24, part] = Rm
            if check:
                det[part], rank_one[part] = res
    problems = v.matrix_problems(scale, lead)
    if check:
        problems.append(v.essential_problem(det, rank_one, lead, tol))
    problems.append((~np.isfinite(rows[0:3]).all(axis=0).reshape(lead),
                     "the baseline of E is too large for float64{at}: the entries of E are near 1.8e308"))
    valid = v.settle(problems, lead, invalid)
    # Written row-wise (contiguous) and returned as transposed views, without a copy.
    b, R = rows[:6].T.reshape(lead + (2, 3)), rows[6:].T.reshape(lead + (2, 3, 3))
    if valid is None:
        return Solutions(b, R)
    b[~valid] = np.nan
    R[~valid] = np.nan
    return MaskedSolutions(b, R, valid)


def _decompose_one(E, tol, check):
    """:func:`decompose` of a single matrix, on Python floats: the same operations, less overhead.

    Anything unusual is handed to the validation layer, which raises the message a stack would.
    """
    flat = E.ravel().tolist()
    s = max(map(abs, flat))
    if not (s > 0 and (math.isfinite(sum(flat)) or all(map(math.isfinite, flat)))):
        v.settle(v.matrix_problems(v.largest_entries(E), ()), (), "raise")
    e = math.frexp(s)[1]
    if -1000 < e < 1000:                         # 2**-e and 2**e are floats: multiplying by them is exact
        down, up = math.ldexp(1.0, -e), math.ldexp(1.0, e)
        x = [c * down for c in flat]
    else:
        x = [math.ldexp(c, -e) for c in flat]
    b, Rp, Rm, res = _kernel.decompose(x, _kernel.SCALAR, check)
    if check and not (res[0] <= tol and res[1] <= tol):
        v.settle([v.essential_problem(np.float64(res[0]), np.float64(res[1]), (), tol)], (), "raise")
    if -1000 < e < 1000:
        b = [b[0] * up, b[1] * up, b[2] * up]
    else:
        b = [_ldexp(c, e) for c in b]
        if not all(map(math.isfinite, b)):
            v.require(True, "the baseline of E is too large for float64{at}: the entries of E are near 1.8e308")
    out = np.array(b + [-b[0], -b[1], -b[2]] + Rp + Rm)
    return Solutions(b=out[:6].reshape(2, 3), R=out[6:].reshape(2, 3, 3))


def _ldexp(c, e):
    """``c * 2**e`` as a float, inf where it overflows."""
    try:
        return math.ldexp(c, e)
    except OverflowError:
        return math.inf


def four_solutions(E, tol=v.DEFAULT_TOL, check=True, invalid="raise"):
    """The four combinations of baseline and rotation allowed by ``E`` and ``-E`` (section 2.4).

    Parameters
    ----------
    E, tol, check, invalid
        As in :func:`decompose`.

    Returns
    -------
    Solutions or MaskedSolutions
        ``b`` of shape (..., 4, 3) and ``R`` of shape (..., 4, 3, 3), in the
        order ``(b, R_+)``, ``(-b, R_-)``, ``(-b, R_+)``, ``(b, R_-)``.
        The first two are :func:`decompose` of ``E``; the last two decompose
        ``-E``.

    Raises
    ------
    ValueError
        As :func:`decompose`.

    Examples
    --------
    >>> E = essential([1.0, 0, 0], rodrigues([0, 1, 0], 0.2))
    >>> sol = four_solutions(E)
    >>> [bool(np.allclose(essential(b, R), E)) for b, R in zip(*sol)]
    [True, True, False, False]
    >>> [bool(np.allclose(essential(b, R), -E)) for b, R in zip(*sol)]
    [False, False, True, True]
    """
    invalid = invalid if invalid == "raise" else v.option(invalid, "invalid", v.INVALID)
    tol = v.tolerance(tol)
    return _four_solutions(v.matrices(E, finite=False), tol, check, invalid)


def _four_solutions(E, tol=v.DEFAULT_TOL, check=True, invalid="raise"):
    """:func:`four_solutions` of a float64 (..., 3, 3) array, checked ``tol`` and ``invalid``; finds bad members."""
    sol = _decompose(E, tol, check, invalid)
    four = np.concatenate([sol.b, -sol.b], axis=-2), np.concatenate([sol.R, sol.R], axis=-3)
    return Solutions(*four) if invalid == "raise" else MaskedSolutions(*four, sol.valid)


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

    Raises
    ------
    ValueError
        For a wrong shape, NaN or inf, or a zero ``b``.

    Examples
    --------
    >>> flip([0, 0, 5])
    array([[-1.,  0.,  0.],
           [ 0., -1.,  0.],
           [ 0.,  0.,  1.]])
    """
    return _flip(v.vectors(b, "b", nonzero="a zero vector has no direction"))


def _flip(b):
    """:func:`flip` of validated finite non-zero float64 (..., 3) vectors."""
    bn, _ = v.scaled(b, (-1,))
    return 2.0 * ew.outer(bn, bn) / ew.dot(bn, bn)[..., None, None] - np.eye(3)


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
        Real, in radians.  Leading dimensions of ``axis`` and ``angle`` broadcast.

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
    return _rodrigues(v.vectors(axis, "axis", nonzero="a zero vector has no direction"), v.real_array(angle, "angle"))


def _rodrigues(axis, t):
    """:func:`rodrigues` of validated finite non-zero float64 (..., 3) axes and finite float64 angles."""
    w = v.unit(axis)
    c = np.cos(t)[..., None, None]
    s = np.sin(t)[..., None, None]
    return c * np.eye(3) + s * ew.skew(w) + (1.0 - c) * ew.outer(w, w)
