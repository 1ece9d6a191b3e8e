"""Random rotations, essential matrices and synthetic two-camera scenes for tests and chapters, and the errors
of an estimated pose against the true one."""
from typing import NamedTuple

import numpy as np

from . import _elementwise as ew
from . import _validate as v
from .coplanarity import _essential
from .solutions import _rodrigues


def rotation_from_quaternion(q):
    """The rotation ``M(q) / (q . q)`` of a non-zero quaternion ``q = (w, x, y, z)``.

    This Euler-Rodrigues form reaches every rotation, half-turns included
    (``w = 0``), and ``q`` and ``-q`` give the same rotation.

    Parameters
    ----------
    q : array_like, shape (..., 4)

    Returns
    -------
    R : ndarray, shape (..., 3, 3)

    Examples
    --------
    >>> rotation_from_quaternion([0, 0, 0, 1])  # a half-turn about z
    array([[-1.,  0.,  0.],
           [ 0., -1.,  0.],
           [ 0.,  0.,  1.]])
    """
    q = v.real_array(q, "q", (4,))
    v.require(~(q != 0).any(axis=-1), "q is zero{at}: a zero quaternion is no rotation")
    return _rotation_from_quaternion(q)


def _rotation_from_quaternion(q):
    """:func:`rotation_from_quaternion` of finite float64 (..., 4) quaternions, none zero."""
    q, _ = v.scaled(q, (-1,))
    w, x, y, z = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    M = ew.matrix([w*w + x*x - y*y - z*z, 2*(x*y - w*z), 2*(x*z + w*y),
                   2*(x*y + w*z), w*w - x*x + y*y - z*z, 2*(y*z - w*x),
                   2*(x*z - w*y), 2*(y*z + w*x), w*w - x*x - y*y + z*z])
    return M / (w*w + x*x + y*y + z*z)[..., None, None]


def random_rotation(rng=None, size=None):
    """Rotations drawn uniformly (Haar measure) from SO(3).

    Parameters
    ----------
    rng : numpy.random.Generator or int or None
        Generator, or seed for ``numpy.random.default_rng``.
    size : int or tuple of int or None
        Stack shape; None for one rotation.

    Returns
    -------
    R : ndarray, shape ``size + (3, 3)``

    Examples
    --------
    >>> R = random_rotation(0, size=5)
    >>> R.shape, np.allclose(R @ R.transpose(0, 2, 1), np.eye(3))
    ((5, 3, 3), True)
    """
    rng = np.random.default_rng(rng)
    return _random_rotation(rng, v.stack_shape(size))


def _random_rotation(rng, size):
    """:func:`random_rotation` with a ``numpy.random.Generator`` and the stack shape as a tuple."""
    return _rotation_from_quaternion(rng.standard_normal(size + (4,)))


class Pose(NamedTuple):
    """An essential matrix with the baseline and rotation it was made from."""

    E: np.ndarray
    b: np.ndarray
    R: np.ndarray


def random_essential(rng=None, size=None):
    """Essential matrices ``E = B R`` with ``b`` Gaussian and ``R`` uniform.

    Parameters
    ----------
    rng, size
        As in :func:`random_rotation`.

    Returns
    -------
    Pose
        ``E`` of shape ``size + (3, 3)``, ``b`` of shape ``size + (3,)``, ``R`` of shape
        ``size + (3, 3)``.

    Examples
    --------
    >>> E, b, R = random_essential(1, size=(2, 3))
    >>> E.shape, b.shape
    ((2, 3, 3, 3), (2, 3, 3))
    """
    rng = np.random.default_rng(rng)
    return _random_essential(rng, v.stack_shape(size))


def _random_essential(rng, size):
    """:func:`random_essential` with a ``numpy.random.Generator`` and the stack shape as a tuple."""
    R = _random_rotation(rng, size)
    b = rng.standard_normal(size + (3,))
    return Pose(_essential(b, R), b, R)


class Scene(NamedTuple):
    """Points seen by two cameras, with the rays to them and the true pose."""

    points: np.ndarray
    """Scene points in left camera coordinates, (n, 3)."""
    l: np.ndarray
    """Left rays in left coordinates, scaled to unit z (the image points (x, y, 1)), (n, 3)."""
    r: np.ndarray
    """Right rays in right coordinates, scaled to unit z, (n, 3)."""
    b: np.ndarray
    """Baseline, (3,)."""
    R: np.ndarray
    """Rotation from right to left camera coordinates, (3, 3)."""
    E: np.ndarray
    """``B R``, (3, 3)."""


