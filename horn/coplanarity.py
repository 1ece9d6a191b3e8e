"""Chapter *The coplanarity condition* (eqs 1-5 and 6).

The rays to a scene point from the two centres of projection and the baseline
lie in one plane.  With ``l`` the left ray, ``r`` the right ray in right camera
coordinates, ``b`` the baseline and ``R`` the rotation taking right camera
coordinates to left ones (``r' = R r``), the plane condition is the triple
product ``l . (b x R r) = 0`` (eq 3), that is ``l^T B R r = l^T E r = 0``
(eqs 4-5) with ``B`` the matrix of ``v -> b x v``.
"""
import numpy as np

from ._array import DEFAULT_TOL, as_matrices, as_vectors, cross, dot, matmul, matvec, max_abs, require_rotation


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

    Examples
    --------
    >>> skew([1, 2, 3])
    array([[ 0., -3.,  2.],
           [ 3.,  0., -1.],
           [-2.,  1.,  0.]])
    >>> skew([1, 2, 3]) @ [4, 5, 6] == np.cross([1, 2, 3], [4, 5, 6])
    array([ True,  True,  True])
    """
    return _skew(as_vectors(b, "b"))


def _skew(b):
    """:func:`skew` on an already validated array."""
    b1, b2, b3 = b[..., 0], b[..., 1], b[..., 2]
    z = np.zeros_like(b1)
    return np.stack([np.stack([z, -b3, b2], -1),
                     np.stack([b3, z, -b1], -1),
                     np.stack([-b2, b1, z], -1)], -2)


def unskew(B, tol=DEFAULT_TOL):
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
        If ``B`` is not skew-symmetric within ``tol``.

    Examples
    --------
    >>> unskew([[0, -3, 2], [3, 0, -1], [-2, 1, 0]])
    array([1., 2., 3.])
    """
    B = as_matrices(B, "B")
    sym = np.abs(B + np.swapaxes(B, -1, -2)).max(axis=(-2, -1))
    bad = sym > tol * max_abs(B, (-2, -1))[..., 0, 0]
    if bad.any():
        raise ValueError(f"B is not skew-symmetric within tol={tol:g}: |B + B^T| = {sym[bad].max():.3g}")
    A = 0.5 * (B - np.swapaxes(B, -1, -2))
    return np.stack([A[..., 2, 1], A[..., 0, 2], A[..., 1, 0]], -1)


def essential(b, R, tol=DEFAULT_TOL):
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

    Examples
    --------
    A sideways baseline and no rotation give the classic rectified-stereo matrix:

    >>> essential([1, 0, 0], np.eye(3))
    array([[ 0.,  0.,  0.],
           [ 0.,  0., -1.],
           [ 0.,  1.,  0.]])
    """
    b = as_vectors(b, "b")
    R = as_matrices(R, "R")
    require_rotation(R, "R", tol)
    return matmul(_skew(b), R)


def coplanarity(l, r, b, R):
    """The triple product ``[l b r'] = l . (b x R r)`` for each ray pair (eqs 2-5).

    It is zero exactly when the two rays and the baseline lie in one plane.
    Its value equals ``l^T E r`` with ``E = B R``.

    Parameters
    ----------
    l : array_like, shape (..., 3)
        Left rays, in left camera coordinates.
    r : array_like, shape (..., 3)
        Right rays, in right camera coordinates.
    b : array_like, shape (..., 3)
    R : array_like, shape (..., 3, 3)
        All leading dimensions broadcast, so ``n`` rays ``(n, 3)`` go with one
        pose ``(3,)``, ``(3, 3)``.

    Returns
    -------
    residual : ndarray, shape (...)

    Examples
    --------
    A point 5 units ahead, seen from both cameras of a rectified pair:

    >>> P = np.array([0.2, 0.1, 5.0]); b = np.array([1.0, 0, 0])
    >>> float(coplanarity(P, P - b, b, np.eye(3)))
    0.0
    >>> float(coplanarity(P, P - b + [0, 0.1, 0], b, np.eye(3)))  # a ray off the plane
    0.5
    """
    l = as_vectors(l, "l")
    r = as_vectors(r, "r")
    b = as_vectors(b, "b")
    R = as_matrices(R, "R")
    return dot(l, cross(b, matvec(R, r)))
