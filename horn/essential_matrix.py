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

    Section 2's constraint on an essential matrix is ``det E = 0``.  Every member is computed
    by the same correctly rounded multiplications and subtractions in a fixed order, so the
    result, exact zeros included, is the same bit for bit on every machine.
    ``np.linalg.det`` is LAPACK's LU factorization instead, whose operations depend on the
    machine's BLAS kernel: on a singular matrix the two give different rounding noise, and
    whether it is exactly zero differs from one machine to the next.  The products are formed on
    numbers with an exponent of their own (``horn._elementwise.Wide``), so the result is bit for bit
    what the same formula gives in float64 arithmetic with an unbounded exponent range, rounded into
    float64's range at the end: entries of any sizes (``diag(1e150, 1e-150, 1)``) lose nothing to
    underflow or overflow on the way.

    Parameters
    ----------
    E : array_like, shape (..., 3, 3)

    Returns
    -------
    d : ndarray, shape (...)

    Raises
    ------
    ValueError
        If a determinant is too large for float64.

    Examples
    --------
    >>> float(det([[1, 2, 3], [4, 5, 6], [7, 8, 10]]))
    -3.0
    >>> float(det(essential([1, 2, 3], np.eye(3))))  # integer entries: exactly 0
    0.0
    """
    d = _kernel.det(ew.wide_entries(v.matrices(E)))     # no product can over- or underflow
    return v.unscaled(d.m, d.e, "det E", ())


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
        ``rank_one``: how far eq 12's matrix ``N = 1/2 Tr(E E^T) I - E E^T`` is from the
        outer product ``b b^T`` of the baseline that eq 13 reads off it,
        ``|N - b b^T|_F / (sqrt(2) Tr N)``;
        ``cubic``: ``|2 E E^T E - Tr(E E^T) E|_F / |E|_F^3``.
        All are zero exactly for the essential matrices, and unchanged when ``E`` is
        multiplied by any non-zero number.  :func:`is_essential` and the check of
        :func:`horn.decompose` use ``det`` and ``rank_one``; when ``det E = 0``,
        ``rank_one`` is at least ``cubic``.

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
    x, s, e, lead = v.scaled_rows(v.matrices(E))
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

    Examples
    --------
    >>> bool(is_essential(skew([0, 0, 1e-150])))
    True
    >>> bool(is_essential([[1, 0, 0], [0, 1, 0], [0, 0, 1e-3]]))
    False
    """
    tol = v.tolerance(tol)
    res = essential_residual(E)
    return (res.det <= tol) & (res.rank_one <= tol)
