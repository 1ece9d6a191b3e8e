"""Chapter *Degenerate configurations*: where ray pairs do not fix the relative orientation.

Pure rotation (``b = 0``) makes ``E = 0``, which every decomposition refuses; a point on the
baseline has no parallax and no depth; a planar scene, or one on a critical surface, leaves the
eight-point system with more than one solution.  The functions here measure those conditions,
fit and decompose a plane's homography, give a plane's second pose, and :func:`horn.eight_point`
uses :func:`eight_point_rank` to refuse a system it cannot solve.
"""
from typing import NamedTuple

import numpy as np

from . import _elementwise as ew
from . import _validate as v
from .coplanarity import _essential
from .scene import _rotation_from_quaternion


def eight_point_system(l, r):
    """The rows ``l_k r_k^T`` (as 9-vectors, rays scaled to unit length) of the eight-point system ``A e = 0``.

    Parameters
    ----------
    l, r : array_like, shape (..., n, 3)
        Ray pairs: left rays in left coordinates, right rays in right ones.

    Returns
    -------
    A : ndarray, shape (..., n, 9)
        ``A e = 0`` holds for ``e`` the entries of ``E`` row by row, with exact rays.

    Raises
    ------
    ValueError
        For mismatched shapes, NaN or inf, or a zero ray, naming the member.

    Examples
    --------
    >>> eight_point_system([[0.0, 0.0, 2.0]], [[1.0, 0.0, 0.0]])
    array([[0., 0., 0., 0., 0., 0., 1., 0., 0.]])
    """
    return _eight_point_system(*v.ray_pairs(l, r))


def _eight_point_system(l, r):
    """:func:`eight_point_system` of validated float64 ray pairs (..., n, 3)."""
    l, r = v.unit(l), v.unit(r)
    return (l[..., :, :, None] * r[..., :, None, :]).reshape(l.shape[:-1] + (9,))


def eight_point_rank(l, r, rtol=1e-9):
    """The numerical rank of the eight-point system, and its singular values.

    The system fixes ``E`` up to scale exactly when its rank is 8: its null space is then the line
    of ``E``.  A planar scene gives rank 6 (a null space of dimension 3), a scene on a critical
    surface rank 7 or less, and eight points in general position rank 8.  With noisy rays the
    rank is 9 and the smallest singular value measures the noise.

    Parameters
    ----------
    l, r : array_like, shape (..., n, 3)
    rtol : float
        A singular value counts when it exceeds ``rtol`` times the largest.

    Returns
    -------
    rank : ndarray of int, shape (...)
    singular_values : ndarray, shape (..., min(n, 9))
        In decreasing order; the rank is independent of the last digits of the SVD unless a
        singular value lies within rounding of the threshold.

    Examples
    --------
    >>> s = synthetic_scene(0, 20)
    >>> int(eight_point_rank(s.l, s.r)[0])
    8
    >>> p = synthetic_scene(0, 20, plane=[0.0, 0.0, 1.0, 4.0])        # 20 points on the plane z = 4
    >>> int(eight_point_rank(p.l, p.r)[0])
    6
    """
    rtol = v.real_number(rtol, "rtol", low=0.0, high=1.0)
    return _eight_point_rank(*v.ray_pairs(l, r), rtol)


def _eight_point_rank(l, r, rtol=1e-9):
    """:func:`eight_point_rank` of validated float64 ray pairs (..., n, 3) and a checked ``rtol``."""
    S = np.linalg.svd(_eight_point_system(l, r), compute_uv=False)
    return np.sum(S > rtol * S[..., :1], axis=-1), S


