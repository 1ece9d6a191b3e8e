"""Chapter *When E is not essential*: essential matrices estimated from noisy rays.

The linear eight-point method of Longuet-Higgins fits ``E`` to ``l^T E r = 0``
over many ray pairs by least squares on its nine entries.  It does not enforce
the three constraints of an essential matrix, so with noisy rays its result is
not decomposable (section 1 of the paper).
"""
import numpy as np

from . import _elementwise as ew
from . import _validate as v
from .degenerate_configurations import _eight_point_rank, _eight_point_system
from .how_many_solutions import _positive_solution


def eight_point(l, r, rtol=1e-9):
    """The linear eight-point estimate of ``E`` from ``n >= 8`` ray pairs.

    The unit ``e`` that minimizes ``|A e|``, row ``k`` of ``A`` the entries of ``l_k r_k^T`` for rays scaled to
    unit length (its right singular vector of the smallest singular value), as 3x3 (:ref:`noisy-remedies`).

    Parameters
    ----------
    l, r : array_like, shape (..., n, 3)
        Left rays in left camera coordinates, right rays in right camera coordinates.
    rtol : float
        The system must have rank 8 (:func:`horn.eight_point_rank`): its eighth singular value must exceed
        ``rtol`` times the largest, or ``E`` is not determined.

    Returns
    -------
    E : ndarray, shape (..., 3, 3)
        Scaled to ``|E|_F = sqrt(2)``, a unit baseline's (eq 17), of arbitrary sign: ``+-B R / |b|`` for exact
        rays from eight or more points in general position; for noisy rays in general not essential.

    Raises
    ------
    ValueError
        For fewer than 8 ray pairs, mismatched shapes, zero rays, or rank below 8 (a planar scene, say), naming it.

    Examples
    --------
    >>> s = synthetic_scene(0, 12)
    >>> E = eight_point(s.l, s.r)
    >>> bool(np.allclose(E, s.E) or np.allclose(E, -s.E))
    True
    """
    return _eight_point(*_eight_point_args(l, r, rtol))


def _eight_point_args(l, r, rtol):
    """The checks of :func:`eight_point`, in its order: the ray pairs, ``rtol``, then at least 8 pairs."""
    l, r = v.ray_pairs(l, r)
    rtol = v.real_number(rtol, "rtol", low=0.0, high=1.0)
    if l.shape[-2] < 8:
        raise ValueError(f"the eight-point method needs at least 8 ray pairs, got {l.shape[-2]}")
    return l, r, rtol


def _eight_point(l, r, rtol=1e-9):
    """:func:`eight_point` of validated float64 ray pairs (..., n, 3) with ``n >= 8`` and a checked ``rtol``."""
    A = _eight_point_system(l, r)
    if A.shape[-2] < 9:  # eight rows: add a zero row so the reduced SVD keeps the null vector
        A = np.concatenate([A, np.zeros(A.shape[:-2] + (9 - A.shape[-2], 9))], axis=-2)
    _, S, Vt = np.linalg.svd(A, full_matrices=False)
    low = ~(S[..., 7] > rtol * S[..., 0])
    if low.any():
        rank = int(_eight_point_rank(l, r, rtol)[0][low][0])
        v.require(low, f"the eight-point system has rank {rank} < 8{{at}}: the ray pairs do not fix E "
                       "(a planar scene, a critical surface, a pure rotation seen exactly, or repeated rays); "
                       "see horn.eight_point_rank. horn.horn_relative_orientation and horn.relative_orientation "
                       "fit a pose without it, and horn.rotation_only fits a pure rotation")
    return np.sqrt(2.0) * Vt[..., -1, :].reshape(A.shape[:-2] + (3, 3))


def nearest_essential(E):
    """The essential matrix nearest to ``E`` in the Frobenius norm.

    With ``E = U diag(s1, s2, s3) V^T`` (``s1 >= s2 >= s3``) it is
    ``U diag(s, s, 0) V^T`` with ``s = (s1 + s2) / 2``.  This is a remedy for a
    matrix fitted without the constraints (the paper, section 1, asks for "an
    essential matrix as close as possible in the least-squares sense"); it uses
    an SVD, which the decomposition itself does not need.

    Parameters
    ----------
    E : array_like, shape (..., 3, 3)
        Not the zero matrix.

    Returns
    -------
    E_star : ndarray, shape (..., 3, 3)
        Essential to rounding, ``|E_star|_F = sqrt(2) s``.

    Raises
    ------
    ValueError
        For a wrong shape, NaN or inf, or the zero matrix.

    Examples
    --------
    >>> M = np.diag([1.0, 0.8, 0.1])
    >>> nearest_essential(M).round(12)
    array([[0.9, 0. , 0. ],
           [0. , 0.9, 0. ],
           [0. , 0. , 0. ]])
    """
    return _nearest_essential(_nonzero(E, "E", v.NO_POSE))