def synthetic_scene(rng=None, n=20, b=None, R=None, depth=(2.0, 10.0), fov=1.0, plane=None, relief=0.0):
    """``n`` random points in front of two cameras, and the rays to them.

    The left camera is at the origin looking along +z, the right one at ``b`` turned by ``R``.  Points drawn in the
    left view (depths in ``depth``, ``|x|, |y| <= fov z / 2``) move along their left rays onto a ``plane``, then by a
    random factor in ``[1 - relief, 1 + relief]``, and are kept if 0.1 or more in front of the right camera.

    Parameters
    ----------
    rng : numpy.random.Generator or int or None
    n : int
    b, R : array_like, optional
        Shapes (3,) and (3, 3); default a random unit vector, a random rotation of at most 0.5 rad (right to left).
    depth : (float, float)
        Depths ``0 < near <= far`` (unused with a plane).
    fov : float
        The width of the view at unit depth, ``> 0``.
    plane : array_like, optional
        ``(n1, n2, n3, d)``, the plane ``n . P = d`` (left coordinates), ``n, d != 0``, both centres strictly on one
        side (a ray that meets it behind is dropped).
    relief : float
        0 (flat) to 0.99, only with a plane.

    Returns
    -------
    Scene

    Raises
    ------
    ValueError
        For a bad argument, or if in 100 draws the right camera sees fewer than ``n`` of the points.

    Examples
    --------
    >>> (synthetic_scene(0, n=6, plane=[0.0, 0.2, 1.0, 4.0]).points @ [0.0, 0.2, 1.0]).round(12)  # 0.2 y + z = 4
    array([4., 4., 4., 4., 4., 4.])
    """
    n = v.integer(n, "n", 1)
    near, far = v.interval(depth, "depth")
    fov = v.real_number(fov, "fov", 0.0, low_open=True)
    relief = v.real_number(relief, "relief", 0.0, 0.99)
    if plane is not None:
        plane = v.real_array(plane, "plane", (4,))
        if plane.shape != (4,) or not np.abs(plane[:3]).max() > 0 or plane[3] == 0:
            raise ValueError("plane must be (n1, n2, n3, d) with n != 0 and d != 0: the plane n . P = d, "
                             "not through the left camera's centre")
    elif relief:
        raise ValueError("a relief needs a plane")
    rng = np.random.default_rng(rng)
    if b is None:
        b = v.unit(rng.standard_normal(3))
    if R is None:
        R = _rodrigues(rng.standard_normal(3), np.asarray(rng.uniform(0.0, 0.5)))
    b = v.vectors(b, "b")
    R = v.rotations(R, "R")
    if b.shape != (3,) or R.shape != (3, 3):
        raise ValueError("synthetic_scene makes one scene: b must have shape (3,) and R shape (3, 3)")
    if plane is not None and not (plane[3] - ew.dot(plane[:3], b)) * plane[3] > 0:
        raise ValueError("the right camera's centre b lies on the plane, or on the other side of it from the left "
                         "camera's: both must see the plane from the same side")
    return _synthetic_scene(rng, n, b, R, (near, far), fov, plane, relief)


def _synthetic_scene(rng, n, b, R, depth, fov, plane, relief):
    """:func:`synthetic_scene` of checked arguments: a ``numpy.random.Generator``, ``b`` (3,) and the rotation ``R``
    (3, 3) as float64 arrays, ``depth`` a pair ``(near, far)``, ``plane`` None or a float64 (4,) array whose plane
    both centres see from the same side; refuses a view the right camera sees too little of."""
    near, far = depth
    kept = []
    total = 0
    for _ in range(100):
        z = rng.uniform(near, far, 4 * n)
        xy = rng.uniform(-0.5, 0.5, (4 * n, 2)) * fov * z[:, None]
        P = np.column_stack([xy, z])
        good = np.ones(len(P), dtype=bool)
        if plane is not None:
            depth_on = plane[3] / ew.dot(P, plane[:3])             # along each left ray, to the plane
            good = depth_on > 0
            P = P * (np.where(good, depth_on, 1.0) * (1.0 + relief * rng.uniform(-1.0, 1.0, len(P))))[:, None]
        Pr = ew.matvec(ew.transpose(R), P - b)
        good &= Pr[:, 2] >= 0.1
        with np.errstate(over="ignore", invalid="ignore"):
            good &= np.isfinite(Pr / Pr[:, 2:]).all(axis=1)      # a right ray that float64 can hold
        kept.append(P[good])
        total += int(good.sum())
        if total >= n:
            break
    else:
        raise ValueError("the right camera sees too few points of the left camera's view"
                         + (" on the plane" if plane is not None else "")
                         + "; choose b and R so that the cameras look at a common region"
                         + (", and a plane that the left camera's view meets in front" if plane is not None else ""))
    P = np.concatenate(kept)[:n]
    Pr = ew.matvec(ew.transpose(R), P - b)
    return Scene(P, P / P[:, 2:], Pr / Pr[:, 2:], b, R, _essential(b, R))