def parallax(l, r, R):
    """The sine of the angle between each left ray and its right ray turned into left coordinates.

    It is zero for a pure rotation, for a point at infinity and for a point on the baseline: there
    the pair carries no information about the baseline, and its depths are undefined (eq 1).

    Parameters
    ----------
    l, r : array_like, shape (..., 3)
        Rays; all leading dimensions broadcast.
    R : array_like, shape (..., 3, 3)
        The rotation, right coordinates to left.

    Returns
    -------
    sin_angle : ndarray, shape (...)
        ``|l x R r| / (|l| |R r|)``, between 0 and 1.

    Examples
    --------
    >>> parallax([[0.0, 0.0, 1.0], [0.0, 0.0, 1.0]], [[0.0, 0.0, 1.0], [0.0, 1.0, 1.0]], np.eye(3)).round(6)
    array([0.      , 0.707107])
    """
    l, r, R = v.vectors(l, "l", nonzero="a zero ray has no direction"), \
        v.vectors(r, "r", nonzero="a zero ray has no direction"), v.rotations(R)
    return _parallax(l, r, R)


def _parallax(l, r, R):
    """:func:`parallax` of finite non-zero float64 rays (..., 3) and rotations (..., 3, 3) that broadcast."""
    l, r = v.scaled(l, (-1,))[0], v.scaled(r, (-1,))[0]
    rp = ew.matvec(R, r)
    n = ew.cross(l, rp)
    return np.minimum(np.sqrt(ew.dot(n, n) / (ew.dot(l, l) * ew.dot(rp, rp))), 1.0)


def critical_surface_points(b1, R1, b2, R2, directions):
    """Points, seen along the given left rays, whose ray pairs two different poses explain exactly.

    The rays ``l = P``, ``r = R1^T (P - b1)`` of the pose ``(b1, R1)`` satisfy the coplanarity ``l^T E2 r = 0`` of
    ``(b2, R2)`` exactly when ``P^T M (P - b1) = 0``, ``M = E2 R1^T``: one of Maybank's critical surfaces, a quadric
    through both centres.  It meets the left ray ``d`` at ``P = s d``, ``s = (d^T M b1) / (d^T M d)``; chapter 14
    derives it: :ref:`critical-surfaces`.

    Parameters
    ----------
    b1, R1, b2, R2, directions : array_like
        Two poses, shapes (3,), (3, 3), (3,), (3, 3), and the left rays to place points on, shape (n, 3).

    Returns
    -------
    P : ndarray, shape (n, 3)
        The points, in left coordinates (behind the left camera where ``s < 0``); they do not depend on the
        lengths of ``directions`` or of ``b2``, and are proportional to ``b1``.

    Raises
    ------
    ValueError
        For a zero ``b1`` or ``b2``, or a direction that meets the surface only at the left centre: ``d^T M d = 0``
        or ``d^T M b1 = 0``, each to ``1e-12`` of ``|M| |d|^2`` and ``|M| |d| |b1|``.

    Examples
    --------
    >>> b1, b2, R2 = np.array([1.0, 0, 0]), [1.0, 0.1, 0], rodrigues([0, 1, 0], 0.1)
    >>> P = critical_surface_points(b1, np.eye(3), b2, R2, [[0.1, 0.2, 1.0]])[0]
    >>> bool(abs(P @ essential(b2, R2) @ (P - b1)) < 1e-12)     # pose 2 explains l = P, r = P - b1 of pose 1
    True
    """
    b1 = v.vectors(b1, "b1", nonzero="the two camera centres coincide, so no ray meets the surface elsewhere")
    b2 = v.vectors(b2, "b2", nonzero="a zero baseline makes E2 zero, which every ray pair satisfies")
    R1, R2 = v.rotations(R1, "R1"), v.rotations(R2, "R2")
    return _critical_surface_points(b1, R1, b2, R2, v.ray_sets(directions, "directions"))


def _critical_surface_points(b1, R1, b2, R2, directions):
    """:func:`critical_surface_points` of validated float64 poses (``b1``, ``b2`` not zero) and rays (..., n, 3);
    refuses a direction that meets the surface only at the left centre."""
    d = v.unit(directions)
    M = ew.matmul(_essential(v.unit(b2), R2), ew.transpose(R1))    # |M|_F = sqrt(2): the length of b2 cancels
    b1s, e1 = v.scaled(b1, (-1,))                                   # P is proportional to b1
    num = ew.dot(d, ew.matvec(M, b1s))
    den = ew.dot(d, ew.matvec(M[..., None, :, :], d))
    v.require(~(np.abs(den) > 1e-12) | ~(np.abs(num) > 1e-12 * np.max(np.abs(b1s), axis=-1)),
              "a direction meets the critical surface only at the camera centre{at}: d^T M d = 0 or d^T M b1 = 0 "
              "(to 1e-12 of |M| |d|^2 and |M| |d| |b1|)")
    return v.unscaled((num / den)[..., None] * d, e1[..., None, :], "a point of the critical surface", (-1,))


