"""Chapter *The essential matrix and its constraints*.

Nine entries, six degrees of freedom: an essential matrix satisfies three polynomial
constraints.  One is ``det E = 0`` (section 2); all of them together are the cubic matrix
identity ``2 E E^T E - Tr(E E^T) E = 0``.  Equivalently, eq 12's matrix
``1/2 Tr(E E^T) I - E E^T`` is the outer product ``b b^T`` of one vector: the check that
:func:`horn.decompose` makes, on numbers it computes anyway.
"""
from typing import NamedTuple

from . import _elementwise as ew
from . import _kernel
from . import _validate as v


class Residual(NamedTuple):
    """Scale-free residuals of the essential-matrix constraints, each of shape (...)."""

    det: object
    """``|det E| / |E|_F^3``."""
    rank_one: object
    """``|N - b b^T|_F / (sqrt(2) Tr N)`` with ``N = 1/2 Tr(E E^T) I - E E^T`` and ``b`` from eq 13."""
    cubic: object
    """``|2 E E^T E - Tr(E E^T) E|_F / |E|_F^3``."""


def det(E):
    """The determinant of ``E`` as the triple product of its columns, ``e1 . (e2 x e3)``.

    Section 2's constraint on an essential matrix is ``det E = 0``.  The operations are fixed, so the result,
    exact zeros included, is the same on every machine (``np.linalg.det`` is not), and the products are formed
    with an exponent of their own, so entries of any sizes lose nothing to under- or overflow on the way.
    Chapter 05 says why: :ref:`essential-residuals`.

    Parameters
    ----------
    E : array_like, shape (..., 3, 3)

    Returns
    -------
    d : ndarray, shape (...)
        Bit for bit what the formula gives in float64 with an unbounded exponent range, rounded at the end.

    Raises
    ------
    ValueError
        For a wrong shape, NaN or inf, or a determinant too large for float64.

    Examples
    --------
    >>> float(det([[1, 2, 3], [4, 5, 6], [7, 8, 10]]))
    -3.0
    >>> float(det(essential([1, 2, 3], np.eye(3))))  # integer entries: exactly 0
    0.0
    >>> float(det(np.diag([1e150, 1e-150, 1e-300])))  # no underflow on the way
    1e-300
    """
    return _det(v.matrices(E))


def _det(E):
    """:func:`det` of a validated finite float64 (..., 3, 3) array."""
    d = _kernel.det(ew.wide_entries(E))     # no product can over- or underflow
    return v.unscaled(d.m, d.e, "det E", ())


def essential_residual(E):
    """How far ``E`` is from an essential matrix, independent of its scale.

    Chapter 05 defines the residuals and proves ``rank_one >= cubic`` where ``det E = 0``: :ref:`essential-residuals`.

    Parameters
    ----------
    E : array_like, shape (..., 3, 3)
        Not the zero matrix.

    Returns
    -------
    Residual
        ``det``: ``|det E| / |E|_F^3`` (section 2); ``rank_one``: ``|N - b b^T|_F / (sqrt(2) Tr N)``, how far
        eq 12's ``N = 1/2 Tr(E E^T) I - E E^T`` is from the outer product of the ``b`` that eq 13 reads off it;
        ``cubic``: ``|2 E E^T E - Tr(E E^T) E|_F / |E|_F^3``.  All are zero exactly for the essential matrices
        and unchanged when ``E`` is multiplied by any non-zero number; :func:`is_essential` and the check of
        :func:`horn.decompose` use ``det`` and ``rank_one``.

    Raises
    ------
    ValueError
        For a wrong shape, NaN or inf entries, or the zero matrix.

    Examples
    --------
    >>> E = essential([1.0, 2.0, 2.0], rodrigues([0, 0, 1], 0.3))
    >>> bool(max(essential_residual(E)) < 1e-15)
    True
    >>> [round(float(x), 6) for x in essential_residual(np.diag([1.0, 0.5, 0.0]))]
    [0.0, 0.6, 0.6]
    """
    return _essential_residual(v.matrices(E))


def _essential_residual(E):
    """:func:`essential_residual` of a validated finite float64 (..., 3, 3) array; it refuses zero members."""
    x, s, e, lead = v.scaled_rows(E)
    v.settle(v.matrix_problems(s, lead), lead, "raise")
    g = _kernel.gram(x)
    return Residual(det=_kernel.det_residual(_kernel.det(x), g).reshape(lead),
                    rank_one=_kernel.rank_one_residual(g, _kernel.baseline(g)).reshape(lead),
                    cubic=_kernel.cubic_residual(x, g).reshape(lead))


def is_essential(E, tol=v.DEFAULT_TOL):
    """Whether ``E`` is an essential matrix within ``tol``: what :func:`horn.decompose` checks.

    Parameters
    ----------
    E : array_like, shape (..., 3, 3)
    tol : float
        Bound on the ``det`` and ``rank_one`` residuals of :func:`essential_residual`.

    Returns
    -------
    ok : bool or ndarray of bool, shape (...)

    Raises
    ------
    ValueError
        For a wrong shape, NaN or inf, or the zero matrix.

    Examples
    --------
    >>> bool(is_essential(skew([0, 0, 1e-150])))
    True
    >>> bool(is_essential([[1, 0, 0], [0, 1, 0], [0, 0, 1e-3]]))
    False
    """
    tol = v.tolerance(tol)
    return _is_essential(v.matrices(E), tol)


def _is_essential(E, tol=v.DEFAULT_TOL):
    """:func:`is_essential` of a validated finite float64 (..., 3, 3) array and a checked ``tol``; refuses zero."""
    res = _essential_residual(E)
    return (res.det <= tol) & (res.rank_one <= tol)