def _nearest_essential(E):
    """:func:`nearest_essential` of a validated finite float64 (..., 3, 3) array with no zero member."""
    En, e = v.scaled(E, (-2, -1))
    U, S, Vt = np.linalg.svd(En)
    mean = 0.5 * (S[..., 0] + S[..., 1])
    D = np.stack([mean, mean, np.zeros_like(mean)], axis=-1)
    out = v.unscaled(np.matmul(U * D[..., None, :], Vt), e, "the nearest essential matrix", (-2, -1))
    return out


def nearest_rotation(M):
    """The rotation nearest to ``M`` in the Frobenius norm (the orthonormal polar factor, det +1).

    With ``M = U S V^T`` it is ``U diag(1, 1, det(U V^T)) V^T``.  Use it on the
    rotation that eq 24 returns for a matrix that is only nearly essential.

    Parameters
    ----------
    M : array_like, shape (..., 3, 3)
        Not the zero matrix.

    Returns
    -------
    R : ndarray, shape (..., 3, 3)

    Raises
    ------
    ValueError
        For a wrong shape, NaN or inf, or the zero matrix.

    Examples
    --------
    >>> R = rodrigues([1, 2, 3], 0.5)
    >>> np.allclose(nearest_rotation(R + 1e-3 * np.eye(3)), R, atol=1e-3)
    True
    >>> nearest_rotation(np.diag([2.0, 1.0, -0.5]))  # not diag(1, 1, -1): that is a reflection
    array([[1., 0., 0.],
           [0., 1., 0.],
           [0., 0., 1.]])
    """
    return _nearest_rotation(_nonzero(M, "M", "no rotation is nearest to it"))


def _nearest_rotation(M):
    """:func:`nearest_rotation` of a validated finite float64 (..., 3, 3) array with no zero member."""
    Mn, _ = v.scaled(M, (-2, -1))
    U, _, Vt = np.linalg.svd(Mn)
    d = np.sign(np.linalg.det(np.matmul(U, Vt)))
    d = np.where(d == 0, 1.0, d)
    U = U * np.stack([np.ones_like(d), np.ones_like(d), d], axis=-1)[..., None, :]
    return np.matmul(U, Vt)


def _nonzero(M, name, why):
    """``M`` validated as finite (..., 3, 3) matrices; the zero matrix is refused, ``why`` saying why."""
    M = v.matrices(M, name)
    v.settle(v.matrix_problems(v.largest_entries(M), M.shape[:-2], name, why), M.shape[:-2], "raise")
    return M


def relative_pose(l, r, strict=False):
    """From ray pairs to the positive baseline and rotation, through the essential matrix.

    :func:`eight_point`, projected by :func:`nearest_essential`, then Horn's decomposition and the choice of the
    positive solution (:func:`horn.positive_solution`): the usual practice that the paper comments on; its own
    advice is a least-squares fit on the rays (:ref:`noisy-pipeline`).

    Parameters
    ----------
    l, r : array_like, shape (..., n, 3)
        ``n >= 8`` corresponding rays: left in left coordinates, right in right ones.
    strict : bool
        As in :func:`horn.positive_solution`; the default, False, takes the most pairs in front, as noise needs.

    Returns
    -------
    b : ndarray, shape (..., 3)
        Unit baseline (the scale is not observable from rays).
    R : ndarray, shape (..., 3, 3)

    Raises
    ------
    ValueError
        As :func:`eight_point` (with its default ``rtol``) and :func:`horn.positive_solution`.

    Examples
    --------
    >>> s = synthetic_scene(3, 30)
    >>> b, R = relative_pose(s.l, s.r)
    >>> np.allclose(b, s.b / np.linalg.norm(s.b)) and np.allclose(R, s.R)
    True
    """
    l, r, _ = _eight_point_args(l, r, 1e-9)
    if not isinstance(strict, (bool, np.bool_)):
        raise ValueError(f"strict must be True or False, got {strict!r}")
    return _relative_pose(l, r, strict)


def _relative_pose(l, r, strict=False):
    """:func:`relative_pose` of validated float64 ray pairs (..., n, 3) with ``n >= 8`` and a checked ``strict``."""
    E = _nearest_essential(_eight_point(l, r))
    b, R = _positive_solution(E, l, r, strict)
    return v.unit(b), R
