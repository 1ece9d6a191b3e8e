"""Chapter *Recovering the orientation* (eqs 19-24).

The matrix of cofactors of ``E`` is built from cross products of its columns
(eq 19), and for ``E = B R`` it is ``b b^T R`` (eqs 20-22, transposed as
discussed below).  With ``B E = B^2 R = b b^T R - (b . b) R`` (eq 23)::

    (b . b) R = Cofactors(E)^T - B E                       (eq 24)

Which matrix is meant: the paper's eq 19 writes ``Cofactors(E)`` as the matrix
whose *rows* are ``e2 x e3, e3 x e1, e1 x e2``.  That matrix is the adjugate
``adj(E)``; its transpose, with those cross products as *columns*, is the
cofactor matrix ``C`` in the usual sense (``C_ij = (-1)^(i+j) M_ij``, sympy's
``Matrix.cofactor_matrix()``).  Eq 24 holds with ``Cofactors(E)^T = C``, so
here it reads ``(b . b) R = cofactors(E) - B E``.
"""
import numpy as np

from ._array import DEFAULT_TOL, _where, as_matrices, as_vectors, dot, matmul, max_abs, require_nonzero, transpose
from .baseline import _outer_of, _prepare
from .columns import _crosses
from .coplanarity import _skew


def cofactors(E):
    """The cofactor matrix ``C`` of ``E``, from cross products of its columns (eq 19).

    Parameters
    ----------
    E : array_like, shape (..., 3, 3)
        Any real 3x3 matrices; singular ones (every essential matrix) included,
        since no inverse is formed.

    Returns
    -------
    C : ndarray, shape (..., 3, 3)
        ``C[i, j] = (-1)**(i + j)`` times the minor of ``E[i, j]``: the same
        matrix as sympy's ``Matrix.cofactor_matrix()``.  Its columns are
        ``e2 x e3, e3 x e1, e1 x e2``.  Its transpose is the adjugate
        (sympy's ``Matrix.adjugate()``), which is what the paper's eq 19 calls
        ``Cofactors(E)``; so the paper's ``Cofactors(E)^T`` in eq 24 is ``C``.
        For ``E = B R``, ``C = b b^T R`` (eq 22 transposed).

    Examples
    --------
    >>> cofactors([[1, 2, 3], [4, 5, 6], [7, 8, 10]])
    array([[  2.,   2.,  -3.],
           [  4., -11.,   6.],
           [ -3.,   6.,  -3.]])
    """
    return transpose(_crosses(as_matrices(E)))


def rotation(E, b, tol=DEFAULT_TOL, check=True):
    """The rotation that pairs with baseline ``b``: ``R = (C - B E) / (b . b)`` (eq 24).

    Parameters
    ----------
    E : array_like, shape (..., 3, 3)
        Essential matrix or stack.
    b : array_like, shape (..., 3)
        One of the two baselines of ``E`` (either sign), at the scale of ``E``,
        for example from :func:`horn.baseline`.  Leading dimensions broadcast.
    tol : float
        Accepted scale-free residuals: of ``E`` as an essential matrix, and of
        ``b b^T`` against eq 12.
    check : bool
        Set False to skip both tests.

    Returns
    -------
    R : ndarray, shape (..., 3, 3)
        ``R_+`` for ``+b``; passing ``-b`` gives the other solution ``R_-``
        (eq 25).

    Examples
    --------
    >>> R = rodrigues([1, 0, 0], 0.7); E = essential([0, 0, 2.0], R)
    >>> np.allclose(rotation(E, [0, 0, 2.0]), R)
    True
    >>> np.allclose(rotation(E, [0, 0, -2.0]), flip([0, 0, 1]) @ R)  # eq 29
    True
    """
    _, s, En = _prepare(E, tol, check)
    b = as_vectors(b, "b")
    require_nonzero(b, "b", "a zero baseline fixes no rotation")
    bn = b / s[..., 0]
    if check:
        M = _outer_of(En)
        gap = np.abs(bn[..., :, None] * bn[..., None, :] - M).max(axis=(-2, -1)) / max_abs(M, (-2, -1))[..., 0, 0]
        bad = ~(gap <= tol)
        if bad.any():
            raise ValueError(f"b is not a baseline of E: |b b^T - (1/2 Tr(E E^T) I - E E^T)| is "
                             f"{gap[bad].max():.3g} of its largest entry, over tol={tol:g}{_where(bad)}")
    return _rotation_of(En, bn)


def _rotation_of(En, bn):
    """Eq 24 on E / s and b / s."""
    return (transpose(_crosses(En)) - matmul(_skew(bn), En)) / dot(bn, bn)[..., None, None]
