"""Chapter *The essential matrix and its constraints*.

Nine entries, six degrees of freedom: an essential matrix satisfies three
polynomial constraints.  One is ``det E = 0`` (section 2); all of them together
are the cubic matrix identity ``2 E E^T E - Tr(E E^T) E = 0``, which holds for
``E = B R`` with every ``b`` and every rotation ``R``.
"""
from typing import NamedTuple

import numpy as np

from . import _kernel
from ._array import DEFAULT_TOL, _where, as_matrices, max_abs
from ._array import det as _triple_product


class Residual(NamedTuple):
    """Scale-free residuals of the two essential-matrix constraints."""

    det: np.ndarray
    """``|det E| / |E|_F^3``."""
    cubic: np.ndarray
    """``|2 E E^T E - Tr(E E^T) E|_F / |E|_F^3``."""


NO_POSE = "the zero matrix has no baseline and no rotation"


def normalized(E, name="E", why=NO_POSE):
    """Validated ``E``, its largest absolute entry ``s`` (..., 1, 1) and ``E / s``; rejects zero matrices."""
    E = as_matrices(E, name)
    s = max_abs(E, (-2, -1))
    require_some_entry(s[..., 0, 0], name, why)
    return E, s, E / s


def require_some_entry(s, name="E", why=NO_POSE):
    """Raise for members whose largest absolute entry ``s`` is zero."""
    zero = s == 0
    if zero.any():
        raise ValueError(f"{name} is the zero matrix{_where(zero)}: {why}")


def require_finite_nonzero(s):
    """Raise for members whose largest absolute entry ``s`` is NaN, infinite or zero."""
    bad = ~np.isfinite(s)
    if bad.any():
        raise ValueError(f"E contains NaN or infinite entries{_where(bad)}")
    require_some_entry(s)


def _residuals(x, lead, g=None):
    res = _kernel.residuals(x, g)
    return Residual(det=res[0].reshape(lead), cubic=res[1].reshape(lead))


def det(E):
    """The determinant of ``E`` as the triple product of its columns, ``e1 . (e2 x e3)``.

    Section 2's constraint on an essential matrix is ``det E = 0``.  Every member is computed
    by the same correctly rounded multiplications and subtractions in a fixed order, so the
    result, exact zeros included, is the same bit for bit on every machine.
    ``np.linalg.det`` is LAPACK's LU factorization instead, whose operations depend on the
    machine's BLAS kernel: on a singular matrix the two give different rounding noise, and
    whether it is exactly zero differs from one machine to the next.

    Parameters
    ----------
    E : array_like, shape (..., 3, 3)

    Returns
    -------
    d : ndarray, shape (...)

    Examples
    --------
    >>> float(det([[1, 2, 3], [4, 5, 6], [7, 8, 10]]))
    -3.0
    >>> float(det(essential([1, 2, 3], np.eye(3))))  # integer entries: exactly 0
    0.0
    """
    return _triple_product(as_matrices(E))


def essential_residual(E):
    """How far ``E`` is from an essential matrix, independent of its scale.

    Parameters
    ----------
    E : array_like, shape (..., 3, 3)
        Not the zero matrix.

    Returns
    -------
    Residual
        ``det``: ``|det E| / |E|_F^3`` (the constraint stated in section 2);
        ``cubic``: ``|2 E E^T E - Tr(E E^T) E|_F / |E|_F^3``, which is zero
        exactly for the essential matrices (the non-zero ``E`` whose singular
        values are ``s, s, 0``).  Each has shape ``(...)``; both are unchanged
        when ``E`` is multiplied by any non-zero number.

    Raises
    ------
    ValueError
        For a wrong shape, NaN or inf entries, or the zero matrix.

    Examples
    --------
    >>> E = essential([1.0, 2.0, 2.0], rodrigues([0, 0, 1], 0.3))
    >>> bool(essential_residual(E).cubic < 1e-15)
    True
    >>> [round(float(x), 6) for x in essential_residual(np.eye(3))]  # a rotation is far from essential
    [0.19245, 0.333333]
    """
    x, s, lead = _kernel.scaled_rows(as_matrices(E))
    require_some_entry(s.reshape(lead))
    return _residuals(x, lead)


def is_essential(E, tol=DEFAULT_TOL):
    """Whether ``E`` is an essential matrix within ``tol`` (both residuals at most ``tol``).

    Parameters
    ----------
    E : array_like, shape (..., 3, 3)
    tol : float
        Bound on the scale-free residuals of :func:`essential_residual`.

    Returns
    -------
    ok : bool or ndarray of bool, shape (...)

    Examples
    --------
    >>> bool(is_essential(skew([0, 0, 1e-150])))
    True
    >>> bool(is_essential([[1, 0, 0], [0, 1, 0], [0, 0, 1e-3]]))
    False
    """
    res = essential_residual(E)
    return (res.det <= tol) & (res.cubic <= tol)


def require_essential(En, tol=DEFAULT_TOL):
    """Raise ValueError unless every member of ``En`` (from :func:`normalized`) is essential within ``tol``."""
    x, lead = _kernel.to_rows(En)
    require_essential_rows(x, lead, tol)


def require_essential_rows(x, lead, tol, g=None):
    """:func:`require_essential` on the scaled rows of :mod:`horn._kernel` (``g``: their Gram entries)."""
    res = _residuals(x, lead, g)
    require_small(res.det, res.cubic, tol)


def require_small(det, cubic, tol):
    """Raise unless both residuals are at most ``tol``; scalars (one matrix) or arrays (a stack)."""
    worst = np.asarray(np.maximum(det, cubic))
    bad = ~(worst <= tol)
    if bad.any():
        raise ValueError(
            f"E is not an essential matrix within tol={tol:g}: scale-free residual "
            f"{worst[bad].max():.3g}{_where(bad)}; project it onto the essential matrices first, "
            "raise tol, or pass check=False to skip this test")