class RotationOnly(NamedTuple):
    """The result of :func:`rotation_only`."""

    R: np.ndarray
    """The rotation, right coordinates to left, (..., 3, 3)."""
    parallax: np.ndarray
    """The sine of the angle left between each left ray and its turned right ray, ``|l x R r|`` for
    unit rays (:func:`parallax`), (..., n): of the size of the ray noise when the baseline is not
    observable."""


def rotation_only(l, r):
    """The rotation of a camera that turned without moving, from its rays alone (Horn's closed form).

    With ``b = 0`` the essential matrix is zero, but ``l = R r`` for unit rays.  The rotation that maximises
    ``sum_k l_k . R r_k`` is that of the unit quaternion of the largest eigenvalue of a symmetric 4 x 4 matrix
    built from ``sum_k r_k l_k^T`` (Horn's absolute orientation).  On a baseline too short to be seen it leaves
    a parallax of the size of the noise; chapter 14 shows it: :ref:`degen-pure-rotation`.

    Parameters
    ----------
    l, r : array_like, shape (..., n, 3)
        ``n >= 2`` ray pairs, left rays in left coordinates, right rays in right ones.

    Returns
    -------
    RotationOnly
        ``(R, parallax)``.

    Raises
    ------
    ValueError
        For bad rays, or rays that do not fix the rotation (all parallel to one another: the two largest
        eigenvalues within 1e-12 of each other, relative to the largest), naming the member.

    Examples
    --------
    >>> R, r = rodrigues([0.0, 1.0, 0.0], 0.3), np.array([[0.0, 0.0, 1.0], [0.2, 0.0, 1.0], [0.0, 0.3, 1.0]])
    >>> fit = rotation_only(r @ R.T, r)
    >>> bool(np.allclose(fit.R, R)), bool(fit.parallax.max() < 1e-12)
    (True, True)
    """
    return _rotation_only(*v.ray_pairs(l, r, 2, "a rotation needs at least 2 ray pairs that are not parallel"))


def _rotation_only(l, r):
    """:func:`rotation_only` of validated float64 ray pairs (..., n, 3), ``n >= 2``; refuses rays that do not fix
    the rotation."""
    l, r = v.unit(l), v.unit(r)
    S = np.einsum("...ki,...kj->...ij", r, l)
    (xx, xy, xz), (yx, yy, yz), (zx, zy, zz) = ((S[..., i, 0], S[..., i, 1], S[..., i, 2]) for i in range(3))
    N = np.stack([np.stack([xx + yy + zz, yz - zy, zx - xz, xy - yx], -1),
                  np.stack([yz - zy, xx - yy - zz, xy + yx, zx + xz], -1),
                  np.stack([zx - xz, xy + yx, -xx + yy - zz, yz + zy], -1),
                  np.stack([xy - yx, zx + xz, yz + zy, -xx - yy + zz], -1)], -2)
    values, vectors = np.linalg.eigh(N)
    gap = values[..., 3] - values[..., 2]
    v.require(~(gap > 1e-12 * np.abs(values).max(axis=-1)), "the rays do not fix the rotation{at}: they are all "
                                                            "parallel to one another")
    R = _rotation_from_quaternion(vectors[..., 3])
    return RotationOnly(R, _parallax(l, r, R[..., None, :, :]))