def rotation_error(R, R_true):
    """The angle of the rotation ``R R_true^T``, in radians: how far the rotation ``R`` is from ``R_true``.

    With ``Q = R R_true^T``, ``2 cos(angle) = Tr Q - 1`` and ``2 sin(angle) = |q|``, ``q`` the vector
    of ``Q - Q^T`` (:func:`horn.unskew`); the angle is ``atan2(|q|, Tr Q - 1)``.  Its error is that of
    rounding in ``Q``, a few times 1e-16 radians at every angle, where ``arccos((Tr Q - 1) / 2)`` is off by
    up to 1e-8 near 0; ``|q|`` is formed without underflow, so an angle of 1e-200 between a rotation and
    the identity comes out as 1e-200.

    Parameters
    ----------
    R, R_true : array_like, shape (..., 3, 3)
        Rotations (orthonormal within 1e-8, determinant +1); leading dimensions broadcast.

    Returns
    -------
    angle : ndarray, shape (...)
        In [0, pi].

    Examples
    --------
    >>> R = rodrigues([1, 2, 3], 0.3)
    >>> angle = rotation_error(rodrigues([0, 0, 1], 1e-9) @ R, R)
    >>> bool(abs(angle - 1e-9) < 1e-15)
    True
    """
    R, R_true = v.rotations(R, "R"), v.rotations(R_true, "R_true")
    v.stacks(("R", R.shape[:-2]), ("R_true", R_true.shape[:-2]))
    return _rotation_error(R, R_true)


def _rotation_error(R, R_true):
    """:func:`rotation_error` of float64 rotations (..., 3, 3) whose stack shapes broadcast."""
    Q = ew.matmul(R, ew.transpose(R_true))
    q = ew.vector((Q[..., 2, 1] - Q[..., 1, 2], Q[..., 0, 2] - Q[..., 2, 0], Q[..., 1, 0] - Q[..., 0, 1]))
    return np.arctan2(v.length(q), ew.trace(Q) - 1.0)


def baseline_error(b, b_true):
    """The angle between the directions of two baselines, in radians; their lengths do not matter.

    It is ``atan2(|u x w|, u . w)`` for the unit vectors ``u`` and ``w``: its error is a few times 1e-16
    radians at every angle, and ``|u x w|`` is formed without underflow, so small angles keep their
    relative accuracy too (1e-200 stays 1e-200).
    The sign counts: ``-b_true`` is ``pi`` from ``b_true``.

    Parameters
    ----------
    b, b_true : array_like, shape (..., 3)
        Non-zero vectors; leading dimensions broadcast.

    Returns
    -------
    angle : ndarray, shape (...)
        In [0, pi].

    Examples
    --------
    >>> float(baseline_error([2.0, 0, 0], [0, 5.0, 0])) == np.pi / 2
    True
    >>> float(baseline_error([1.0, 0, 0], [-3.0, 0, 0])) == np.pi
    True
    """
    b = v.vectors(b, "b", nonzero="a zero baseline has no direction")
    b_true = v.vectors(b_true, "b_true", nonzero="a zero baseline has no direction")
    v.stacks(("b", b.shape[:-1]), ("b_true", b_true.shape[:-1]))
    return _baseline_error(b, b_true)


def _baseline_error(b, b_true):
    """:func:`baseline_error` of finite non-zero float64 vectors (..., 3) whose stack shapes broadcast."""
    u, w = v.unit(b), v.unit(b_true)
    return np.arctan2(v.length(ew.cross(u, w)), ew.dot(u, w))
