"""Chapter *Recovering the baseline* (eqs 7-13).

Because ``E E^T = B R R^T B^T = -B^2`` (eq 7) and ``B^2 = b b^T - (b . b) I``
(eq 9), the outer product of the baseline with itself is a linear function of
``E E^T`` (eq 12)::

    b b^T = 1/2 Tr(E E^T) I - E E^T

Every row of ``b b^T`` is parallel to ``b`` (eq 13); the one with the largest
diagonal element is the accurate one to divide by the square root of that
element.

:func:`baseline_outer` is the readable path: eq 12 in matrix form, as the chapter writes it.
:func:`baseline_from_essential` is the kernel path that :func:`horn.decompose` runs
(:func:`horn._kernel.baseline`); ``tests/package/test_baseline.py`` checks that they agree.
"""
import numpy as np

from . import _elementwise as ew
from . import _kernel
from . import _validate as v


def baseline_outer(E, tol=v.DEFAULT_TOL, check=True):
    """The matrix ``b b^T = 1/2 Tr(E E^T) I - E E^T`` (eq 12, shown in eq 13).

    The readable path: eq 12 in matrix form, on ``E`` scaled by a power of two (:ref:`baseline-scaling`).

    Parameters
    ----------
    E : array_like, shape (..., 3, 3)
        Essential matrix or stack of them.
    tol, check : float, bool
        ``tol`` bounds the scale-free essential residuals (:func:`horn.essential_residual`); ``check=False``
        skips that test (shape, NaN/inf and the zero matrix are always checked).

    Returns
    -------
    bbT : ndarray, shape (..., 3, 3)
        In the units of ``E`` squared.

    Raises
    ------
    ValueError
        For a wrong shape, NaN or inf, the zero matrix, a matrix that is not essential within ``tol``
        (with ``check``), or entries too large for float64 (beyond about 1e154 in ``E``), naming the member.

    Examples
    --------
    >>> E = essential([1.0, 2.0, 2.0], rodrigues([1, 1, 0], 0.5))
    >>> np.round(baseline_outer(E), 12)
    array([[1., 2., 2.],
           [2., 4., 4.],
           [2., 4., 4.]])
    """
    E, tol = v.matrices(E, finite=False), v.tolerance(tol)
    return _baseline_outer(E, tol, check)


def _baseline_outer(E, tol=v.DEFAULT_TOL, check=True):
    """:func:`baseline_outer` of a float64 (..., 3, 3) array and a checked ``tol``; it tests the values of ``E``."""
    x, _, e, lead, _ = v.essential_rows(E, tol, check)
    En = x.T.reshape(lead + (3, 3))
    EEt = ew.matmul(En, ew.transpose(En))
    N = 0.5 * ew.trace(EEt)[..., None, None] * np.eye(3) - EEt
    out = v.unscaled(N, 2 * e.reshape(lead + (1, 1)), "b b^T", (-2, -1))
    return out


def baseline_from_essential(E, tol=v.DEFAULT_TOL, check=True):
    """The baseline ``b`` of an essential matrix ``E = B R``, one of the two signs (eqs 12-13).

    The kernel path of :func:`horn.decompose`: the row of ``b b^T`` with the largest diagonal element, divided
    by the square root of that element, on ``E`` scaled by a power of two, so that entries near 1e-300 or
    1e300 neither under- nor overflow.  Chapter 06 says why: :ref:`baseline-scaling`.
    :func:`horn.baseline_from_columns` is the other way (eqs 14-18).

    Parameters
    ----------
    E : array_like, shape (..., 3, 3)
        Essential matrix or stack of them; lists and integer arrays are accepted.
    tol, check
        As in :func:`baseline_outer`.

    Returns
    -------
    b : ndarray, shape (..., 3)
        ``|b| = sqrt(1/2 Tr(E E^T))``, so ``b`` scales with ``E``; of ``+b`` and ``-b`` the one whose
        component of largest magnitude is positive (the sign rule).

    Raises
    ------
    ValueError
        As :func:`baseline_outer`; ``b`` is too large for float64 only for entries of ``E`` near 1.8e308.

    Examples
    --------
    >>> E = essential([0.3, -2.0, 1.0], rodrigues([1, 2, 3], 2.0))
    >>> baseline_from_essential(E).round(12)
    array([-0.3,  2. , -1. ])
    """
    E, tol = v.matrices(E, finite=False), v.tolerance(tol)
    return _baseline_from_essential(E, tol, check)


def _baseline_from_essential(E, tol=v.DEFAULT_TOL, check=True):
    """:func:`baseline_from_essential` of a float64 (..., 3, 3) array and checked ``tol``; tests the values of ``E``."""
    x, _, e, lead, _ = v.essential_rows(E, tol, check)
    b = np.stack(_kernel.baseline(_kernel.gram(x)), axis=-1).reshape(lead + (3,))
    out = v.unscaled(b, e.reshape(lead + (1,)), "b", (-1,))
    return out