def homography_from_rays(l, r):
    """The homography ``H`` with ``l ~ H r`` that fits ray pairs best, by linear least squares.

    The rays of a plane's points satisfy ``l x H r = 0`` with ``H = R + t n^T`` (:func:`poses_from_homography`).
    For unit rays the fit minimises ``sum_k |l_k x H r_k|^2`` over the ``H`` of unit Frobenius norm, in the sign
    with ``det H >= 0``: on exact rays of a plane, that plane's homography up to scale; on noisy rays, a start for
    :func:`poses_from_homography`.  Chapter 14 derives it: :ref:`degen-homography`.

    Parameters
    ----------
    l, r : array_like, shape (..., n, 3)
        ``n >= 4`` ray pairs: left rays in left coordinates, right rays in right ones.

    Returns
    -------
    H : ndarray, shape (..., 3, 3)
        Homographies of Frobenius norm 1.

    Raises
    ------
    ValueError
        For bad rays (as :func:`eight_point_system`), fewer than 4 pairs, or pairs that do not fix a homography
        (the fit's two smallest eigenvalues agree to 1e-12 of the largest), naming the member.

    Examples
    --------
    >>> s = synthetic_scene(0, 8, plane=[0.0, 0.1, 1.0, 4.0])          # eight points on a plane
    >>> H = homography_from_rays(s.l, s.r)
    >>> bool(np.abs(np.cross(s.l, s.r @ H.T)).max() < 1e-12)
    True
    """
    return _homography_from_rays(*v.ray_pairs(l, r, 4, "a homography has 8 degrees of freedom and needs at least 4 "
                                                    "ray pairs"))


def _homography_from_rays(l, r):
    """:func:`homography_from_rays` of validated float64 ray pairs (..., n, 3), ``n >= 4``; refuses pairs that do
    not fix a homography."""
    l, r = v.unit(l), v.unit(r)
    cross = np.eye(3) - l[..., :, :, None] * l[..., :, None, :]             # [l]_x^T [l]_x for unit l
    rr = r[..., :, :, None] * r[..., :, None, :]
    N = np.sum(cross[..., :, :, None, :, None] * rr[..., :, None, :, None, :], axis=-5).reshape(l.shape[:-2] + (9, 9))
    w, V = np.linalg.eigh(N)                                                  # ascending
    v.require(~(w[..., 1] > 1e-12 * w[..., 8]), "the ray pairs do not fix a homography{at} (the fit's two smallest "
              "eigenvalues agree to 1e-12 of the largest): too few pairs in general position")
    H = V[..., :, 0].reshape(l.shape[:-2] + (3, 3))
    return H * np.where(np.linalg.det(H) < 0, -1.0, 1.0)[..., None, None]


class HomographyPoses(NamedTuple):
    """The result of :func:`poses_from_homography`: four candidate poses of a plane's homography."""

    R: np.ndarray
    """Rotations, (..., 4, 3, 3), right coordinates to left."""
    t: np.ndarray
    """Baselines over the plane's distance from the right centre, ``b / d_r``, (..., 4, 3)."""
    n: np.ndarray
    """Unit normals of the plane in right coordinates, ``n . P_r = d_r``, (..., 4, 3)."""


def poses_from_homography(H):
    """The poses that a plane's homography allows, by the decomposition of Faugeras and Lustman.

    For points on a plane ``n . P_r = d_r`` (right coordinates), ``l ~ H r`` with ``H = R + t n^T``, ``t = b / d_r``.
    Scaled by its middle singular value, signed so that ``det H > 0``, ``H`` gives two poses, each also with
    ``(-t, -n)``: the four of OpenCV's ``decomposeHomographyMat``, the two with ``n_3 >= 0`` first (the larger
    ``n_1`` first), then those with ``-t``, ``-n`` (:ref:`degen-homography`); depths choose (:func:`horn.in_front`,
    ``b = t``).  The sign assumes both centres on the side of the plane they see; for cameras on opposite sides
    (``det(R + t n^T) < 0``) no candidate is the pose.

    Parameters
    ----------
    H : array_like, shape (..., 3, 3)
        Homographies with ``l ~ H r``, any non-zero scale.

    Returns
    -------
    HomographyPoses
        ``(R, t, n)``, four candidates per homography.

    Raises
    ------
    ValueError
        For NaN, inf, a zero ``H``, one singular or nearly (smallest singular value at most 1e-12 of the largest),
        or a rotation up to scale (the two agree to 1e-12 of it: see :func:`rotation_only`), naming the member.

    Examples
    --------
    >>> R, t, n = rodrigues([0.0, 1.0, 0.0], 0.2), np.array([0.3, 0.0, 0.1]), np.array([0.0, 0.0, 1.0])
    >>> poses = poses_from_homography(2.0 * (R + np.outer(t, n)))
    >>> [bool(np.allclose(Rk, R) and np.allclose(tk, t) and np.allclose(nk, n)) for Rk, tk, nk in zip(*poses)]
    [False, True, False, False]
    """
    H = v.matrices(H, "H")
    v.require(~(np.abs(H).max(axis=(-2, -1)) > 0), "H is zero{at}: it is no plane's homography")
    return _poses_from_homography(H)


