"""Chapter *Recovering the baseline* (eqs 7-13).

Because ``E E^T = B R R^T B^T = -B^2`` (eq 7) and ``B^2 = b b^T - (b . b) I``
(eq 9), the outer product of the baseline with itself is a linear function of
``E E^T`` (eq 12)::

    b b^T = 1/2 Tr(E E^T) I - E E^T

Every row of ``b b^T`` is parallel to ``b`` (eq 13); the one with the largest
diagonal element is the accurate one to divide by the square root of that
element.
"""
import numpy as np

from . import _kernel
from ._array import DEFAULT_TOL, matmul, trace, transpose
from .constraints import normalized, require_essential


def _prepare(E, tol, check):
    """Validated E, its largest entry s (..., 1, 1) and E / s."""
    E, s, En = normalized(E)
    if check:
        require_essential(En, tol)
    return E, s, En


def _outer_of(En):
    """Eq 12 on an already validated matrix."""
    EEt = matmul(En, transpose(En))
    return 0.5 * trace(EEt)[..., None, None] * np.eye(3) - EEt


def canonical_sign(b):
    """Flip each vector so that its component of largest magnitude is positive.

    Ties are broken toward the lowest index, as ``argmax`` breaks them.
    """
    k = np.argmax(np.abs(b), axis=-1)[..., None]
    lead = np.take_along_axis(b, k, axis=-1)
    return np.where(lead < 0, -b, b)


def baseline_outer(E, tol=DEFAULT_TOL, check=True):
    """The matrix ``b b^T = 1/2 Tr(E E^T) I - E E^T`` (eq 12, shown in eq 13).

    Parameters
    ----------
    E : array_like, shape (..., 3, 3)
        Essential matrix or stack of them.
    tol : float
        Accepted scale-free essential residual (see :func:`horn.essential_residual`).
    check : bool
        Set False to skip the essential test (shape, finiteness and the zero
        matrix are always checked).

    Returns
    -------
    bbT : ndarray, shape (..., 3, 3)
        In the units of ``E`` squared; entries above about 1e154 overflow, and
        :func:`baseline` avoids forming this product at full scale for that reason.

    Examples
    --------
    >>> E = essential([1.0, 2.0, 2.0], rodrigues([1, 1, 0], 0.5))
    >>> np.round(baseline_outer(E), 12)
    array([[1., 2., 2.],
           [2., 4., 4.],
           [2., 4., 4.]])
    """
    _, s, En = _prepare(E, tol, check)
    return s**2 * _outer_of(En)


def baseline(E, method="rows", tol=DEFAULT_TOL, check=True):
    """The baseline ``b`` of an essential matrix ``E = B R``, one of the two signs.

    Parameters
    ----------
    E : array_like, shape (..., 3, 3)
        Essential matrix or stack of them; lists and integer arrays are accepted.
    method : {"rows", "columns"}
        ``"rows"``: the largest row of ``b b^T`` (eq 12), divided by the square
        root of its diagonal element (the rule below eq 13).
        ``"columns"``: the largest of the cross products of pairs of columns of
        ``E`` (eqs 15-16), scaled to length ``sqrt(1/2 Tr(E E^T))`` (eq 18).
    tol, check
        As in :func:`baseline_outer`.

    Returns
    -------
    b : ndarray, shape (..., 3)
        ``|b| = sqrt(1/2 Tr(E E^T))``, so ``b`` scales with ``E``.  Of the two
        solutions ``+b`` and ``-b`` this returns the one whose component of
        largest magnitude is positive; both methods follow that rule.

    Notes
    -----
    ``E`` is divided by its largest entry before any product is formed and ``b``
    is scaled back at the end, so entries near 1e-150 or 1e150 neither
    underflow nor overflow.

    Examples
    --------
    >>> E = essential([0.3, -2.0, 1.0], rodrigues([1, 2, 3], 2.0))
    >>> baseline(E).round(12)
    array([-0.3,  2. , -1. ])
    >>> baseline(E, method="columns").round(12)
    array([-0.3,  2. , -1. ])
    """
    if method not in ("rows", "columns"):
        raise ValueError(f"method must be 'rows' or 'columns', got {method!r}")
    _, s, En = _prepare(E, tol, check)
    if method == "rows":
        x, lead = _kernel.to_rows(En)
        return np.stack(_kernel.baseline(x), axis=-1).reshape(lead + (3,)) * s[..., 0]
    from .columns import _columns
    return s[..., 0] * _columns(En)
