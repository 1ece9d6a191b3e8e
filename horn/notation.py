"""Chapter *Notation*: the paper's conventions and how they map to OpenCV / Hartley-Zisserman.

The paper: ``l`` is the ray to a scene point from the left centre of projection,
in left camera coordinates; ``r`` the ray from the right centre, in right
camera coordinates; ``r' = R r`` the same ray in left coordinates; ``b`` the
right centre in left coordinates.  A point is ``P_left = R P_right + b`` and
the rays satisfy ``l^T E r = 0`` with ``E = B R``.

OpenCV and Hartley-Zisserman write ``x2^T E x1 = 0`` with ``x2 = R x1 + t``.
Both are the same equation when OpenCV's *first* camera is the paper's
*right* camera and its *second* camera the paper's *left* one::

    x1 = r,  x2 = l,  R_cv = R,  t_cv = b,  E_cv = E

Taking the left camera as OpenCV's first instead swaps the roles: see
:func:`swap_cameras`, which transposes ``E``.
"""
import numpy as np

from . import _elementwise as ew
from . import _validate as v


def to_opencv(b, R):
    """OpenCV's ``(R, t)`` for the paper's ``(b, R)``, with OpenCV's camera 1 the paper's right camera.

    Parameters
    ----------
    b : array_like, shape (..., 3)
    R : array_like, shape (..., 3, 3)

    Returns
    -------
    R_cv : ndarray, shape (..., 3, 3)
        Equal to ``R``.
    t_cv : ndarray, shape (..., 3)
        Equal to ``b``.  OpenCV's ``points1`` are then the right rays ``r`` and
        its ``points2`` the left rays ``l``, and ``E`` is the same matrix.

    Raises
    ------
    ValueError
        For a wrong shape, or NaN or inf entries.

    Examples
    --------
    >>> R_cv, t_cv = to_opencv([1.0, 0, 0], np.eye(3))
    >>> t_cv
    array([1., 0., 0.])
    """
    R = v.matrices(R, "R")
    return _to_opencv(v.vectors(b, "b"), R)


def _to_opencv(b, R):
    """:func:`to_opencv` of validated float64 ``b`` (..., 3) and ``R`` (..., 3, 3)."""
    return R.copy(), b.copy()


def from_opencv(R_cv, t_cv):
    """The paper's ``(b, R)`` for OpenCV's ``(R, t)``, the inverse of :func:`to_opencv`.

    Parameters
    ----------
    R_cv : array_like, shape (..., 3, 3)
    t_cv : array_like, shape (..., 3)

    Returns
    -------
    b : ndarray, shape (..., 3)
        Equal to ``t_cv``.
    R : ndarray, shape (..., 3, 3)
        Equal to ``R_cv``.

    Raises
    ------
    ValueError
        For a wrong shape, or NaN or inf entries.

    Examples
    --------
    >>> b, R = from_opencv(np.eye(3), [0, 0, 1])
    >>> b
    array([0., 0., 1.])
    """
    t_cv = v.vectors(t_cv, "t_cv")
    return _from_opencv(v.matrices(R_cv, "R_cv"), t_cv)


def _from_opencv(R_cv, t_cv):
    """:func:`from_opencv` of validated float64 ``R_cv`` (..., 3, 3) and ``t_cv`` (..., 3)."""
    return t_cv.copy(), R_cv.copy()


def swap_cameras(b, R):
    """The pose with the roles of the two cameras exchanged: ``(-R^T b, R^T)``.

    If ``(b, R)`` has essential matrix ``E``, the swapped pose has ``E^T``.  Use it when OpenCV's first camera
    is the paper's *left* camera.

    Parameters
    ----------
    b : array_like, shape (..., 3)
    R : array_like, shape (..., 3, 3)

    Returns
    -------
    b2 : ndarray, shape (..., 3)
    R2 : ndarray, shape (..., 3, 3)

    Raises
    ------
    ValueError
        For a wrong shape, NaN or inf entries, or a ``-R^T b`` too large for float64.

    Examples
    --------
    >>> b = np.array([1.0, 2, 3]); R = rodrigues([0, 0, 1], 0.5)
    >>> b2, R2 = swap_cameras(b, R)
    >>> np.allclose(essential(b2, R2), essential(b, R).T)
    True
    """
    b = v.vectors(b, "b")
    return _swap_cameras(b, v.matrices(R, "R"))


def _swap_cameras(b, R):
    """:func:`swap_cameras` of validated float64 ``b`` (..., 3) and ``R`` (..., 3, 3); raises itself for overflow."""
    Rt = ew.transpose(R)
    with np.errstate(over="ignore"):
        b2 = -ew.matvec(Rt, b)
    v.require(~np.isfinite(b2).all(axis=-1), "-R^T b is too large for float64{at}")
    return b2, Rt.copy()
