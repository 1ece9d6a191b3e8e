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

:func:`rotation_from_essential` is the readable path, eq 24 in matrix form; :func:`horn.decompose`
runs the kernel path (:func:`horn._kernel.rotations`), and ``tests/package/test_orientation.py``
checks that they agree.
"""
import numpy as np

from . import _elementwise as ew
from . import _kernel
from . import _validate as v
from .baseline_columns import _column_crosses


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

    Raises
    ------
    ValueError
        For a wrong shape, NaN or inf, or entries too large for float64.

    Examples
    --------
    >>> cofactors([[1, 2, 3], [4, 5, 6], [7, 8, 10]])
    array([[  2.,   2.,  -3.],
           [  4., -11.,   6.],
           [ -3.,   6.,  -3.]])
    """
    return _cofactors(v.matrices(E))


def _cofactors(E):
    """:func:`cofactors` of a validated finite float64 (..., 3, 3) array."""
    return ew.transpose(_column_crosses(E))


def rotation_from_essential(E, b, tol=v.DEFAULT_TOL, check=True):
    """The rotation that pairs with baseline ``b``: ``R = (C - B E) / (b . b)`` (eq 24).

    The readable path: eq 24 in matrix form.

    Parameters
    ----------
    E : array_like, shape (..., 3, 3)
        Essential matrix or stack.
    b : array_like, shape (..., 3)
        One of the two baselines of ``E`` (either sign), at the scale of ``E``,
        for example from :func:`horn.baseline_from_essential`.  Leading dimensions broadcast.
    tol : float
        Accepted scale-free residuals: of ``E`` as an essential matrix, and of
        ``b b^T`` against eq 12 (the ``rank_one`` residual with this ``b``).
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
    >>> np.allclose(rotation_from_essential(E, [0, 0, 2.0]), R)
    True
    >>> np.allclose(rotation_from_essential(E, [0, 0, -2.0]), flip([0, 0, 1]) @ R)  # eq 29
    True
    """
    E, tol = v.matrices(E, finite=False), v.tolerance(tol)
    v.essential_rows(E, tol, check)       # every test of E, the essential one included, before those of b
    b = v.vectors(b, "b", nonzero="a zero baseline fixes no rotation")
    return _rotation_from_essential(E, b, tol, check)


def _rotation_from_essential(E, b, tol=v.DEFAULT_TOL, check=True):
    """:func:`rotation_from_essential` of an ``E`` that passed the door's tests and a validated ``b``; tests ``b``."""
    x, _, e, lead = v.scaled_rows(E)
    bs, k = v.scaled(b, (-1,))            # b = bs 2^kb; at the scale of E (entries in [1/2, 1)) it is bs 2^k
    k = k - e.reshape(lead + (1,))
    En = x.T.reshape(lead + (3, 3))
    if check:     # a baseline of E at that scale has |b| < 2: a much longer one is refused unsquared
        long = ~(k[..., 0] <= 2)
        bn = np.ldexp(bs, np.where(long[..., None], 0, k))
        gap = np.where(long, np.inf, _kernel.rank_one_residual(_kernel.gram(ew.entries(En)), ew.components(bn)))
        bad = ~(gap <= tol)
        v.require(bad, f"b is not a baseline of E: b b^T differs from 1/2 Tr(E E^T) I - E E^T by {v.first(gap, bad):.3g} "
                       f"(scale-free), over tol={tol:g}{{at}}")
    k = k[..., None]                      # R = (C 2^-k - Bs E) 2^-k / (bs . bs): no b . b to overflow
    with np.errstate(all="ignore"):
        R = np.ldexp(np.ldexp(ew.transpose(ew.column_crosses(En)), -k) - ew.matmul(ew.skew(bs), En), -k) \
            / ew.dot(bs, bs)[..., None, None]
    v.require(~np.isfinite(R).all(axis=(-2, -1)), "b is far too long or too short for E, so eq 24 gives no finite R{at}")
    return R
