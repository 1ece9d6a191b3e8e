"""Chapter *Horn and the SVD method*: the Hartley-Zisserman decomposition, as a reference.

With ``E = s U diag(1, 1, 0) V^T`` (``det U = det V = +1``, which flipping the
third singular vectors allows because the third singular value is zero) and
``W`` the quarter-turn about z, the baseline is ``b = s u3`` and::

    E = B (U W^T V^T) = (-B) (U W V^T)

This is the method of OpenCV's ``decomposeEssentialMat`` and of COLMAP.
"""
import numpy as np

from . import _elementwise as ew
from . import _validate as v
from .solutions import Solutions

_W = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])


def svd_decompose(E, tol=v.DEFAULT_TOL, check=True):
    """The two decompositions of ``E`` by the singular value decomposition.

    Parameters
    ----------
    E, tol, check
        As in :func:`horn.decompose`.

    Returns
    -------
    Solutions
        The same form and order as :func:`horn.decompose`: solution 0 is
        ``(b, R_+)`` with the component of ``b`` of largest magnitude positive,
        solution 1 is ``(-b, R_-)``.  ``|b|`` is the mean of the two non-zero
        singular values.

    Raises
    ------
    ValueError
        As :func:`horn.decompose`.

    Examples
    --------
    >>> E = essential([1.0, 2.0, -0.5], rodrigues([1, 0, 1], 1.0))
    >>> s, h = svd_decompose(E), decompose(E)
    >>> np.allclose(s.b, h.b) and np.allclose(s.R, h.R)
    True
    """
    E, tol = v.matrices(E, finite=False), v.tolerance(tol)
    return _svd_decompose(E, tol, check)


def _svd_decompose(E, tol=v.DEFAULT_TOL, check=True):
    """:func:`svd_decompose` of a float64 (..., 3, 3) array and a checked ``tol``; it tests the values of ``E``."""
    x, _, e, lead, _ = v.essential_rows(E, tol, check)
    U, S, Vt = np.linalg.svd(x.T.reshape(lead + (3, 3)))
    U[..., :, 2] *= np.where(np.linalg.det(U) < 0, -1.0, 1.0)[..., None]
    Vt[..., 2, :] *= np.where(np.linalg.det(Vt) < 0, -1.0, 1.0)[..., None]
    b = (0.5 * (S[..., 0] + S[..., 1]))[..., None] * U[..., :, 2]
    Ra = ew.matmul(ew.matmul(U, _W.T), Vt)   # pairs with +b
    Rb = ew.matmul(ew.matmul(U, _W), Vt)     # pairs with -b
    flipped = ew.sign_rule(b)
    neg = (flipped != b).any(axis=-1)[..., None]
    Rp = np.where(neg[..., None], Rb, Ra)
    Rm = np.where(neg[..., None], Ra, Rb)
    b = v.unscaled(flipped, e.reshape(lead + (1,)), "b", (-1,))
    return Solutions(b=np.stack([b, -b], axis=-2), R=np.stack([Rp, Rm], axis=-3))
