"""Chapter *An alternative way to the baseline* (eqs 14-18).

With ``R = (r1 r2 r3)`` the columns of ``E = B R`` are ``e_i = b x r_i``
(eq 14), all orthogonal to ``b``.  The cross product of two of them is parallel
to ``b`` (eqs 15-16)::

    e2 x e3 = (r1 . b) b,   e3 x e1 = (r2 . b) b,   e1 x e2 = (r3 . b) b

and ``|e1|^2 + |e2|^2 + |e3|^2 = 2 (b . b)`` (eq 17) fixes the length (eq 18).
"""
import numpy as np

from ._array import _where, as_matrices, cross, dot, matmul, trace, transpose
from .baseline import canonical_sign


def _crosses(E):
    """Rows e2 x e3, e3 x e1, e1 x e2 of an already validated (..., 3, 3) array."""
    e1, e2, e3 = E[..., :, 0], E[..., :, 1], E[..., :, 2]
    return np.stack([cross(e2, e3), cross(e3, e1), cross(e1, e2)], axis=-2)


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
        :func:`horn.cofactors` for its transpose.

    Examples
    --------
    >>> b = np.array([1.0, 2.0, 2.0]); R = rodrigues([0, 1, 0], 0.4)
    >>> C = column_crosses(essential(b, R))
    >>> np.allclose(C, np.outer(R.T @ b, b))
    True
    """
    return _crosses(as_matrices(E))


def _columns(En):
    """Eq 18 on E / s: the largest pairwise column cross product, scaled."""
    C = _crosses(En)
    n2 = np.stack([dot(C[..., 0, :], C[..., 0, :]),
                   dot(C[..., 1, :], C[..., 1, :]),
                   dot(C[..., 2, :], C[..., 2, :])], -1)
    k = np.argmax(n2, axis=-1)[..., None]
    best = np.take_along_axis(n2, k, axis=-1)
    flat = best[..., 0] == 0
    if flat.any():
        raise ValueError(f"E has rank below 2, so no pair of its columns fixes a baseline{_where(flat)}")
    c = np.take_along_axis(C, k[..., None], axis=-2)[..., 0, :]
    half_trace = 0.5 * trace(matmul(En, transpose(En)))
    return canonical_sign(c * np.sqrt(half_trace[..., None] / best))
