"""Chapter *An alternative way to the baseline* (eqs 14-18).

With ``R = (r1 r2 r3)`` the columns of ``E = B R`` are ``e_i = b x r_i``
(eq 14), all orthogonal to ``b``.  The cross product of two of them is parallel
to ``b`` (eqs 15-16)::

    e2 x e3 = (r1 . b) b,   e3 x e1 = (r2 . b) b,   e1 x e2 = (r3 . b) b

and ``|e1|^2 + |e2|^2 + |e3|^2 = 2 (b . b)`` (eq 17) fixes the length (eq 18).
"""
import numpy as np

from . import _elementwise as ew
from . import _kernel
from . import _validate as v


def column_crosses(E):
    """The cross products of pairs of columns of ``E`` (eqs 15-16), one per row.

    Parameters
    ----------
    E : array_like, shape (..., 3, 3)

    Returns
    -------
    C : ndarray, shape (..., 3, 3)
        Row 0 is ``e2 x e3``, row 1 is ``e3 x e1``, row 2 is ``e1 x e2``.  For
        ``E = B R`` row ``i`` equals ``(r_i . b) b`` (eqs 15-16).  This matrix
        is the adjugate of ``E``, the paper's ``Cofactors(E)`` of eq 19; see
        :func:`horn.cofactors` for its transpose.  Computed on numbers with an exponent
        of their own, so it is bit for bit what the formula gives in float64 arithmetic
        with an unbounded exponent range, rounded into float64's range at the end.

    Raises
    ------
    ValueError
        For a wrong shape, NaN or inf, or entries too large for float64.

    Examples
    --------
    >>> b = np.array([1.0, 2.0, 2.0]); R = rodrigues([0, 1, 0], 0.4)
    >>> C = column_crosses(essential(b, R))
    >>> np.allclose(C, np.outer(R.T @ b, b))
    True
    """
    return _column_crosses(v.matrices(E))


def _column_crosses(E):
    """:func:`column_crosses` of a validated finite float64 (..., 3, 3) array."""
    crosses = _kernel.column_crosses(ew.wide_entries(E))    # no product can over- or underflow
    m = ew.matrix([x.m for c in crosses for x in c])
    e = ew.matrix([x.e for c in crosses for x in c])
    return v.unscaled(m, e, "a column cross product", (-2, -1))


def baseline_from_columns(E, tol=v.DEFAULT_TOL, check=True):
    """The baseline from the largest cross product of two columns of ``E`` (eqs 15-18).

    Parameters
    ----------
    E : array_like, shape (..., 3, 3)
    tol, check
        As in :func:`horn.baseline_outer`.

    Returns
    -------
    b : ndarray, shape (..., 3)
        The largest of the three cross products, scaled to length
        ``sqrt(1/2 Tr(E E^T))`` (eq 18), with the sign rule of
        :func:`horn.baseline_from_essential`; the two functions agree.

    Raises
    ------
    ValueError
        As :func:`horn.baseline_outer`, and for a matrix of rank below 2 (no pair of
        columns fixes a direction) when ``check`` is off.

    Examples
    --------
    >>> E = essential([0.3, -2.0, 1.0], rodrigues([1, 2, 3], 2.0))
    >>> baseline_from_columns(E).round(12)
    array([-0.3,  2. , -1. ])
    """
    E, tol = v.matrices(E, finite=False), v.tolerance(tol)
    return _baseline_from_columns(E, tol, check)


def _baseline_from_columns(E, tol=v.DEFAULT_TOL, check=True):
    """:func:`baseline_from_columns` of a float64 (..., 3, 3) array and checked ``tol``; tests the values of ``E``."""
    x, _, e, lead, _ = v.essential_rows(E, tol, check)
    En = x.T.reshape(lead + (3, 3))
    C = ew.column_crosses(En)
    n2 = np.stack([ew.dot(C[..., k, :], C[..., k, :]) for k in range(3)], -1)
    k = np.argmax(n2, axis=-1)[..., None]
    best = np.take_along_axis(n2, k, axis=-1)
    v.require(best[..., 0] == 0, "E has rank below 2, so no pair of its columns fixes a baseline{at}")
    c = np.take_along_axis(C, k[..., None], axis=-2)[..., 0, :]
    half_trace = 0.5 * ew.trace(ew.matmul(En, ew.transpose(En)))
    b = ew.sign_rule(v.unit(c) * np.sqrt(half_trace[..., None]))     # no division by a |c|^2 that may underflow
    out = v.unscaled(b, e.reshape(lead + (1,)), "b", (-1,))
    return out