def _poses_from_homography(H):
    """:func:`poses_from_homography` of finite float64 (..., 3, 3) matrices, none zero; refuses one that is
    singular, or nearly, or a rotation up to scale."""
    H = v.scaled(H, (-2, -1))[0]                                  # largest entry in [1/2, 1): no overflow
    s = np.linalg.svd(H, compute_uv=False)
    v.require(~(s[..., 2] > 1e-12 * s[..., 0]), "H is singular or nearly so{at} (its smallest singular value is at "
              "most 1e-12 of its largest): it is no plane's homography")
    v.require(~(s[..., 0] - s[..., 2] > 1e-12 * s[..., 0]), "H is a rotation up to scale{at}: the plane and the "
              "baseline are not determined (a pure rotation; horn.rotation_only fits it)")
    H = H * (np.sign(np.linalg.det(H)) / s[..., 1])[..., None, None]
    w, V = np.linalg.eigh(ew.matmul(ew.transpose(H), H))          # ascending: s3^2, 1, s1^2
    v1, v2, v3 = V[..., :, 2], V[..., :, 1], V[..., :, 0]
    a = np.sqrt(np.maximum(1.0 - w[..., 0], 0.0))[..., None]
    c = np.sqrt(np.maximum(w[..., 2] - 1.0, 0.0))[..., None]
    den = np.sqrt(w[..., 2] - w[..., 0])[..., None]
    Rs, ts, ns = [], [], []
    for sign in (1.0, -1.0):
        u = (a * v1 + sign * c * v3) / den
        U = np.stack([v2, u, ew.cross(v2, u)], axis=-1)
        Hv2, Hu = ew.matvec(H, v2), ew.matvec(H, u)
        W = np.stack([Hv2, Hu, ew.cross(Hv2, Hu)], axis=-1)
        R = ew.matmul(W, ew.transpose(U))
        n = ew.cross(v2, u)
        t = ew.matvec(H - R, n)
        up = np.where(n[..., 2:] < 0, -1.0, 1.0)          # of (t, n) and (-t, -n), the one with n_3 >= 0
        Rs.append(R)
        ts.append(t * up)
        ns.append(n * up)
    # a fixed order, whatever the signs of the eigenvectors: the two with n_3 >= 0 by n_1 falling,
    # then their negatives
    swap = (ns[1][..., 0] > ns[0][..., 0])[..., None]
    n0, n1 = np.where(swap, ns[1], ns[0]), np.where(swap, ns[0], ns[1])
    t0, t1 = np.where(swap, ts[1], ts[0]), np.where(swap, ts[0], ts[1])
    R0, R1 = np.where(swap[..., None], Rs[1], Rs[0]), np.where(swap[..., None], Rs[0], Rs[1])
    return HomographyPoses(np.stack([R0, R1, R0, R1], axis=-3), np.stack([t0, t1, -t0, -t1], axis=-2),
                           np.stack([n0, n1, -n0, -n1], axis=-2))


