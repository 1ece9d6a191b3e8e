"""Chapter *The coplanarity condition* (eqs 1-5 and 6).

The rays to a scene point from the two centres of projection and the baseline
lie in one plane.  With ``l`` the left ray, ``r`` the right ray in right camera
coordinates, ``b`` the baseline and ``R`` the rotation taking right camera
coordinates to left ones (``r' = R r``), the plane condition is the triple
product ``l . (b x R r) = 0`` (eq 3), that is ``l^T B R r = l^T E r = 0``
(eqs 4-5) with ``B`` the matrix of ``v -> b x v``.
"""
import numpy as np

from . import _elementwise as ew
from . import _kernel
from . import _validate as v


def skew(b):
    """The skew-symmetric matrix ``B`` with ``B v = b x v`` for every ``v``.

    Parameters
    ----------
    b : array_like, shape (..., 3)
        One vector or a stack of vectors.

    Returns
    -------
    B : ndarray, shape (..., 3, 3)

    Notes
    -----
    Defined in the paper just below eq 4 and used in eq 6.

    Raises
    ------
    ValueError
        For a wrong shape, or NaN or inf entries.

    Examples
    --------
    >>> skew([1, 2, 3])
    array([[ 0., -3.,  2.],
           [ 3.,  0., -1.],
           [-2.,  1.,  0.]])
    >>> skew([1, 2, 3]) @ [4, 5, 6] == np.cross([1, 2, 3], [4, 5, 6])
    array([ True,  True,  True])
    """
    return _skew(v.vectors(b, "b"))


def _skew(b):
    """:func:`skew` of validated finite float64 (..., 3) vectors."""
    return ew.skew(b)


def unskew(B, tol=v.DEFAULT_TOL):
    """The vector ``b`` of a skew-symmetric matrix ``B`` (the inverse of :func:`skew`).

    Parameters
    ----------
    B : array_like, shape (..., 3, 3)
    tol : float
        Largest accepted ``|B + B^T|``, relative to the largest entry of ``B``.

    Returns
    -------
    b : ndarray, shape (..., 3)

    Raises
    ------
    ValueError
        If a member of ``B`` is not skew-symmetric within ``tol``; the message names it.

    Examples
    --------
    >>> unskew([[0, -3, 2], [3, 0, -1], [-2, 1, 0]])
    array([1., 2., 3.])
    """
    B = v.matrices(B, "B")
    tol = v.tolerance(tol)
    Bs, _ = v.scaled(B, (-2, -1))                       # |B + B^T| cannot overflow
    big = np.abs(Bs).max(axis=(-2, -1))
    sym = np.abs(Bs + ew.transpose(Bs)).max(axis=(-2, -1)) / np.where(big > 0, big, 1.0)
    bad = ~(sym <= tol)
    v.require(bad, f"B is not skew-symmetric within tol={tol:g}: |B + B^T| is {v.first(sym, bad):.3g} of its largest "
                   "entry{at}")
    A = B - (0.5 * B + 0.5 * ew.transpose(B))   # the skew part, with no overflow; exactly B where B is skew (subnormals kept)
    return np.stack([A[..., 2, 1], A[..., 0, 2], A[..., 1, 0]], -1)


def essential(b, R, tol=v.DEFAULT_TOL):
    """The essential matrix ``E = B R`` (eq 6).

    Parameters
    ----------
    b : array_like, shape (..., 3)
        Baseline: the right centre of projection in left camera coordinates.
    R : array_like, shape (..., 3, 3)
        Rotation taking right camera coordinates to left camera coordinates.
        The leading dimensions of ``b`` and ``R`` broadcast.
    tol : float
        ``R`` must be orthonormal with determinant +1 within this tolerance.

    Returns
    -------
    E : ndarray, shape (..., 3, 3)

    Raises
    ------
    ValueError
        If ``R`` is not a rotation within ``tol`` (NaN entries included), or an entry of ``E``
        is too large for float64.

    Examples
    --------
    A sideways baseline and no rotation give the classic rectified-stereo matrix:

    >>> essential([1, 0, 0], np.eye(3))
    array([[ 0.,  0.,  0.],
           [ 0.,  0., -1.],
           [ 0.,  1.,  0.]])
    """
    b = v.vectors(b, "b")
    return _essential(b, v.rotations(R, "R", tol))


def _essential(b, R):
    """:func:`essential` of validated float64 (..., 3) baselines and (..., 3, 3) rotations; refuses an ``E`` too
    large for float64."""
    bs, e = v.scaled(b, (-1,))
    return v.unscaled(ew.matmul(ew.skew(bs), R), e[..., None], "E", (-2, -1))


def coplanarity_residual(l, r, b, R):
    """The triple product ``[l b r'] = l . (b x R r)`` for each ray pair (eqs 2-5).

    It is zero exactly when the two rays and the baseline lie in one plane, and equals ``l^T E r`` with
    ``E = B R``.  The products are formed with an exponent of their own, so the result is bit for bit what the
    formula gives in float64 with an unbounded exponent range, rounded at the end: :ref:`rays-that-meet`.

    Parameters
    ----------
    l, r : array_like, shape (..., 3)
        Left rays in left camera coordinates, right rays in right camera coordinates.
    b : array_like, shape (..., 3)
    R : array_like, shape (..., 3, 3)
        All leading dimensions broadcast, so ``n`` rays ``(n, 3)`` go with one pose ``(3,)``, ``(3, 3)``.

    Returns
    -------
    residual : ndarray, shape (...)

    Raises
    ------
    ValueError
        For a wrong shape, NaN or inf, or a residual too large for float64.

    Examples
    --------
    >>> P = np.array([0.2, 0.1, 5.0]); b = np.array([1.0, 0, 0])   # a point 5 units ahead of a rectified pair
    >>> float(coplanarity_residual(P, P - b, b, np.eye(3)))
    0.0
    >>> float(coplanarity_residual(P, P - b + [0, 0.1, 0], b, np.eye(3)))  # a ray off the plane
    0.5
    """
    l, r, b = (ew.Wide.of(ew.components(v.vectors(a, n))) for a, n in ((l, "l"), (r, "r"), (b, "b")))
    R = ew.wide_entries(v.matrices(R, "R"))
    rp = [_kernel.dot(R[3 * i:3 * i + 3], r) for i in range(3)]     # no product can over- or underflow
    value = _kernel.dot(l, _kernel.cross(b, rp))
    return v.unscaled(value.m, value.e, "the coplanarity residual", ())