def second_planar_pose(R, b, n):
    """The plane's other pose: ``(R2, b2, n2)`` with ``H = R + b n^T = R2 + b2 n2^T`` and ``R2`` a rotation.

    For the plane ``n . x = 1`` (right coordinates) and ``u = R^T b``: ``n2 = w = u + (u . u) n / 2``,
    ``u2 = n - s w / 2``, ``s = (u . u)(n . n) / (w . w)``, ``R2 = H (I + u2 n2^T)^-1`` and ``b2 = R2 u2``
    (:ref:`degen-second-pose`).  Any ``(b / c, c n)``, as :func:`poses_from_homography`'s ``(t, n)``, gives the
    same ``R2`` and ``b2 n2^T``.  Applied to its result it gives ``(R, b, n)`` back; the second pose is the first
    only where ``b`` is along ``R n``.

    Parameters
    ----------
    R : array_like, shape (..., 3, 3)
        Rotations, right coordinates to left.
    b : array_like, shape (..., 3)
        Baselines, in left coordinates.
    n : array_like, shape (..., 3)
        The planes' normals over their distances from the right centre, in right coordinates, not zero.
        The leading dimensions of the three broadcast.

    Returns
    -------
    R2, b2, n2 : ndarray
        Shapes (..., 3, 3), (..., 3) and (..., 3).

    Raises
    ------
    ValueError
        For a bad ``R``, ``b`` or ``n``, stacks that do not broadcast, ``|b| |n|`` above about 1e100, ``w`` zero to
        1e-12 (``b = 0``, or centres that mirror each other in the plane) or ``det H = 1 + n . u`` (the plane
        through the left centre), naming the member.

    Examples
    --------
    >>> R, b, n = rodrigues([0, 1, 0], 0.25), np.array([0.5, 0.0, 0.1]), np.array([0.0, 0.1, 0.25])
    >>> R2, b2, n2 = second_planar_pose(R, b, n)
    >>> bool(np.allclose(R2 + np.outer(b2, n2), R + np.outer(b, n))), bool(np.allclose(R2 @ R2.T, np.eye(3)))
    (True, True)
    """
    R = v.rotations(R, "R")
    b, n = v.vectors(b, "b"), v.vectors(n, "n", nonzero="n . x = 1 is no plane")
    v.stacks(("R", R.shape[:-2]), ("b", b.shape[:-1]), ("n", n.shape[:-1]))
    return _second_planar_pose(R, b, n)


def _second_planar_pose(R, b, n):
    """:func:`second_planar_pose` of float64 rotations (..., 3, 3) and vectors (..., 3) whose stacks broadcast;
    refuses ``b n^T`` too large, ``w = 0`` and ``det H = 0``."""
    sb, sn = np.abs(b).max(axis=-1), np.abs(n).max(axis=-1)
    eb, en = v.exponent(sb), v.exponent(sn)
    v.require((sb > 0) & (sn > 0) & (eb + en > 333), "b n^T is too large{at}: |b| |n| exceeds about 1e100, a plane "
              "nearer the right centre than 1e-100 of the baseline, whose second pose float64 cannot form")
    k = (eb - en) // 2
    b, n = np.ldexp(b, -k[..., None]), np.ldexp(n, k[..., None])     # (b / c, c n) with c = 2^k: the same H, balanced
    u = ew.matvec(ew.transpose(R), b)
    uu, nn = ew.dot(u, u), ew.dot(n, n)
    w = u + (0.5 * uu)[..., None] * n
    ww = ew.dot(w, w)
    v.require(~(np.sqrt(ww) > 1e-12 * (np.sqrt(uu) + 0.5 * uu * np.sqrt(nn))),
              "w = R^T b + |b|^2 n / 2 is zero{at} (to 1e-12 of its terms), as for b = 0 or for centres that are each "
              "other's mirror images in the plane: the plane has no second pose to give")
    det = 1.0 + ew.dot(n, u)
    v.require(~(np.abs(det) > 1e-12 * (1.0 + np.sqrt(uu * nn))),
              "det H = 1 + n . R^T b is zero{at} (to 1e-12): the plane n . x = 1 passes through the left camera's "
              "centre, and H = R + b n^T is singular")
    u2 = n - (0.5 * uu * nn / ww)[..., None] * w
    H = R + ew.outer(b, n)
    b2 = ew.matvec(H, u2) / det[..., None]                          # R2 u2 = H u2 / (1 + n2 . u2), 1 + n2 . u2 = det H
    R2 = H - ew.outer(b2, w)                                         # H (I + u2 n2^T)^-1, by Sherman and Morrison
    return R2, np.ldexp(b2, -k[..., None]), np.ldexp(w, k[..., None])    # the second pose of (b, n) itself
